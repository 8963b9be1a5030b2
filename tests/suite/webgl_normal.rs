//! Normal mapping of the WebGL2 course (`normal.vert`, `normal.frag`, Fall 2022 on), on every
//! adapter: artrender's solution of every term passes, `normal.frag` on shading cases with the
//! normal map on and off and `normal.vert` per vertex; so does each correct way of writing them
//! among the fixtures, and each slip fails, diagnosed as exactly it.

use artrender::glsl::es::solution;
use artrender::glsl::terms::{Term, TERMS};
use artrender::gpu::Gpu;
use artrender::harness::es_normal::{
    check_normal_fragment, diagnose_normal_fragment, normal_kernel,
};
use artrender::harness::es_tangent::{
    check_tangent_vertex, diagnose_tangent_vertex, tangent_kernel,
};

use crate::gpu_test;
use crate::webgl_fixtures::{Expect, FIXTURES};

/// Cases (of `normal.frag`) and vertices (of `normal.vert`) per run.
const CASES: usize = 20_000;

/// The verdict of `file` of `term` (`text`): refused (the error), or the failing count, the
/// first failure, and where it fails, the slips the diagnosis names; with `passes` the
/// specular model or the way of taking the tangent it holds to, in words.
fn check(
    gpu: &Gpu,
    term: &Term,
    file: &str,
    text: &str,
) -> Result<(usize, Option<String>, Vec<String>), String> {
    let names = |slips: Vec<&str>| slips.iter().map(|s| s.to_string()).collect();
    if file == "normal.vert" {
        let kernel = tangent_kernel(gpu, term, (file, file, text)).map_err(|e| e.to_string())?;
        let v = check_tangent_vertex(&kernel, 6, CASES).unwrap();
        let slips = match v.by {
            Some(_) => Vec::new(),
            None => names(
                diagnose_tangent_vertex(&kernel, term, file, 6)
                    .unwrap()
                    .slips,
            ),
        };
        return Ok((v.failing, v.failure, slips));
    }
    let (kernel, _) = normal_kernel(gpu, term, (file, file, text)).map_err(|e| e.to_string())?;
    let v = check_normal_fragment(&kernel, file, 6, CASES).unwrap();
    let slips = match v.model {
        Some(_) => Vec::new(),
        None => names(
            diagnose_normal_fragment(&kernel, term, file, 6)
                .unwrap()
                .slips,
        ),
    };
    Ok((v.failing, v.failure, slips))
}

fn normal_mapping(gpu: &Gpu) {
    let terms: Vec<_> = TERMS
        .iter()
        .filter(|t| t.writes.contains(&"normal.vert"))
        .collect();
    assert_eq!(
        terms.len(),
        5,
        "Fall 2022 to Fall 2024 write normal mapping"
    );
    for term in terms {
        for file in ["normal.vert", "normal.frag"] {
            let text = solution(term, file).unwrap();
            let (failing, failure, _) = check(gpu, term, file, &text).unwrap();
            assert_eq!(failing, 0, "{} {file}: {failure:?}", term.name);
        }
    }
    for f in FIXTURES.iter().filter(|f| f.is_normal_mapping()) {
        let text = f.text();
        match (f.expect, check(gpu, f.term(), f.file, &text)) {
            (Expect::Refused(words), Err(e)) => assert!(e.contains(words), "{}: {e}", f.name),
            (Expect::Refused(_), Ok(_)) => panic!("{}: accepted\n{text}", f.name),
            (_, Err(e)) => panic!("{}: refused: {e}\n{text}", f.name),
            (Expect::Passes(_), Ok((failing, failure, _))) => {
                assert_eq!(failing, 0, "{}: {failure:?}", f.name)
            }
            (Expect::Fails(slip), Ok((failing, failure, slips))) => {
                assert!(failing > 0 && failure.is_some(), "{} passes", f.name);
                assert_eq!(slips, [slip], "{}", f.name);
            }
        }
    }
}

gpu_test!(
    normal_mapping_is_held_per_case_and_vertex,
    super::normal_mapping
);
