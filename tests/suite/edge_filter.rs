//! The edge filter's soundness, tested: on more than 10 M random and adversarial samples the
//! filtered judgement of a vertex (`judge_vertex` with an `EdgeFilter`) equals the full
//! interval analysis's (without one) in every respect: verdict, error, ambiguity and
//! decision. Runs on the CPU alone; no device.

use artrender::harness::edges::{
    check_edges, check_edges_by_clip, check_edges_by_clip_unfiltered, check_edges_unfiltered,
    judge_vertex, EdgeFilter, EdgeStats, EitherOrder,
};
use artrender::reference::bounds::{self, OutlineBounds};
use artrender::reference::cases::{OutlineResult, SENTINEL_WORD};
use artrender::reference::edge_mesh::EdgeMesh;
use artrender::reference::edge_mesh::EdgeVertex;
use artrender::reference::interval::Interval;
use artrender::reference::scene::{Frame, Scene};
use artrender::reference::silhouette;

/// SplitMix64.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn signed(&mut self) -> f32 {
        2.0 * self.unit() - 1.0
    }
    fn vec3(&mut self) -> [f32; 3] {
        [self.signed(), self.signed(), self.signed()]
    }
    /// A component that is sometimes exactly 0 or −0, sometimes tiny or large.
    fn component(&mut self) -> f32 {
        match self.below(10) {
            0 => 0.0,
            1 => -0.0,
            2 => self.signed() * 1e-20,
            3 => self.signed() * 100.0,
            _ => self.signed(),
        }
    }
}

/// A frame: a real camera's, or matrices of random entries (the filter and the analysis it
/// must agree with never assume the matrices are consistent).
fn frame(rng: &mut Rng) -> Frame {
    let mut scene = Scene::course_default();
    scene.camera = scene
        .camera
        .orbit(rng.signed() * 180.0, rng.signed() * 80.0);
    let mut f = scene.frame(0.5 + 2.0 * rng.unit());
    if rng.below(3) == 0 {
        let mut m = || std::array::from_fn(|_| std::array::from_fn(|_| rng.component()));
        (f.model_view, f.normal_matrix, f.proj) = (m(), m(), m());
    }
    f.thickness = match rng.below(4) {
        0 => 0.0,
        1 => 1e-30,
        _ => rng.unit() * 0.05,
    };
    f
}

/// The f32 values at, one inside and one outside each end of `i`.
fn around(i: Interval) -> [f32; 6] {
    let hi = (i.hi as f32).min(f32::MAX);
    let hi = if f64::from(hi) > i.hi {
        hi.next_down()
    } else {
        hi
    };
    let lo = (i.lo as f32).max(f32::MIN);
    let lo = if f64::from(lo) < i.lo {
        lo.next_up()
    } else {
        lo
    };
    [
        lo,
        lo.next_up(),
        lo.next_down(),
        hi,
        hi.next_down(),
        hi.next_up(),
    ]
}

/// Makes n_left·e (in eye space) as near 0 as f32 normals allow, by solving for the component
/// of `n` with the largest coefficient, then moves it by `nudge` ULP.
fn near_zero_normal(f: &Frame, position: [f32; 3], n: [f32; 3], nudge: i32) -> [f32; 3] {
    let p = position.map(f64::from);
    let row =
        |m: &[[f32; 4]; 4], r: usize| -> [f64; 4] { std::array::from_fn(|c| f64::from(m[c][r])) };
    let e: [f64; 3] = std::array::from_fn(|i| {
        let r = row(&f.model_view, i);
        -(r[0] * p[0] + r[1] * p[1] + r[2] * p[2] + r[3])
    });
    // n·e = Σₖ cₖ nₖ with cₖ = Σᵢ N_ik eᵢ.
    let c: [f64; 3] =
        std::array::from_fn(|k| (0..3).map(|i| row(&f.normal_matrix, i)[k] * e[i]).sum());
    let k = (0..3)
        .max_by(|&a, &b| c[a].abs().total_cmp(&c[b].abs()))
        .unwrap();
    if c[k] == 0.0 {
        return n;
    }
    let rest: f64 = (0..3)
        .filter(|&j| j != k)
        .map(|j| c[j] * f64::from(n[j]))
        .sum();
    let mut out = n;
    out[k] = (-rest / c[k]) as f32;
    for _ in 0..nudge.unsigned_abs() {
        out[k] = if nudge > 0 {
            out[k].next_up()
        } else {
            out[k].next_down()
        };
    }
    if out[k].is_finite() {
        out
    } else {
        n
    }
}

