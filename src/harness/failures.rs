//! Failure records a person can act on: the minimal failing case as JSON (inputs, GPU value,
//! reference value, interval, distance in ULP, adapter and driver) and, for image checks, the
//! GPU result, the reference, an error mask and an amplified difference heat map as PNG files.
//!
//! Records go under `target/artrender-failures/` (relative to the working directory), or the
//! folder named by `ARTRENDER_FAILURES`. Nothing is written when everything passes.

use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use crate::error::{Error, Result};
use crate::files::save_png;
use crate::reference::interval::Interval;

/// The environment variable that overrides the failure folder.
pub const FAILURES_ENV: &str = "ARTRENDER_FAILURES";

/// The folder failure records go to.
pub fn failures_dir() -> PathBuf {
    std::env::var_os(FAILURES_ENV)
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new("target").join("artrender-failures"))
}

/// An interval as JSON.
pub fn interval(i: Interval) -> Value {
    json!({ "lo": i.lo, "hi": i.hi })
}

/// The adapter as JSON.
pub fn adapter(info: &wgpu::AdapterInfo) -> Value {
    json!({
        "name": info.name,
        "backend": format!("{:?}", info.backend),
        "device_type": format!("{:?}", info.device_type),
        "driver": info.driver,
        "driver_info": info.driver_info,
    })
}

/// The file in a failure folder that lists, one name a line, the files artrender wrote there,
/// so that a later run removes exactly those and never a file of anyone else's.
pub const WRITTEN_LIST: &str = ".artrender-written";

/// Adds `name` to the folder's list of files artrender wrote (see [`WRITTEN_LIST`]).
fn remember(dir: &Path, name: &str) -> Result<()> {
    use std::io::Write;
    let list = dir.join(WRITTEN_LIST);
    let known = std::fs::read_to_string(&list).unwrap_or_default();
    if known.lines().any(|l| l == name) {
        return Ok(());
    }
    let err = |source| Error::Write {
        path: list.clone(),
        source,
    };
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&list)
        .map_err(err)?;
    writeln!(file, "{name}").map_err(err)
}

/// Removes the files an earlier run wrote into the failure folder `dir` (the records and
/// pictures of old failures), as listed in its [`WRITTEN_LIST`], and the list itself. Files
/// that artrender did not write are left alone; a folder without a list is left as it is.
pub fn remove_written(dir: &Path) -> Result<()> {
    let list = dir.join(WRITTEN_LIST);
    let Ok(known) = std::fs::read_to_string(&list) else {
        return Ok(());
    };
    for name in known.lines() {
        // Only plain names of this folder: a list that was edited cannot reach elsewhere.
        let plain = !name.is_empty() && !name.contains(['/', '\\']) && name != ".." && name != ".";
        if plain {
            let _ = std::fs::remove_file(dir.join(name));
        }
    }
    std::fs::remove_file(&list).map_err(|source| Error::Write { path: list, source })
}

/// A file-name-safe form of a check name.
fn safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect()
}

/// Writes `record` as `<dir>/<name>.json` (to a temporary name, then renamed) and returns the
/// path.
pub fn write_record(name: &str, record: &Value) -> Result<PathBuf> {
    write_record_in(&failures_dir(), name, record)
}

/// [`write_record`] into the folder `dir`.
pub fn write_record_in(dir: &Path, name: &str, record: &Value) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Write {
        path: dir.to_path_buf(),
        source,
    })?;
    let file_name = format!("{}.json", safe(name));
    remember(dir, &file_name)?;
    let path = dir.join(&file_name);
    let tmp = dir.join(format!(".{}.json.partial", safe(name)));
    let text = serde_json::to_string_pretty(record).map_err(|e| Error::Gpu(e.to_string()))?;
    std::fs::write(&tmp, text).map_err(|source| Error::Write {
        path: tmp.clone(),
        source,
    })?;
    std::fs::rename(&tmp, &path).map_err(|source| Error::Write {
        path: path.clone(),
        source,
    })?;
    Ok(path)
}

/// How a pixel of an image check came out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PixelVerdict {
    /// Not part of the check (background).
    Skipped,
    /// Inside its interval.
    Pass,
    /// Either answer is allowed.
    Ambiguous,
    /// Outside its interval.
    Fail,
}

/// Writes `<name>-gpu.png`, `<name>-reference.png`, `<name>-mask.png` (green pass, red fail,
/// yellow ambiguous, black skipped) and `<name>-heat.png` (the largest channel difference,
/// amplified 16×) and returns the folder.
pub fn write_images(
    name: &str,
    gpu: &image::RgbaImage,
    reference: &image::RgbaImage,
    verdicts: &[PixelVerdict],
) -> Result<PathBuf> {
    write_images_in(&failures_dir(), name, gpu, reference, verdicts)
}

/// [`write_images`] into the folder `dir`.
pub fn write_images_in(
    dir: &Path,
    name: &str,
    gpu: &image::RgbaImage,
    reference: &image::RgbaImage,
    verdicts: &[PixelVerdict],
) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Write {
        path: dir.to_path_buf(),
        source,
    })?;
    let (w, h) = gpu.dimensions();
    let mask = image::RgbaImage::from_fn(w, h, |x, y| {
        image::Rgba(match verdicts[(y * w + x) as usize] {
            PixelVerdict::Skipped => [0, 0, 0, 255],
            PixelVerdict::Pass => [0, 200, 0, 255],
            PixelVerdict::Ambiguous => [230, 210, 0, 255],
            PixelVerdict::Fail => [230, 0, 0, 255],
        })
    });
    let heat = image::RgbaImage::from_fn(w, h, |x, y| {
        let (a, b) = (gpu.get_pixel(x, y).0, reference.get_pixel(x, y).0);
        let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0);
        let v = (u32::from(d) * 16).min(255) as u8;
        image::Rgba([v, v / 3, 255 - v, 255])
    });
    let n = safe(name);
    for (kind, image) in [
        ("gpu", gpu),
        ("reference", reference),
        ("mask", &mask),
        ("heat", &heat),
    ] {
        let file_name = format!("{n}-{kind}.png");
        remember(dir, &file_name)?;
        save_png(image, &dir.join(file_name))?;
    }
    Ok(dir.to_path_buf())
}

/// A float colour as an 8-bit pixel (clamped), for the failure pictures.
pub fn to_rgba8(c: [f32; 4]) -> image::Rgba<u8> {
    image::Rgba(c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8))
}
