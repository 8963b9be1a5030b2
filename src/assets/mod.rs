//! Models, ramps, normal maps and textures: built-in ones made in code, and files a user
//! names.

pub mod maps;
pub mod models;
pub mod obj;
pub mod ramps;

use std::path::Path;

use crate::error::{Error, Result};
use crate::reference::mesh::Mesh;

/// A model given on the command line: a built-in name, or a path to an `.obj` file.
pub fn resolve_model(spec: &str) -> Result<Mesh> {
    if let Some(mesh) = models::builtin(spec) {
        return Ok(mesh);
    }
    let path = Path::new(spec);
    if path.exists() || spec.contains('/') || spec.contains('.') {
        return obj::load_obj(path);
    }
    Err(Error::UnknownModel {
        name: spec.to_string(),
        known: models::BUILTIN_MODELS.join(", "),
    })
}
