//! Builds a class of submissions for `artrender grade` (the grading benchmark of
//! `docs/performance.md`): `cargo run --release --example make_class -- DIR [N]` writes N (default
//! 100) entries into DIR: the exported solution and each wrong variant of
//! `tests/suite/diagnosis.rs` in turn, the two namings alternating, a third of them folders nested
//! two levels down
//! (`student-007/a5-artrender/shaders/`), a third `.zip` and a third `.tar.gz` archives.

#[allow(dead_code, unreachable_pub, missing_docs)]
#[path = "../tests/common/class.rs"]
mod class;
#[allow(dead_code, unreachable_pub, missing_docs)]
#[path = "../tests/common/variants.rs"]
mod variants;

use std::path::PathBuf;

use class::{tar_gz_folder, write_submission, zip_folder};
use variants::GLSL_VARIANTS;

fn main() {
    let mut args = std::env::args().skip(1);
    let Some(dir) = args.next().map(PathBuf::from) else {
        eprintln!("usage: make_class DIR [N]");
        std::process::exit(2);
    };
    let n: usize = args
        .next()
        .map_or(100, |s| s.parse().expect("N is a number"));
    std::fs::create_dir_all(&dir).unwrap();
    let scratch = std::env::temp_dir().join(format!("artrender-make-class-{}", std::process::id()));
    for i in 0..n {
        let name = format!("student-{i:03}");
        let dialect = if i % 2 == 0 { "course" } else { "course-2018" };
        // 0: the solution; k: the k-th wrong variant.
        let k = (i / 2) % (GLSL_VARIANTS.len() + 1);
        let variant = k.checked_sub(1);
        match i % 3 {
            0 => write_submission(
                &dir.join(&name).join("a5-artrender/shaders"),
                dialect,
                variant,
            ),
            packed => {
                let src = scratch.join(&name);
                write_submission(&src.join("shaders"), dialect, variant);
                if packed == 1 {
                    zip_folder(&src, &dir.join(format!("{name}.zip")), "a5-artrender");
                } else {
                    tar_gz_folder(&src, &dir.join(format!("{name}.tar.gz")), "a5-artrender");
                }
            }
        }
        let what = variant.map_or("the solution", |v| GLSL_VARIANTS[v].0);
        println!("{name}: {what} ({dialect})");
    }
    let _ = std::fs::remove_dir_all(&scratch);
}
