//! The outline of the WebGL2 course (`outline.vert`) per vertex, on every adapter: inflated
//! (Fall 2022 on) or Spring 2022's edge mesh, artrender's solution of every term passes, so
//! does each correct way of writing it among the fixtures, and each slip fails, diagnosed as
//! exactly it.

use artrender::assets::models::builtin;
use artrender::glsl::es::solution;
use artrender::glsl::terms::{Role, Term, TERMS};
use artrender::gpu::Gpu;
use artrender::harness::es_edges::{check_edge_outline, diagnose_edge_outline};
use artrender::harness::es_outline::{check_outline_vertex, diagnose_outline, outline_kernel};
use artrender::harness::es_shading::EsKernel;
use artrender::reference::edge_mesh::EdgeMesh;

use crate::gpu_test;
use crate::webgl_fixtures::{Expect, FIXTURES};

/// Vertices per run: enough that the share facing the camera exactly (1 in 50) and nearly
/// (1 in 10) are hundreds.
const VERTICES: usize = 20_000;

/// Views of the edge check: each of the sphere, the cube and the torus several times.
const VIEWS: usize = 24;

/// The verdict of `term`'s outline compiled as `kernel`: the number of failing vertices, the
/// first failure, and where it fails, the slips the diagnosis names.
fn check(term: &Term, kernel: &EsKernel) -> (usize, Option<String>, Vec<String>) {
    let file = "outline.vert";
    if term.name_in(file, Role::LeftNormal).is_some() {
        let models: Vec<(&str, EdgeMesh)> = ["sphere", "cube", "torus"]
            .map(|m| (m, EdgeMesh::build(&builtin(m).unwrap())))
            .to_vec();
        let v = check_edge_outline(kernel, &models, 4, VIEWS).unwrap();
        let failing = v.stats.mismatches.len();
        let slips = if failing > 0 {
            let d = diagnose_edge_outline(kernel, term, &models, (file, 4), Some(true)).unwrap();
            d.slips.iter().map(|s| s.to_string()).collect()
        } else {
            Vec::new()
        };
        return (failing, v.failure, slips);
    }
    let v = check_outline_vertex(kernel, 5, VERTICES).unwrap();
    assert_eq!(v.checked, VERTICES);
    assert_eq!(v.undefined, VERTICES / 50, "{}", term.name);
    let slips = if v.failing > 0 {
        let d = diagnose_outline(kernel, term, file, 5).unwrap();
        d.slips.iter().map(|s| s.to_string()).collect()
    } else {
        Vec::new()
    };
    (v.failing, v.failure, slips)
}

fn outline_vertices(gpu: &Gpu) {
    let file = "outline.vert";
    let terms: Vec<_> = TERMS
        .iter()
        .filter(|t| t.writes.contains(&file) && solution(t, file).is_some())
        .collect();
    assert_eq!(terms.len(), 6, "Spring 2022 to Fall 2024 write an outline");
    for term in terms {
        let text = solution(term, file).unwrap();
        let kernel = outline_kernel(gpu, term, (file, file, &text)).unwrap();
        let (failing, failure, _) = check(term, &kernel);
        assert_eq!(failing, 0, "{}: {failure:?}", term.name);
    }
    for f in FIXTURES
        .iter()
        .filter(|f| f.is_vertex() && !f.is_normal_mapping())
    {
        let text = f.text();
        let kernel = outline_kernel(gpu, f.term(), (f.file, f.file, &text));
        match (f.expect, kernel) {
            (Expect::Refused(words), Err(e)) => {
                assert!(e.to_string().contains(words), "{}: {e}", f.name)
            }
            (Expect::Refused(_), Ok(_)) => panic!("{}: accepted\n{text}", f.name),
            (_, Err(e)) => panic!("{}: refused: {e}\n{text}", f.name),
            (Expect::Passes(_), Ok(kernel)) => {
                let (failing, failure, _) = check(f.term(), &kernel);
                assert_eq!(failing, 0, "{}: {failure:?}", f.name);
            }
            (Expect::Fails(slip), Ok(kernel)) => {
                let (failing, failure, slips) = check(f.term(), &kernel);
                assert!(failing > 0 && failure.is_some(), "{} passes", f.name);
                assert_eq!(slips, [slip], "{}", f.name);
            }
        }
    }
}

gpu_test!(the_outline_is_held_per_vertex, super::outline_vertices);
