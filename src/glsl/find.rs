//! Finding the six files below a folder: the walk that `grade` runs on every submission and
//! `verify --glsl` on the folder it is given, and, where no folder holds the six, what was found
//! instead and what the course names it.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::glsl::file::GlslFile;

/// How deep below the folder given the six files are looked for.
const MAX_DEPTH: usize = 8;

/// What a walk below a folder found: each folder that holds one of the six files or more, and
/// every other plain file seen, for saying what was found instead.
#[derive(Clone, Debug, Default)]
pub struct Found {
    /// Each folder holding at least one of the six files, with those it holds in the course's
    /// order, sorted by path.
    pub folders: Vec<(PathBuf, Vec<&'static str>)>,
    /// The paths of the other plain files seen, sorted.
    pub others: Vec<PathBuf>,
}

impl Found {
    /// The folders that hold all six files.
    pub fn complete(&self) -> Vec<&Path> {
        self.folders
            .iter()
            .filter(|(_, held)| held.len() == GlslFile::ALL.len())
            .map(|(p, _)| p.as_path())
            .collect()
    }

    /// The folder that holds the most of the six files (the first by path among equals), and
    /// those it holds.
    pub fn fullest(&self) -> Option<(&Path, &[&'static str])> {
        self.folders
            .iter()
            .min_by(|a, b| b.1.len().cmp(&a.1.len()).then(a.0.cmp(&b.0)))
            .map(|(p, held)| (p.as_path(), held.as_slice()))
    }
}

/// The six files' names, in the course's order.
pub fn file_names() -> [&'static str; 6] {
    GlslFile::ALL.map(GlslFile::file_name)
}

/// Walks `root` (to a depth of 8): hidden folders, `__MACOSX` and `node_modules` (a
/// repository's packages) are not searched, nor are links followed.
pub fn search(root: &Path) -> Found {
    let names = file_names();
    let mut found = Found::default();
    let mut stack = vec![(root.to_path_buf(), 0usize)];
    while let Some((dir, depth)) = stack.pop() {
        let Ok(read) = std::fs::read_dir(&dir) else {
            continue;
        };
        let mut held = Vec::new();
        for e in read.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let Ok(t) = e.file_type() else { continue };
            if t.is_dir() {
                if depth < MAX_DEPTH
                    && !name.starts_with('.')
                    && name != "__MACOSX"
                    && name != "node_modules"
                {
                    stack.push((e.path(), depth + 1));
                }
            } else if t.is_file() {
                match names.iter().find(|f| **f == name) {
                    Some(f) => held.push(*f),
                    None => found.others.push(e.path()),
                }
            }
        }
        if !held.is_empty() {
            held.sort_by_key(|f| names.iter().position(|g| g == f));
            found.folders.push((dir, held));
        }
    }
    found.folders.sort_by(|a, b| a.0.cmp(&b.0));
    found.others.sort();
    found
}

/// `path` relative to `root`, `.` for the root itself.
pub fn relative(root: &Path, path: &Path) -> String {
    match path.strip_prefix(root) {
        Ok(p) if p.as_os_str().is_empty() => ".".into(),
        Ok(p) => p.display().to_string(),
        Err(_) => path.display().to_string(),
    }
}

/// The folder `verify --glsl DIR` reads: `dir` itself where it holds the six files, else the
/// one folder below it that does. Where none does, the error says what was found instead and
/// what the course names it (a name in other letter case, `.glsl` files, a folder of WGSL
/// files), or which file is missing, in one line.
pub fn locate(dir: &Path) -> Result<PathBuf> {
    let names = file_names();
    let shader = |location: &Path, message: String| Error::Shader {
        location: location.display().to_string(),
        message,
    };
    if !dir.is_dir() {
        return Err(shader(
            dir,
            format!(
                "not a folder (verify --glsl takes the folder holding {})",
                and_list(&names)
            ),
        ));
    }
    if names.iter().all(|f| dir.join(f).is_file()) {
        return Ok(dir.to_path_buf());
    }
    let found = search(dir);
    match found.complete().as_slice() {
        [one] => return Ok(one.to_path_buf()),
        [] => {}
        many => {
            let folders: Vec<String> = many.iter().map(|p| relative(dir, p)).collect();
            return Err(shader(
                dir,
                format!(
                    "{} folders hold the six files: {}; give verify --glsl one of them",
                    many.len(),
                    and_list(&folders)
                ),
            ));
        }
    }
    // A course file's name in other letter case.
    let name_of = |p: &Path| {
        p.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    let folder_of = |p: &Path| p.parent().unwrap_or(dir).to_path_buf();
    for p in &found.others {
        let name = name_of(p);
        let held = |f: &&str| {
            found
                .folders
                .iter()
                .any(|(d, h)| *d == folder_of(p) && h.contains(f))
        };
        if let Some(course) = names
            .iter()
            .find(|f| f.eq_ignore_ascii_case(&name) && !held(f))
        {
            return Err(shader(
                &folder_of(p),
                format!("found {name}; the course names it {course} (names are case-sensitive)"),
            ));
        }
    }
    let with_extension = |ext: &str| -> Vec<&PathBuf> {
        found
            .others
            .iter()
            .filter(|p| {
                p.extension()
                    .is_some_and(|e| e.to_string_lossy().eq_ignore_ascii_case(ext))
            })
            .collect()
    };
    // The first folder holding files of `ext`, and their names.
    let first_folder = |files: &[&PathBuf]| -> Option<(PathBuf, Vec<String>)> {
        let folder = folder_of(files.first()?);
        let in_it = files
            .iter()
            .filter(|p| folder_of(p) == folder)
            .map(|p| name_of(p))
            .collect();
        Some((folder, in_it))
    };
    if let Some((folder, glsl)) = first_folder(&with_extension("glsl")) {
        return Err(shader(
            &folder,
            format!(
                "found {}; the course's files end in .vert and .frag ({})",
                match glsl.as_slice() {
                    [one] => one.clone(),
                    [first, rest @ ..] => format!(
                        "{first} and {} more .glsl file{}",
                        rest.len(),
                        if rest.len() == 1 { "" } else { "s" }
                    ),
                    [] => String::new(),
                },
                and_list(&names)
            ),
        ));
    }
    if found.folders.is_empty() {
        if let Some((folder, wgsl)) = first_folder(&with_extension("wgsl")) {
            return Err(Error::Usage(format!(
                "{} holds WGSL files ({}): `--shader {}` takes those",
                folder.display(),
                match wgsl.as_slice() {
                    [one] => one.clone(),
                    [first, ..] => format!("{first} ..."),
                    [] => String::new(),
                },
                folder.display()
            )));
        }
    }
    // A real miss: the first file missing from the folder holding the most of them.
    let (folder, held) = found.fullest().unwrap_or((dir, &[]));
    let missing = names
        .iter()
        .find(|f| !held.contains(f))
        .unwrap_or(&names[0]);
    Err(shader(
        &folder.join(missing),
        format!(
            "missing: verify --glsl needs all six course files ({})",
            names.join(", ")
        ),
    ))
}

/// `a, b and c`.
fn and_list(items: &[impl AsRef<str>]) -> String {
    match items {
        [] => String::new(),
        [one] => one.as_ref().to_string(),
        [init @ .., last] => {
            let init: Vec<&str> = init.iter().map(AsRef::as_ref).collect();
            format!("{} and {}", init.join(", "), last.as_ref())
        }
    }
}
