//! The entries of a submissions folder, the folder inside each that holds the shader files (the
//! C++ course's six, or a WebGL2 term's in a student's repository), and archives unpacked
//! safely: never beside the input, nothing outside the destination (no `..`, no absolute paths,
//! no links), a bound on the unpacked size and the number of files, and a repository's
//! `node_modules` and `.git` left packed.

use std::io::Read;
use std::path::{Component, Path, PathBuf};

use crate::glsl::terms::Term;

/// The most bytes one archive may unpack to.
pub const MAX_UNPACKED_BYTES: u64 = 64 << 20;
/// The most entries one archive may hold.
pub const MAX_ARCHIVE_ENTRIES: usize = 10_000;

/// What kind of entry a submission is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A folder.
    Folder,
    /// A `.zip` archive.
    Zip,
    /// A `.tar.gz` or `.tgz` archive.
    TarGz,
    /// A `.tar` archive.
    Tar,
    /// Anything else: a row that says so.
    Other,
}

/// One entry of the submissions folder.
#[derive(Clone, Debug)]
pub struct Entry {
    /// The student: the file name without the archive's extension.
    pub name: String,
    /// The file name in the submissions folder.
    pub file_name: String,
    /// Its path.
    pub path: PathBuf,
    /// Its kind.
    pub kind: Kind,
}

/// The entries of `dir`, sorted by name; hidden ones (`.name`) are left out.
pub fn entries(dir: &Path) -> std::io::Result<Vec<Entry>> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir)? {
        let e = e?;
        let file_name = e.file_name().to_string_lossy().into_owned();
        if file_name.starts_with('.') {
            continue;
        }
        let path = e.path();
        let lower = file_name.to_lowercase();
        let (kind, name) = if path.is_dir() {
            (Kind::Folder, file_name.clone())
        } else if let Some(stem) = strip_suffix_ci(&file_name, &lower, ".zip") {
            (Kind::Zip, stem)
        } else if let Some(stem) = strip_suffix_ci(&file_name, &lower, ".tar.gz")
            .or_else(|| strip_suffix_ci(&file_name, &lower, ".tgz"))
        {
            (Kind::TarGz, stem)
        } else if let Some(stem) = strip_suffix_ci(&file_name, &lower, ".tar") {
            (Kind::Tar, stem)
        } else {
            (Kind::Other, file_name.clone())
        };
        out.push(Entry {
            name,
            file_name,
            path,
            kind,
        });
    }
    out.sort_by(|a, b| a.name.cmp(&b.name).then(a.file_name.cmp(&b.file_name)));
    Ok(out)
}

/// The archive formats `grade` reads, in words.
pub const READ_FORMATS: &str = "folders, .zip, .tar, .tar.gz and .tgz archives";

/// Archive formats that are not read, by file-name ending.
const UNREAD_ARCHIVES: [&str; 9] = [
    ".tar.bz2", ".tbz2", ".tbz", ".tar.xz", ".txz", ".7z", ".rar", ".bz2", ".xz",
];

/// Why an entry that is neither a folder nor a read archive is not a submission, in one line.
pub fn not_a_submission(file_name: &str) -> String {
    let lower = file_name.to_lowercase();
    match UNREAD_ARCHIVES.iter().find(|ext| lower.ends_with(*ext)) {
        Some(ext) => format!(
            "a {ext} archive, which is not read: grade reads {READ_FORMATS}; unpack it into a folder"
        ),
        None => format!("not a submission: grade reads {READ_FORMATS}"),
    }
}

