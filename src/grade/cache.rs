//! Content hashes: a submission whose hash is the one its row in the previous `grades.json`
//! was made for is not graded again. The hash covers what decides the verdicts: the shader files'
//! names and bytes (for an archive, the archive's bytes; for a folder without the six files,
//! the reason), the seed, `--cases`, `--dialect`, `--course`, `--backend` and artrender's version.

use std::path::Path;

use sha2::{Digest, Sha256};

/// What every hash of one grading run shares.
#[derive(Clone, Debug)]
pub struct HashParams<'a> {
    /// The seed.
    pub seed: u64,
    /// `--cases`.
    pub cases: u32,
    /// `--dialect`.
    pub dialect: Option<&'a str>,
    /// `--course`.
    pub course: Option<&'a str>,
    /// `--backend`.
    pub backend: &'a str,
}

fn start(p: &HashParams<'_>) -> Sha256 {
    let mut h = Sha256::new();
    h.update(format!(
        "artrender {}\0seed {}\0cases {}\0dialect {}\0course {}\0backend {}\0",
        env!("CARGO_PKG_VERSION"),
        p.seed,
        p.cases,
        p.dialect.unwrap_or("detected"),
        p.course.unwrap_or("detected"),
        p.backend
    ));
    h
}

fn hex(h: Sha256) -> String {
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// The hash of `files` in `dir` (the C++ course's six, or a WebGL2 term's); a file that cannot
/// be read hashes as its error.
pub fn of_shaders(dir: &Path, files: &[&str], p: &HashParams<'_>) -> String {
    let mut h = start(p);
    for f in files {
        h.update(f.as_bytes());
        match std::fs::read(dir.join(f)) {
            Ok(bytes) => {
                h.update((bytes.len() as u64).to_le_bytes());
                h.update(&bytes);
            }
            Err(e) => h.update(format!("\0unreadable {e}\0")),
        }
    }
    hex(h)
}

/// The hash of a file's bytes (an archive), read in blocks.
pub fn of_file(path: &Path, p: &HashParams<'_>) -> String {
    let mut h = start(p);
    h.update(b"archive\0");
    match std::fs::File::open(path) {
        Ok(mut f) => {
            let mut block = vec![0u8; 1 << 16];
            loop {
                match std::io::Read::read(&mut f, &mut block) {
                    Ok(0) => break,
                    Ok(n) => h.update(&block[..n]),
                    Err(e) => {
                        h.update(format!("\0unreadable {e}\0"));
                        break;
                    }
                }
            }
        }
        Err(e) => h.update(format!("\0unreadable {e}\0")),
    }
    hex(h)
}

/// The hash of an entry that could not be graded, by what was wrong with it.
pub fn of_problem(problem: &str, p: &HashParams<'_>) -> String {
    let mut h = start(p);
    h.update(b"problem\0");
    h.update(problem.as_bytes());
    hex(h)
}
