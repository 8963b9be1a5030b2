//! Edge classification: each edge-quad vertex's silhouette decision and position from the GPU,
//! judged against the reference's bounds. A decision whose facing dot products may be 0 is
//! ambiguous and accepts either answer; ambiguity is counted, so a run cannot pass vacuously.
//!
//! [`check_edges`] and [`check_edges_by_clip`] judge each vertex first with [`EdgeFilter`], a
//! point evaluation with proved radii, and give the full interval analysis only what it cannot
//! settle; [`check_edges_unfiltered`] and [`check_edges_by_clip_unfiltered`] give it every
//! vertex. Both give the same results but for [`EdgeStats::full_analysis`].

mod filter;

pub use filter::{EdgeEnd, EdgeFilter};

use crate::reference::bounds::{self, OutlineBounds};
use crate::reference::cases::{OutlineResult, SENTINEL_WORD};
use crate::reference::edge_mesh::EdgeVertex;
use crate::reference::interval::{dot, mat4_mul_vec4, vec, Interval};
use crate::reference::scene::Frame;

/// What one vertex's GPU result got wrong.
#[derive(Clone, Debug, PartialEq)]
pub enum EdgeError {
    /// The result was never written (the sentinel is still there).
    Unwritten,
    /// The decision differs from the reference's unambiguous one.
    Decision {
        /// The GPU's decision.
        gpu: bool,
        /// Bounds of n_left·e and n_right·e.
        left_dot_e: Interval,
        /// Bounds of n_right·e.
        right_dot_e: Interval,
    },
    /// The displaced position is off: moved when it should stay, or not by thickness·n.
    Displaced {
        /// Component.
        axis: usize,
        /// The GPU's value.
        gpu: f32,
        /// Allowed values.
        interval: Interval,
    },
    /// The clip-space position does not follow from the displaced position.
    Clip {
        /// Component.
        axis: usize,
        /// The GPU's value.
        gpu: f32,
        /// Allowed values.
        interval: Interval,
    },
}

impl std::fmt::Display for EdgeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::harness::shading::numbers_apart;
        let axis = |a: usize| ["x", "y", "z", "w"][a.min(3)];
        let range = |i: &Interval| {
            let [lo, hi] = numbers_apart([i.lo, i.hi]);
            format!("{lo} to {hi}")
        };
        // A value beside the interval it misses, with the digits that tell them apart.
        let beside = |gpu: f32, i: &Interval| {
            let [gpu, lo, hi] = numbers_apart([f64::from(gpu), i.lo, i.hi]);
            (gpu, format!("{lo} to {hi}"))
        };
        match self {
            EdgeError::Unwritten => write!(f, "the vertex was never written"),
            EdgeError::Decision {
                gpu,
                left_dot_e,
                right_dot_e,
            } => write!(
                f,
                "the silhouette decision: the shader {} the vertex, but left_normal·e is {} and right_normal·e is {} (both in eye space), so it is {} the silhouette",
                if *gpu { "displaced" } else { "did not displace" },
                range(left_dot_e),
                range(right_dot_e),
                if *gpu { "off" } else { "on" }
            ),
            EdgeError::Displaced { axis: a, gpu, interval } => {
                let (gpu, allowed) = beside(*gpu, interval);
                write!(
                    f,
                    "the displaced position's {} is {gpu}, where vertex + thickness·normal (or the vertex itself, off the silhouette) allows {allowed}",
                    axis(*a),
                )
            }
            EdgeError::Clip { axis: a, gpu, interval } => {
                let (gpu, allowed) = beside(*gpu, interval);
                write!(
                    f,
                    "the position of the edge vertex (gl_Position's {}) is {gpu}, where projection · model-view · (the vertex, displaced on the silhouette) allows {allowed}",
                    axis(*a),
                )
            }
        }
    }
}

/// One vertex that failed.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeMismatch {
    /// The edge-quad vertex index (edge = index / 4).
    pub vertex: usize,
    /// What is wrong.
    pub error: EdgeError,
}