/// The archives directly in `dir` (a student's folder that holds only their zip).
pub fn archives_in(dir: &Path) -> Vec<(PathBuf, Kind)> {
    let mut out: Vec<(PathBuf, Kind)> = entries(dir)
        .unwrap_or_default()
        .into_iter()
        .filter(|e| matches!(e.kind, Kind::Zip | Kind::TarGz | Kind::Tar))
        .map(|e| (e.path, e.kind))
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

fn strip_suffix_ci(name: &str, lower: &str, suffix: &str) -> Option<String> {
    lower
        .ends_with(suffix)
        .then(|| name[..name.len() - suffix.len()].to_string())
}

pub use crate::glsl::find::relative;

/// The folder of a submission's shader files, the term they were read as, and a note where
/// there was a choice.
#[derive(Clone, Debug)]
pub struct Shaders {
    /// The folder.
    pub dir: PathBuf,
    /// What was chosen and why (identical copies elsewhere), in one line.
    pub note: Option<String>,
    /// The WebGL2 term of the files, and why it was chosen; `None` for the C++ course's six.
    pub term: Option<(&'static Term, String)>,
}

/// Whether `files` of folders `a` and `b` hold the same bytes (a file missing from both is
/// the same).
fn same_files(files: &[&str], a: &Path, b: &Path) -> bool {
    files.iter().all(
        |f| match (std::fs::read(a.join(f)), std::fs::read(b.join(f))) {
            (Ok(x), Ok(y)) => x == y,
            (Err(_), Err(_)) => true,
            _ => false,
        },
    )
}

/// Of `folders`, sorted nearest the top first, the one to grade: the only one, or the first
/// of identical copies with a note naming the others; or why none, where they differ.
fn one_of(
    root: &Path,
    folders: &[PathBuf],
    files: &[&str],
    what: &str,
) -> Result<Option<(PathBuf, Option<String>)>, String> {
    let rel = |p: &Path| relative(root, p);
    match folders {
        [] => Ok(None),
        [one] => Ok(Some((one.clone(), None))),
        [first, rest @ ..] if rest.iter().all(|p| same_files(files, first, p)) => {
            let others: Vec<String> = rest.iter().map(|p| rel(p)).collect();
            Ok(Some((
                first.clone(),
                Some(format!(
                    "{what} in {} are graded; {} {} an identical copy",
                    rel(first),
                    others.join(" and "),
                    if others.len() == 1 { "holds" } else { "hold" }
                )),
            )))
        }
        all => {
            let mut names: Vec<String> = all.iter().map(|p| rel(p)).collect();
            names.sort();
            Err(format!(
                "{} folders hold {what}: {}; a submission must hold one set",
                names.len(),
                names.join(" and ")
            ))
        }
    }
}

/// The folder under `root` of a WebGL2 term's files (`course` where given, else the term the
/// files show): `None` where no folder holds toon.frag or myphong.frag.
fn find_webgl_shaders(
    root: &Path,
    course: Option<&'static Term>,
) -> Option<Result<Shaders, String>> {
    let found = crate::glsl::terms::webgl_folders(root);
    if found.is_empty() {
        return None;
    }
    let mut folders: Vec<(PathBuf, &'static Term, String)> = found
        .into_iter()
        .filter_map(|(dir, shown)| match (course, shown) {
            (Some(t), _) => Some((dir, t, "chosen with --course".to_string())),
            (None, Some((t, why))) => Some((dir, t, why)),
            (None, None) => None,
        })
        .collect();
    folders.sort_by_key(|(p, _, _)| (p.components().count(), p.clone()));
    let (_, term, why) = folders.first()?.clone();
    let dirs: Vec<PathBuf> = folders
        .iter()
        .filter(|(_, t, _)| t.name == term.name)
        .map(|(p, _, _)| p.clone())
        .collect();
    let what = format!("the {} course's files", term.title);
    Some(one_of(root, &dirs, term.files, &what).map(|chosen| {
        let (dir, note) = chosen.expect("one folder at least");
        Shaders {
            dir,
            note,
            term: Some((term, why)),
        }
    }))
}

/// The folder under `root` that holds a submission's files, or why there is none, in one line:
/// the C++ course's six, or a WebGL2 term's (`course` where given). Hidden folders,
/// `__MACOSX`, `node_modules` (and for a WebGL2 repository `dist`, `build` and the like) are not
/// searched, nor are links followed ([`crate::glsl::find::search`]). Identical copies
/// (`shaders/` and `build/shaders/`) are one set: the copy nearest the top is taken, with a note
/// naming the others.
pub fn find_shaders(root: &Path, course: Option<&'static Term>) -> Result<Shaders, String> {
    use crate::glsl::terms::Era;
    if let Some(t) = course.filter(|t| t.era == Era::WebGl2) {
        return find_webgl_shaders(root, Some(t)).unwrap_or_else(|| {
            Err(format!(
                "no folder holds toon.frag or myphong.frag of the {} course (given with --course)",
                t.title
            ))
        });
    }
    let files = crate::glsl::find::file_names();
    let found = crate::glsl::find::search(root);
    let rel = |p: &Path| relative(root, p);
    let mut complete = found.complete();
    complete.sort_by_key(|p| (p.components().count(), p.to_path_buf()));
    let complete: Vec<PathBuf> = complete.iter().map(|p| p.to_path_buf()).collect();
    if let Some((dir, note)) = one_of(root, &complete, &files, "the six files")? {
        return Ok(Shaders {
            dir,
            note,
            term: None,
        });
    }
    // A repository of the WebGL2 course: its term's files.
    if course.is_none() {
        if let Some(found) = find_webgl_shaders(root, None) {
            return found;
        }
    }
    let Some((dir, held)) = found.fullest() else {
        return Err(format!(
            "none of the six files ({}) is in it",
            files.join(", ")
        ));
    };
    let missing: Vec<&str> = files
        .iter()
        .filter(|f| !held.contains(f))
        .copied()
        .collect();
    Err(format!(
        "no folder holds all six files: {} holds {} but not {}",
        rel(dir),
        held.join(", "),
        missing.join(", ")
    ))
}

/// Unpacks `archive` into `dest` (which must not exist yet: it is made under a temporary name
/// and renamed into place). Every refusal is one line: `archive is corrupt: ...`, `archive
/// holds a link: ...`, `archive is too large: ...`.
pub fn unpack(archive: &Path, kind: Kind, dest: &Path) -> Result<(), String> {
    let name = dest
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dest.with_file_name(format!(".{name}.partial"));
    let _ = std::fs::remove_dir_all(&tmp);
    let _ = std::fs::remove_dir_all(dest);
    std::fs::create_dir_all(&tmp).map_err(|e| format!("{}: cannot write: {e}", tmp.display()))?;
    let result = match kind {
        Kind::Zip => unpack_zip(archive, &tmp),
        Kind::TarGz => unpack_tar(archive, &tmp, true),
        Kind::Tar => unpack_tar(archive, &tmp, false),
        _ => Err("not an archive".to_string()),
    };
    match result {
        Ok(()) => std::fs::rename(&tmp, dest).map_err(|e| {
            let _ = std::fs::remove_dir_all(&tmp);
            format!("{}: cannot write: {e}", dest.display())
        }),
        Err(e) => {
            let _ = std::fs::remove_dir_all(&tmp);
            Err(e)
        }
    }
}

/// Folders of an archive that are not unpacked: a repository's packages and history (npm's
/// `node_modules` holds links of its own, and thousands of files).
const NOT_UNPACKED: [&str; 2] = ["node_modules", ".git"];

/// Whether the member `name` lies in a folder that is not unpacked ([`NOT_UNPACKED`]).
fn not_unpacked(name: &str) -> bool {
    name.split(['/', '\\'])
        .any(|part| NOT_UNPACKED.contains(&part))
}

/// Checks an archive member's path: relative, never climbing out; returns it.
fn safe_path(name: &str) -> Result<PathBuf, String> {
    let path = Path::new(name);
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::Normal(n) => out.push(n),
            Component::CurDir => {}
            Component::ParentDir => {
                return Err(format!(
                    "archive holds a path that climbs out of its folder: {name}"
                ))
            }
            Component::RootDir | Component::Prefix(_) => {
                return Err(format!("archive holds an absolute path: {name}"))
            }
        }
    }
    if name.contains('\\') {
        // A Windows path (`..\x`, `C:\x`) reads as one name on Unix: refuse what it would be.
        let parts: Vec<&str> = name.split('\\').collect();
        if parts.contains(&"..") {
            return Err(format!(
                "archive holds a path that climbs out of its folder: {name}"
            ));
        }
        if name.starts_with('\\') || parts[0].ends_with(':') {
            return Err(format!("archive holds an absolute path: {name}"));
        }
        // A zip made on Windows (`Assignment5\shaders\phong.frag`): its backslashes are
        // separators.
        return Ok(name
            .split(['\\', '/'])
            .filter(|p| !p.is_empty() && *p != ".")
            .collect());
    }
    Ok(out)
}

/// Adds `size` to the running total, refusing past the bounds.
fn account(total: &mut u64, count: &mut usize, size: u64) -> Result<(), String> {
    *count += 1;
    if *count > MAX_ARCHIVE_ENTRIES {
        return Err(format!(
            "archive is too large: more than {MAX_ARCHIVE_ENTRIES} entries"
        ));
    }
    *total = total.saturating_add(size);
    if *total > MAX_UNPACKED_BYTES {
        return Err(format!(
            "archive is too large: it unpacks to more than {} MiB",
            MAX_UNPACKED_BYTES >> 20
        ));
    }
    Ok(())
}

/// Writes one member, reading at most what is left of the bound (a member may lie about its
/// size).
fn write_member(reader: &mut dyn Read, to: &Path, total: &mut u64) -> Result<(), String> {
    if let Some(parent) = to.parent() {
        std::fs::create_dir_all(parent)
            .map_err(|e| format!("{}: cannot write: {e}", parent.display()))?;
    }
    let mut file =
        std::fs::File::create(to).map_err(|e| format!("{}: cannot write: {e}", to.display()))?;
    let left = MAX_UNPACKED_BYTES.saturating_sub(*total);
    let copied = std::io::copy(&mut reader.take(left + 1), &mut file)
        .map_err(|e| format!("archive is corrupt: {}", words(&e.to_string())))?;
    *total += copied;
    if *total > MAX_UNPACKED_BYTES {
        return Err(format!(
            "archive is too large: it unpacks to more than {} MiB",
            MAX_UNPACKED_BYTES >> 20
        ));
    }
    Ok(())
}

/// An error message as words: the first letter lower case, no trailing full stop.
fn words(s: &str) -> String {
    let s = s.trim().trim_end_matches('.');
    let mut c = s.chars();
    match c.next() {
        Some(f) if c.clone().next().is_some_and(|n| n.is_lowercase()) => {
            f.to_lowercase().chain(c).collect()
        }
        _ => s.to_string(),
    }
}

fn unpack_zip(archive: &Path, dest: &Path) -> Result<(), String> {
    let file = std::fs::File::open(archive).map_err(|e| format!("cannot read: {e}"))?;
    let mut zip = zip::ZipArchive::new(file)
        .map_err(|e| format!("archive is corrupt: {}", words(&e.to_string())))?;
    let (mut declared, mut count, mut total) = (0u64, 0usize, 0u64);
    // Every member's path and kind first, so that a refused archive writes nothing.
    for i in 0..zip.len() {
        let f = zip
            .by_index(i)
            .map_err(|e| format!("archive is corrupt: {}", words(&e.to_string())))?;
        if not_unpacked(f.name()) {
            continue;
        }
        if f.is_symlink() {
            return Err(format!("archive holds a link: {}", f.name()));
        }
        safe_path(f.name())?;
        account(&mut declared, &mut count, f.size())?;
    }
    for i in 0..zip.len() {
        let mut f = zip
            .by_index(i)
            .map_err(|e| format!("archive is corrupt: {}", words(&e.to_string())))?;
        if not_unpacked(f.name()) {
            continue;
        }
        let rel = safe_path(f.name())?;
        let to = dest.join(rel);
        if f.is_dir() {
            std::fs::create_dir_all(&to)
                .map_err(|e| format!("{}: cannot write: {e}", to.display()))?;
        } else {
            write_member(&mut f, &to, &mut total)?;
        }
    }
    Ok(())
}

/// Unpacks a `.tar` archive, gzip-compressed where `gz`.
fn unpack_tar(archive: &Path, dest: &Path, gz: bool) -> Result<(), String> {
    let open = || -> Result<tar::Archive<Box<dyn Read>>, String> {
        let file = std::fs::File::open(archive).map_err(|e| format!("cannot read: {e}"))?;
        let reader: Box<dyn Read> = if gz {
            Box::new(flate2::read::GzDecoder::new(file))
        } else {
            Box::new(file)
        };
        Ok(tar::Archive::new(reader))
    };
    let corrupt = |e: std::io::Error| format!("archive is corrupt: {}", words(&e.to_string()));
    // First pass: every member's path and kind (refused archives write nothing); the second
    // writes.
    for pass in 0..2 {
        let mut tar = open()?;
        let (mut count, mut total) = (0usize, 0u64);
        for member in tar.entries().map_err(corrupt)? {
            let mut member = member.map_err(corrupt)?;
            let name = String::from_utf8_lossy(&member.path_bytes()).into_owned();
            if not_unpacked(&name) {
                continue;
            }
            let kind = member.header().entry_type();
            if kind.is_symlink() || kind.is_hard_link() {
                return Err(format!("archive holds a link: {name}"));
            }
            let rel = safe_path(&name)?;
            if kind.is_dir() {
                if pass == 1 {
                    let to = dest.join(rel);
                    std::fs::create_dir_all(&to)
                        .map_err(|e| format!("{}: cannot write: {e}", to.display()))?;
                }
                continue;
            }
            if !kind.is_file() {
                return Err(format!(
                    "archive holds something that is not a file or a folder: {name}"
                ));
            }
            let size = member.header().size().map_err(corrupt)?;
            if pass == 0 {
                account(&mut total, &mut count, size)?;
                // Read through it, so that a corrupt stream is found before anything is written.
                std::io::copy(
                    &mut (&mut member).take(MAX_UNPACKED_BYTES),
                    &mut std::io::sink(),
                )
                .map_err(corrupt)?;
            } else {
                write_member(&mut member, &dest.join(rel), &mut total)?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_paths_are_read_with_backslashes_as_separators() {
        assert_eq!(
            safe_path("Assignment5\\shaders\\phong.frag").unwrap(),
            PathBuf::from("Assignment5/shaders/phong.frag")
        );
        assert!(safe_path("a\\..\\..\\x").is_err());
    }

    #[test]
    fn paths_that_climb_out_or_are_absolute_are_refused() {
        assert!(safe_path("alice/shaders/phong.frag").is_ok());
        assert!(safe_path("./phong.frag").is_ok());
        assert!(safe_path("../phong.frag")
            .unwrap_err()
            .contains("climbs out"));
        assert!(safe_path("a/../../x").unwrap_err().contains("climbs out"));
        assert!(safe_path("/etc/passwd").unwrap_err().contains("absolute"));
        assert!(safe_path("..\\x").unwrap_err().contains("climbs out"));
        assert!(safe_path("C:\\x").unwrap_err().contains("absolute"));
    }

    #[test]
    fn messages_read_as_words() {
        assert_eq!(words("Invalid gzip header."), "invalid gzip header");
        assert_eq!(words("EOCD not found"), "EOCD not found");
    }
}
