//! The inflated outline of the WebGL2 course (`outline.vert`, Fall 2022 on) per vertex, on
//! every adapter: artrender's solution of every term passes, so does each correct way of
//! writing it among the fixtures, and each slip fails, diagnosed as exactly it.

use artrender::glsl::es::solution;
use artrender::glsl::terms::TERMS;
use artrender::gpu::Gpu;
use artrender::harness::es_outline::{check_outline_vertex, diagnose_outline, outline_kernel};

use crate::gpu_test;
use crate::webgl_fixtures::{Expect, FIXTURES};

/// Vertices per run: enough that the share facing the camera exactly (1 in 50) and nearly
/// (1 in 10) are hundreds.
const VERTICES: usize = 20_000;

fn outline_vertices(gpu: &Gpu) {
    let file = "outline.vert";
    let terms: Vec<_> = TERMS
        .iter()
        .filter(|t| t.writes.contains(&file) && solution(t, file).is_some())
        .collect();
    assert_eq!(
        terms.len(),
        5,
        "Fall 2022 to Fall 2024 write the inflated outline"
    );
    for term in terms {
        let text = solution(term, file).unwrap();
        let kernel = outline_kernel(gpu, term, (file, file, &text)).unwrap();
        let v = check_outline_vertex(&kernel, 4, VERTICES).unwrap();
        assert_eq!(v.failing, 0, "{}: {:?}", term.name, v.failure);
        assert_eq!(v.checked, VERTICES);
        assert_eq!(v.undefined, VERTICES / 50, "{}", term.name);
    }
    for f in FIXTURES.iter().filter(|f| f.is_vertex()) {
        let text = f.text();
        let kernel = outline_kernel(gpu, f.term(), (f.file, f.file, &text));
        match (f.expect, kernel) {
            (Expect::Refused(words), Err(e)) => {
                assert!(e.to_string().contains(words), "{}: {e}", f.name)
            }
            (Expect::Refused(_), Ok(_)) => panic!("{}: accepted\n{text}", f.name),
            (_, Err(e)) => panic!("{}: refused: {e}\n{text}", f.name),
            (Expect::Passes(_), Ok(kernel)) => {
                let v = check_outline_vertex(&kernel, 5, VERTICES).unwrap();
                assert_eq!(v.failing, 0, "{}: {:?}", f.name, v.failure);
            }
            (Expect::Fails(slip), Ok(kernel)) => {
                let v = check_outline_vertex(&kernel, 5, VERTICES).unwrap();
                assert!(v.failing > 0 && v.failure.is_some(), "{} passes", f.name);
                let d = diagnose_outline(&kernel, f.term(), f.file, 5).unwrap();
                assert_eq!(d.slips, [slip], "{}: {}", f.name, d.sentence);
            }
        }
    }
}

gpu_test!(the_outline_is_held_per_vertex, super::outline_vertices);
