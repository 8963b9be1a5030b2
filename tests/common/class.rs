//! Submissions for `artrender grade`: the exported solution or one of its wrong variants, in
//! either naming, as a folder or packed as a `.zip` or `.tar.gz`. Shared by `tests/suite/grade.rs` and
//! `examples/make_class.rs` (the benchmark's class of 100).

use std::io::Write;
use std::path::Path;

use artrender::glsl::dialect::{Dialect, COURSE};
use artrender::glsl::{GlslFile, GlslSources};

use super::variants::GLSL_VARIANTS;

/// Writes the six files into `dir` (created): the solution in `dialect`, with the wrong variant
/// `variant` (an index of [`GLSL_VARIANTS`]) applied where given.
pub fn write_submission(dir: &Path, dialect: &str, variant: Option<usize>) {
    let d: &'static Dialect = Dialect::by_name(dialect).expect("a dialect");
    let solution = GlslSources::solution_in(d);
    std::fs::create_dir_all(dir).unwrap();
    for f in GlslFile::ALL {
        let mut text = solution.source(f).to_string();
        if let Some(k) = variant {
            let (slip, file, from, to) = GLSL_VARIANTS[k];
            if file == f.file_name() {
                // The variants are written in the course's names.
                let (from, to) = (d.rename_from(&COURSE, from), d.rename_from(&COURSE, to));
                assert!(text.contains(&from), "{slip}: {file} lacks {from:?}");
                text = text.replace(&from, &to);
            }
        }
        std::fs::write(dir.join(f.file_name()), text).unwrap();
    }
}

/// Every file under `src`, as (path relative to `src`, bytes), sorted.
fn files_under(src: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p
                    .strip_prefix(src)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                out.push((rel, std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

/// Packs every file under `src` into the zip `dest`, each path under `prefix/`.
pub fn zip_folder(src: &Path, dest: &Path, prefix: &str) {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(dest).unwrap());
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for (rel, bytes) in files_under(src) {
        zip.start_file(format!("{prefix}/{rel}"), opts).unwrap();
        zip.write_all(&bytes).unwrap();
    }
    zip.finish().unwrap();
}

/// Packs every file under `src` into the gzipped tar `dest`, each path under `prefix/`.
pub fn tar_gz_folder(src: &Path, dest: &Path, prefix: &str) {
    let gz = flate2::write::GzEncoder::new(
        std::fs::File::create(dest).unwrap(),
        flate2::Compression::default(),
    );
    let mut tar = tar::Builder::new(gz);
    for (rel, bytes) in files_under(src) {
        let mut header = tar::Header::new_gnu();
        header.set_size(bytes.len() as u64);
        header.set_mode(0o644);
        header.set_cksum();
        tar.append_data(&mut header, format!("{prefix}/{rel}"), bytes.as_slice())
            .unwrap();
    }
    tar.into_inner().unwrap().finish().unwrap();
}