fn vertex(rng: &mut Rng, f: &Frame) -> EdgeVertex {
    let position = match rng.below(8) {
        0 => [0.0; 3],
        1 => [rng.component(), rng.component(), rng.component()],
        _ => rng.vec3(),
    };
    let normal = match rng.below(3) {
        0 => [0.0; 3],
        _ => rng.vec3(),
    };
    let mut left = rng.vec3();
    let mut right = match rng.below(3) {
        0 => left.map(|c| -c),
        _ => rng.vec3(),
    };
    // Near-zero facing products, on one side or both, straddling 0 by a few ULP.
    match rng.below(4) {
        0 => left = near_zero_normal(f, position, left, rng.below(7) as i32 - 3),
        1 => right = near_zero_normal(f, position, right, rng.below(7) as i32 - 3),
        2 => {
            left = near_zero_normal(f, position, left, rng.below(3) as i32 - 1);
            right = near_zero_normal(f, position, right, rng.below(3) as i32 - 1);
        }
        _ => {}
    }
    EdgeVertex {
        position,
        normal,
        left_normal: left,
        right_normal: right,
    }
}

/// The honest result: the f32 reference of the outline vertex stage.
fn honest(f: &Frame, v: &EdgeVertex) -> OutlineResult {
    let o = silhouette::outline_vertex(f, v);
    OutlineResult {
        clip: o.clip.to_array(),
        displaced: o.displaced.to_array(),
        silhouette: u32::from(o.silhouette),
    }
}

/// Variants of `r` that move one output to an end of its full-analysis interval, or just
/// inside or outside it, or break it.
fn variants(
    rng: &mut Rng,
    f: &Frame,
    v: &EdgeVertex,
    r: OutlineResult,
    out: &mut Vec<OutlineResult>,
) {
    let b: OutlineBounds = bounds::outline_vertex(f, v);
    out.push(r);
    let mut flipped = r;
    flipped.silhouette ^= 1;
    out.push(flipped);
    let decided = r.silhouette == 1;
    let displaced = if decided {
        b.displaced
    } else {
        v.position.map(Interval::point)
    };
    let axis = rng.below(3) as usize;
    for x in around(displaced[axis]) {
        let mut s = r;
        s.displaced[axis] = x;
        out.push(s);
    }
    // Clip positions at the ends of the staying and the displaced position's intervals.
    for candidate in [v.position.map(Interval::point), b.displaced] {
        let clip = OutlineBounds::clip_of(f, candidate);
        let axis = rng.below(4) as usize;
        let near = around(clip[axis]);
        for _ in 0..2 {
            let mut s = r;
            s.clip[axis] = near[rng.below(6) as usize];
            out.push(s);
        }
    }
    let mut unwritten = r;
    unwritten.clip[rng.below(4) as usize] = f32::from_bits(SENTINEL_WORD);
    if rng.below(4) == 0 {
        unwritten.silhouette = SENTINEL_WORD;
    }
    out.push(unwritten);
}