/// Counts over one classified edge mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EdgeStats {
    /// Edge-quad vertices checked.
    pub vertices: usize,
    /// Vertices whose decision was ambiguous.
    pub ambiguous: usize,
    /// Vertices the GPU put on the silhouette.
    pub silhouette: usize,
    /// Edges with a silhouette vertex.
    pub silhouette_edges: usize,
    /// Edges with an ambiguous vertex.
    pub ambiguous_edges: usize,
    /// The failures (all of them).
    pub mismatches: Vec<EdgeMismatch>,
    /// Vertices that went to the full interval analysis: those [`EdgeFilter`] could not
    /// settle, or every vertex without the filter.
    pub full_analysis: usize,
}

impl EdgeStats {
    /// Adds another run's counts.
    pub fn merge(&mut self, other: EdgeStats) {
        self.vertices += other.vertices;
        self.ambiguous += other.ambiguous;
        self.silhouette += other.silhouette;
        self.silhouette_edges += other.silhouette_edges;
        self.ambiguous_edges += other.ambiguous_edges;
        self.mismatches.extend(other.mismatches);
        self.full_analysis += other.full_analysis;
    }
}

/// Checks one vertex's GPU result against its bounds.
pub fn check_vertex(
    frame: &Frame,
    v: &EdgeVertex,
    gpu: &OutlineResult,
    b: &OutlineBounds,
) -> Result<(), EdgeError> {
    let decided = match gpu.silhouette {
        0 => false,
        1 => true,
        _ => return Err(EdgeError::Unwritten),
    };
    if let Some(expected) = b.silhouette {
        if expected != decided {
            return Err(EdgeError::Decision {
                gpu: decided,
                left_dot_e: b.left_dot_e,
                right_dot_e: b.right_dot_e,
            });
        }
    }
    // select() returns the position itself off the silhouette: exactly.
    let displaced: [Interval; 3] = if decided {
        b.displaced
    } else {
        v.position.map(Interval::point)
    };
    for (axis, i) in displaced.iter().enumerate() {
        if !i.contains(gpu.displaced[axis]) {
            return Err(EdgeError::Displaced {
                axis,
                gpu: gpu.displaced[axis],
                interval: *i,
            });
        }
    }
    let clip = OutlineBounds::clip_of(frame, displaced);
    for (axis, i) in clip.iter().enumerate() {
        if !i.contains(gpu.clip[axis]) {
            return Err(EdgeError::Clip {
                axis,
                gpu: gpu.clip[axis],
                interval: *i,
            });
        }
    }
    Ok(())
}

/// Bounds of clip positions under either association of proj · model_view · p: a shader may
/// write `proj * (model_view * p)` or `proj * model_view * p`, which are equal but round
/// differently, and both are correct. The product proj · model_view is bounded once a frame.
#[derive(Clone, Copy, Debug)]
pub struct EitherOrder<'a> {
    frame: &'a Frame,
    /// Columns of proj · model_view, as intervals.
    proj_model_view: [[Interval; 4]; 4],
}

impl<'a> EitherOrder<'a> {
    /// The bounds for `frame`'s matrices.
    pub fn new(frame: &'a Frame) -> Self {
        EitherOrder {
            frame,
            proj_model_view: frame
                .model_view
                .map(|column| mat4_mul_vec4(&frame.proj, vec(column))),
        }
    }

    /// Bounds of the clip position of the object-space point `p`.
    fn clip(&self, p: [Interval; 3]) -> [Interval; 4] {
        let v = [p[0], p[1], p[2], Interval::point(1.0)];
        let right = OutlineBounds::clip_of(self.frame, p);
        let pm = &self.proj_model_view;
        std::array::from_fn(|i| right[i].hull(dot([pm[0][i], pm[1][i], pm[2][i], pm[3][i]], v)))
    }
}

