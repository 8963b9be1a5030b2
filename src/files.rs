//! Files written safely: checks before any work, PNG images and text renamed into place, folders
//! made, and exports that keep a user's edits. Every command writes through these.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// Checks, before any GPU work, that a file can be created at `path`: it is not a folder, and
/// its folder exists and is writable. A probe file is created beside it and removed again.
pub fn check_writable(path: &Path) -> Result<()> {
    let write_err = |source| Error::Write {
        path: path.to_path_buf(),
        source,
    };
    if path.is_dir() || path.file_name().is_none() {
        return Err(Error::Usage(format!(
            "{}: is a folder; give the file to write, such as out.png",
            path.display()
        )));
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let probe = dir.join(format!(".artrender-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(write_err)?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Writes a PNG to a temporary name beside `path` and renames it into place, so a reader never
/// sees a half-written file.
pub fn save_png(img: &image::RgbaImage, path: &Path) -> Result<()> {
    let write_err = |source| Error::Write {
        path: path.to_path_buf(),
        source,
    };
    let file_name = path
        .file_name()
        .ok_or_else(|| write_err(std::io::ErrorKind::InvalidInput.into()))?;
    let tmp = path.with_file_name(format!(".{}.partial", file_name.to_string_lossy()));
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )
    .map_err(|e| write_err(std::io::Error::other(e)))?;
    std::fs::write(&tmp, &bytes).map_err(write_err)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        write_err(e)
    })
}

/// Checks that `path` names a PNG file: artrender writes no other image format, and a `.jpg`
/// holding PNG bytes would mislead whatever opens it.
pub fn check_png_name(path: &Path) -> Result<()> {
    let is_png = path
        .extension()
        .is_some_and(|x| x.eq_ignore_ascii_case("png"));
    if is_png {
        return Ok(());
    }
    let ends = match path.extension() {
        Some(x) => format!("its name ends in .{}", x.to_string_lossy()),
        None => "its name has no extension".to_string(),
    };
    Err(Error::Usage(format!(
        "{}: artrender writes PNG images only, and {ends}: give a name ending in .png",
        path.display()
    )))
}

/// Makes sure the folder `dir` exists, creating it (and its parents) if missing. A file in its
/// place is named as such, not reported as the operating system's "file exists".
pub fn ensure_dir(dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        return Err(Error::Usage(format!(
            "{}: is a file, not a folder",
            dir.display()
        )));
    }
    std::fs::create_dir_all(dir).map_err(|source| Error::Write {
        path: dir.to_path_buf(),
        source,
    })
}

/// Writes `files` (name, text) into `dir` (created if missing) and returns their paths.
///
/// A file already there with other contents (a user's edits of an earlier export) is kept,
/// and the export refused naming every such file, unless `force`; files that hold exactly what
/// would be written are left as they are. Nothing is written when anything is refused.
pub fn export_files(dir: &Path, files: &[(&str, String)], force: bool) -> Result<Vec<PathBuf>> {
    ensure_dir(dir)?;
    let mut differing = Vec::new();
    for (name, text) in files {
        let path = dir.join(name);
        if path.is_dir() {
            return Err(Error::Usage(format!(
                "{}: is a folder, where the file {name} would be written",
                path.display()
            )));
        }
        match std::fs::read(&path) {
            Ok(old) if old != text.as_bytes() => differing.push(*name),
            Ok(_) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(source) => return Err(Error::Read { path, source }),
        }
    }
    if !differing.is_empty() && !force {
        return Err(Error::Usage(format!(
            "{}: not overwriting {} {}, which {} from what would be written (your edits?); \
             export into another folder, or pass --force to overwrite",
            dir.display(),
            if differing.len() == 1 {
                "the file"
            } else {
                "the files"
            },
            differing.join(", "),
            if differing.len() == 1 {
                "differs"
            } else {
                "differ"
            }
        )));
    }
    files
        .iter()
        .map(|(name, text)| {
            let path = dir.join(name);
            write_atomic(&path, text.as_bytes())?;
            Ok(path)
        })
        .collect()
}

/// Writes `bytes` to a temporary name beside `path` and renames it into place.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let err = |source| Error::Write {
        path: path.to_path_buf(),
        source,
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.partial"));
    std::fs::write(&tmp, bytes).map_err(err)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        err(e)
    })
}