#[test]
fn the_filter_agrees_with_the_full_analysis_on_ten_million_samples() {
    const THREADS: u64 = 4;
    const CASES_PER_THREAD: u64 = 100_000;
    let started = std::time::Instant::now();
    let totals: Vec<[u64; 4]> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..THREADS)
            .map(|t| {
                scope.spawn(move || {
                    let mut rng = Rng(0x5eed_0000 + t);
                    let mut out = Vec::new();
                    // samples, fell through (decisions), fell through (clip only), ambiguous
                    let mut n = [0u64; 4];
                    let mut f = frame(&mut rng);
                    for case in 0..CASES_PER_THREAD {
                        if case % 64 == 0 {
                            f = frame(&mut rng);
                        }
                        let (filter, order) = (EdgeFilter::new(&f), EitherOrder::new(&f));
                        let v = vertex(&mut rng, &f);
                        out.clear();
                        variants(&mut rng, &f, &v, honest(&f, &v), &mut out);
                        for r in &out {
                            for by_clip in [None, Some(&order)] {
                                let fast = judge_vertex(&f, &v, r, by_clip, Some(&filter));
                                let full = judge_vertex(&f, &v, r, by_clip, None);
                                let (a, b) = ((fast.0, fast.1, &fast.2), (full.0, full.1, &full.2));
                                // Errors may hold a NaN GPU value, which == never matches;
                                // Debug prints every f32 and f64 exactly.
                                assert!(
                                    a == b || format!("{a:?}") == format!("{b:?}"),
                                    "filter {a:?} and full analysis {b:?} differ (by clip: {}) on {v:?} {r:?} in {f:?}",
                                    by_clip.is_some()
                                );
                                n[0] += 1;
                                n[if by_clip.is_some() { 2 } else { 1 }] += u64::from(fast.3);
                                n[3] += u64::from(full.0);
                            }
                        }
                    }
                    n
                })
            })
            .collect();
        workers.into_iter().map(|w| w.join().unwrap()).collect()
    });
    let n = totals
        .iter()
        .fold([0u64; 4], |a, b| std::array::from_fn(|i| a[i] + b[i]));
    println!(
        "{} samples in {:.1} s; fell through: {} with decisions, {} by clip; {} ambiguous",
        n[0],
        started.elapsed().as_secs_f64(),
        n[1],
        n[2],
        n[3]
    );
    assert!(n[0] >= 10_000_000, "{} samples", n[0]);
    // The adversarial cases must reach the full analysis's ambiguous band.
    assert!(n[3] > n[0] / 100, "{} ambiguous of {}", n[3], n[0]);
}

/// The whole-mesh checks, where the two vertices at each end of an edge share what the filter
/// makes of that end ([`artrender::harness::edges::EdgeEnd`]), give the full analysis's
/// verdicts: on a torus's edge mesh in the built order (neighbours sharing ends) and with each
/// quad's vertices reordered so that no two neighbours share one, under random frames, each
/// vertex with its honest result or one of its variants.
#[test]
fn shared_edge_ends_change_no_verdict() {
    let mesh = EdgeMesh::build(&artrender::assets::models::builtin("torus").unwrap());
    let mut rng = Rng(0x5eed_e4d5);
    let mut variant = Vec::new();
    for round in 0..8 {
        let f = frame(&mut rng);
        let mut vertices = mesh.vertices.clone();
        if round % 2 == 1 {
            for quad in vertices.chunks_exact_mut(4) {
                quad.swap(1, 2);
            }
        }
        let results: Vec<OutlineResult> = vertices
            .iter()
            .map(|v| {
                variant.clear();
                variants(&mut rng, &f, v, honest(&f, v), &mut variant);
                // The honest result half the time, else one variant.
                match rng.below(2 * variant.len() as u64) as usize {
                    k if k < variant.len() => variant[k],
                    _ => variant[0],
                }
            })
            .collect();
        let same = |fast: EdgeStats, full: EdgeStats, what: &str| {
            assert!(
                fast.full_analysis < full.full_analysis,
                "{what}: the filter settled none"
            );
            let verdicts = |s: &EdgeStats| {
                let mut s = s.clone();
                s.full_analysis = 0;
                // Errors may hold a NaN, which == never matches; Debug prints every value
                // exactly.
                format!("{s:?}")
            };
            assert_eq!(verdicts(&fast), verdicts(&full), "{what}, round {round}");
        };
        same(
            check_edges(&f, &vertices, &results),
            check_edges_unfiltered(&f, &vertices, &results),
            "the whole results",
        );
        same(
            check_edges_by_clip(&f, &vertices, &results),
            check_edges_by_clip_unfiltered(&f, &vertices, &results),
            "the clip positions alone",
        );
    }
}