/// Checks one vertex from its clip-space position alone, for a vertex stage that exposes
/// nothing else (the course's `outline.vert`). The position must follow from the vertex
/// staying put or from its displacement; where the two are told apart, the one it follows is
/// the stage's decision and must be the reference's. Returns that decision, or `None` where
/// the two positions cannot be told apart (a zero displacement, or one within rounding).
pub fn check_vertex_clip(
    order: &EitherOrder,
    v: &EdgeVertex,
    clip: [f32; 4],
    b: &OutlineBounds,
) -> Result<Option<bool>, EdgeError> {
    if clip.iter().any(|c| c.to_bits() == SENTINEL_WORD) {
        return Err(EdgeError::Unwritten);
    }
    let stay = order.clip(v.position.map(Interval::point));
    let moved = order.clip(b.displaced);
    let inside = |bounds: &[Interval; 4]| bounds.iter().zip(clip).all(|(i, c)| i.contains(c));
    let decided = match (inside(&stay), inside(&moved)) {
        (true, true) => return Ok(None),
        (true, false) => false,
        (false, true) => true,
        (false, false) => {
            // Report against the position the reference expects.
            let expected = if b.silhouette.unwrap_or(false) {
                moved
            } else {
                stay
            };
            let axis = (0..4)
                .find(|&a| !expected[a].contains(clip[a]))
                .unwrap_or(0);
            return Err(EdgeError::Clip {
                axis,
                gpu: clip[axis],
                interval: expected[axis],
            });
        }
    };
    match b.silhouette {
        Some(expected) if expected != decided => Err(EdgeError::Decision {
            gpu: decided,
            left_dot_e: b.left_dot_e,
            right_dot_e: b.right_dot_e,
        }),
        _ => Ok(Some(decided)),
    }
}

/// Checks every vertex of an edge mesh.
pub fn check_edges(frame: &Frame, vertices: &[EdgeVertex], results: &[OutlineResult]) -> EdgeStats {
    check_all(frame, vertices, results, None, true)
}

/// [`check_edges`] of the vertices `run` of an edge mesh's `vertices`, `results` holding the
/// run's results in order (a vertex past their end is unwritten): the mismatches name
/// vertices of the whole mesh.
pub fn check_edge_run(
    frame: &Frame,
    vertices: &[EdgeVertex],
    run: std::ops::Range<usize>,
    results: &[OutlineResult],
) -> EdgeStats {
    let first = run.start;
    let mut stats = check_edges(frame, &vertices[run], results);
    for m in &mut stats.mismatches {
        m.vertex += first;
    }
    stats
}

/// Every edge-quad vertex of `model` through `k_outline` for `frame`, each run judged where its
/// results lie mapped ([`check_edge_run`]); a vertex of `vertices` no run covers is unwritten.
pub fn check_edges_on_device(
    kernels: &crate::harness::kernels::Kernels,
    frame: &Frame,
    model: &crate::gpu::render::GpuModel,
    vertices: &[EdgeVertex],
) -> crate::error::Result<EdgeStats> {
    let mut stats = EdgeStats::default();
    let mut judged = 0;
    kernels.run_outline_model_with(frame, model, |first, results| {
        let end = (first + results.len()).min(vertices.len());
        let run = first.min(end)..end;
        judged = judged.max(run.end);
        stats.merge(check_edge_run(frame, vertices, run, results));
    })?;
    stats.merge(check_edge_run(frame, vertices, judged..vertices.len(), &[]));
    Ok(stats)
}

/// Checks every vertex of an edge mesh from the clip positions alone (see
/// [`check_vertex_clip`]); the other fields of `results` are not read.
pub fn check_edges_by_clip(
    frame: &Frame,
    vertices: &[EdgeVertex],
    results: &[OutlineResult],
) -> EdgeStats {
    check_all(
        frame,
        vertices,
        results,
        Some(&EitherOrder::new(frame)),
        true,
    )
}

/// [`check_edges`] with every vertex judged by the full interval analysis: the same results,
/// slower; kept to measure and test the filter against.
pub fn check_edges_unfiltered(
    frame: &Frame,
    vertices: &[EdgeVertex],
    results: &[OutlineResult],
) -> EdgeStats {
    check_all(frame, vertices, results, None, false)
}

/// [`check_edges_by_clip`] with every vertex judged by the full interval analysis.
pub fn check_edges_by_clip_unfiltered(
    frame: &Frame,
    vertices: &[EdgeVertex],
    results: &[OutlineResult],
) -> EdgeStats {
    check_all(
        frame,
        vertices,
        results,
        Some(&EitherOrder::new(frame)),
        false,
    )
}

