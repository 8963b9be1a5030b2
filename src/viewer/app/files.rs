//! Models, ramps and shaders from files: choosing them, reloading them when they change, and
//! the errors shown when they do not load (the last good one stays in use).

use std::path::{Path, PathBuf};

use crate::assets::ramps::{load_ramp, resolve_ramp, RampRole};
use crate::gpu::render::Renderer;
use crate::viewer::app::{ramp_watch, App};
use crate::viewer::gfx::Gfx;
use crate::viewer::setup::{load_shaders, shader_dir};
use crate::viewer::watch::Watch;

impl App {
    pub(super) fn open_file(&mut self, gfx: &mut Gfx, path: &Path) {
        let is_obj = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("obj"));
        if !is_obj {
            self.errors.model = Some(format!("{}: not an .obj model", path.display()));
            return;
        }
        let i = self.setup.catalog.add_file(path);
        self.select_model(gfx, i);
    }

    pub(super) fn select_model(&mut self, gfx: &mut Gfx, i: usize) {
        if !gfx.models.contains_key(&i) {
            match self.setup.catalog.load(i) {
                Ok(mesh) => {
                    gfx.models.insert(i, gfx.renderer.upload_model(&mesh));
                }
                Err(e) => {
                    self.errors.model = Some(e.to_string());
                    return;
                }
            }
        }
        self.errors.model = None;
        self.state.selected = i;
    }

    pub(super) fn set_ramp(&mut self, gfx: &mut Gfx, role: RampRole, spec: &str) {
        match resolve_ramp(role, spec) {
            Ok(ramp) => {
                match role {
                    RampRole::Diffuse => {
                        self.setup.diffuse = ramp;
                        self.ramps.diffuse = spec.to_string();
                        self.diffuse_watch = ramp_watch(spec, role);
                    }
                    RampRole::Specular => {
                        self.setup.specular = ramp;
                        self.ramps.specular = spec.to_string();
                        self.specular_watch = ramp_watch(spec, role);
                    }
                }
                *self.errors.ramp(role) = None;
                gfx.ramps = gfx
                    .renderer
                    .upload_ramps(&self.setup.diffuse, &self.setup.specular);
            }
            Err(e) => *self.errors.ramp(role) = Some(e.to_string()),
        }
    }

    /// Reloads what changed on disk; what no longer loads is shown and the last good one kept.
    pub(super) fn poll_files(&mut self, gfx: &mut Gfx) {
        if let Some(dir) = shader_dir(&self.setup.args).map(Path::to_path_buf) {
            if self.shader_watch.as_mut().is_some_and(Watch::changed) {
                let rebuilt = load_shaders(&self.setup.args)
                    .and_then(|s| Renderer::from_set(&gfx.gpu, &s).map(|r| (s, r)));
                match rebuilt {
                    Ok((sources, renderer)) => {
                        gfx.renderer = renderer;
                        // The ramp bind group belongs to the pipelines' layout.
                        gfx.ramps = gfx
                            .renderer
                            .upload_ramps(&self.setup.diffuse, &self.setup.specular);
                        self.setup.shaders = sources;
                        self.errors.shader = None;
                        self.notice = format!("shaders reloaded from {}", dir.display());
                        eprintln!("artrender: {}", self.notice);
                    }
                    Err(e) => {
                        eprintln!("artrender: shader error: {e}");
                        self.errors.shader = Some(e.to_string());
                    }
                }
            }
        }
        for role in [RampRole::Diffuse, RampRole::Specular] {
            let (watch, spec) = match role {
                RampRole::Diffuse => (&mut self.diffuse_watch, &self.ramps.diffuse),
                RampRole::Specular => (&mut self.specular_watch, &self.ramps.specular),
            };
            if watch.as_mut().is_some_and(Watch::changed) {
                let spec = spec.clone();
                match load_ramp(Path::new(&spec)) {
                    Ok(_) => {
                        self.set_ramp(gfx, role, &spec);
                        self.notice = format!("{spec} reloaded");
                    }
                    Err(e) => *self.errors.ramp(role) = Some(e.to_string()),
                }
            }
        }
    }

    /// The first free `artrender-NNNN.png` in the screenshot folder.
    pub(super) fn screenshot_path(&self) -> PathBuf {
        let dir = &self.setup.args.screenshot_dir;
        (1..)
            .map(|n| dir.join(format!("artrender-{n:04}.png")))
            .find(|p| !p.exists())
            .expect("a free name")
    }
}
