//! Normal maps and surface textures: PNG images a user names (`render --normal-map`,
//! `--texture`), decoded under the same bounds as ramp images ([`crate::assets::ramps`]) and
//! converted to RGBA8, texel values as stored (no sRGB, gamma or colour profile), as the
//! course's normal maps are data, not colours.
//!
//! The course's maps are 1024 × 1024 JPEGs; artrender reads PNG only, so a JPEG is refused
//! with a sentence saying so (convert it losslessly to PNG first).

use std::path::Path;

use crate::assets::ramps::decode_png;
use crate::error::{Error, Result};

/// The largest map accepted on either side: 8192 texels, the 2D texture size wgpu's default
/// limits (and WebGPU) guarantee.
pub const MAX_MAP_SIZE: u32 = 8192;

/// What an image is read as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapRole {
    /// A tangent-space normal map: each texel t is the normal 2t − 1.
    NormalMap,
    /// The surface texture the colour is multiplied by.
    Texture,
}

impl MapRole {
    /// The role in words, as errors name it.
    pub fn name(self) -> &'static str {
        match self {
            MapRole::NormalMap => "normal map",
            MapRole::Texture => "texture",
        }
    }
}

/// Reads the PNG at `path` as a map of `role`, RGBA8.
pub fn load_map(path: &Path, role: MapRole) -> Result<image::RgbaImage> {
    let bytes = std::fs::read(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    decode_map(&bytes, path, role)
}

/// Decodes map bytes; `path` names the source in errors.
pub fn decode_map(bytes: &[u8], path: &Path, role: MapRole) -> Result<image::RgbaImage> {
    let bad = |reason: String| Error::Map {
        path: path.to_path_buf(),
        role: role.name(),
        reason,
    };
    let what = format!("a {} image", role.name());
    let img = decode_png(bytes, (MAX_MAP_SIZE, MAX_MAP_SIZE), &what, &bad)?;
    Ok(img.to_rgba8())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_png_is_read_as_stored_and_other_bytes_are_refused_by_name() {
        let mut img = image::RgbaImage::new(2, 1);
        img.put_pixel(1, 0, image::Rgba([128, 128, 255, 255]));
        let mut bytes = Vec::new();
        img.write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .unwrap();
        let read = decode_map(&bytes, Path::new("n.png"), MapRole::NormalMap).unwrap();
        assert_eq!(read, img);
        let jpeg = [0xff, 0xd8, 0xff, 0xe0, 0, 0x10, b'J', b'F', b'I', b'F', 0];
        let e = decode_map(&jpeg, Path::new("gravel.jpg"), MapRole::Texture).unwrap_err();
        assert_eq!(
            e.to_string(),
            "gravel.jpg: unreadable texture image: not a PNG image (it looks like JPEG)"
        );
    }
}