fn check_all(
    frame: &Frame,
    vertices: &[EdgeVertex],
    results: &[OutlineResult],
    by_clip: Option<&EitherOrder>,
    filtered: bool,
) -> EdgeStats {
    let checked = vertices.len().min(results.len());
    let filter = filtered.then(|| EdgeFilter::new(frame));
    let parts = crate::harness::par_chunks(&vertices[..checked], 4, 4096, |offset, chunk| {
        check_quads(
            frame,
            offset,
            chunk,
            &results[offset..offset + chunk.len()],
            by_clip,
            filter.as_ref(),
        )
    });
    let mut stats = EdgeStats::default();
    for p in parts {
        stats.merge(p);
    }
    stats.vertices = vertices.len();
    for vertex in checked..vertices.len() {
        stats.mismatches.push(EdgeMismatch {
            vertex,
            error: EdgeError::Unwritten,
        });
    }
    stats
}

/// One vertex judged as the edge check judges each of a run's vertices: whether the decision
/// is ambiguous, whether the GPU (or, from the clip position, the stage) put it on the
/// silhouette, the verdict, and whether the full analysis was needed.
pub fn judge_vertex(
    frame: &Frame,
    v: &EdgeVertex,
    r: &OutlineResult,
    by_clip: Option<&EitherOrder>,
    filter: Option<&EdgeFilter>,
) -> (bool, bool, Result<(), EdgeError>, bool) {
    let mut end = EdgeEnd::default();
    judge_vertex_at(frame, v, r, by_clip, filter.map(|f| (f, &mut end)))
}

/// [`judge_vertex`], the filter with what it knows of the vertex's end of the edge
/// ([`EdgeEnd`]).
pub fn judge_vertex_at(
    frame: &Frame,
    v: &EdgeVertex,
    r: &OutlineResult,
    by_clip: Option<&EitherOrder>,
    filter: Option<(&EdgeFilter, &mut EdgeEnd)>,
) -> (bool, bool, Result<(), EdgeError>, bool) {
    if let Some((f, end)) = filter {
        match by_clip {
            Some(_) => {
                if let Some(d) = f.judges_clip_at(v, r.clip, end) {
                    return (false, d == Some(true), Ok(()), false);
                }
            }
            None => {
                if f.accepts_at(v, r, end) {
                    return (false, r.silhouette == 1, Ok(()), false);
                }
            }
        }
    }
    let b = bounds::outline_vertex(frame, v);
    let (on_silhouette, checked) = match by_clip {
        Some(order) => {
            let d = check_vertex_clip(order, v, r.clip, &b);
            (d == Ok(Some(true)), d.map(|_| ()))
        }
        None => (r.silhouette == 1, check_vertex(frame, v, r, &b)),
    };
    (b.silhouette.is_none(), on_silhouette, checked, true)
}

/// Checks whole quads starting at vertex `offset`.
fn check_quads(
    frame: &Frame,
    offset: usize,
    vertices: &[EdgeVertex],
    results: &[OutlineResult],
    by_clip: Option<&EitherOrder>,
    filter: Option<&EdgeFilter>,
) -> EdgeStats {
    let mut stats = EdgeStats::default();
    // The vertices of a quad come in pairs at the edge's two ends (k0, k1 and k2, k3), which
    // share what the filter makes of their end.
    let mut end = EdgeEnd::default();
    for (e, (quad, res)) in vertices.chunks(4).zip(results.chunks(4)).enumerate() {
        let mut any_sil = false;
        let mut any_amb = false;
        for (k, (v, r)) in quad.iter().zip(res).enumerate() {
            let (ambiguous, on_silhouette, checked, full) =
                judge_vertex_at(frame, v, r, by_clip, filter.map(|f| (f, &mut end)));
            stats.ambiguous += usize::from(ambiguous);
            any_amb |= ambiguous;
            stats.silhouette += usize::from(on_silhouette);
            any_sil |= on_silhouette;
            stats.full_analysis += usize::from(full);
            if let Err(error) = checked {
                stats.mismatches.push(EdgeMismatch {
                    vertex: offset + e * 4 + k,
                    error,
                });
            }
        }
        stats.silhouette_edges += usize::from(any_sil);
        stats.ambiguous_edges += usize::from(any_amb);
    }
    stats
}
