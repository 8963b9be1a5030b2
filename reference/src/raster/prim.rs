//! One set-up triangle of the reference rasterizer: its edges for coverage classes, its
//! nominal (snapped, top-left) coverage, and its depth and varying planes with their slack.
//! The derivations are in the documentation of [`super`].

use crate::interval::{Interval, F32_UNIT_ROUNDOFF as U};

use super::setup::{area2, area2_uncertainty, plane_slack, snap, WinVertex};
use super::values::{Coverage, NominalVaryings, Varyings, Viewport};

/// An edge as L∞ distance: a·x + b·y + c is how far (x, y) lies inside, measured so that the
/// square of half-width d about the point fits inside exactly when the value is at least d.
#[derive(Clone, Copy, Debug)]
struct Edge {
    a: f64,
    b: f64,
    c: f64,
}

/// The triangle as the GPU sees it without uncertainty: snapped vertices, oriented so that
/// the edge functions are positive inside, and which edges are top or left edges.
#[derive(Clone, Copy, Debug)]
struct NominalTri {
    p: [[f64; 2]; 3],
    top_left: [bool; 3],
}

/// Which pass a triangle belongs to, and what the caller knows of it.
#[derive(Clone, Copy, Debug)]
pub(super) enum Kind {
    /// A mesh triangle: back faces are culled.
    Surface,
    /// An outline triangle: never culled; `certain` is false where a vertex's silhouette
    /// decision is ambiguous, `nominal` whether it is the variant the nominal decisions take.
    Outline { certain: bool, nominal: bool },
}

/// Pixel index ranges, inclusive, already clamped to the viewport.
#[derive(Clone, Copy, Debug)]
pub(super) struct Bbox {
    pub x0: u32,
    pub x1: u32,
    pub y0: u32,
    pub y1: u32,
}

/// A set-up triangle.
#[derive(Clone, Debug)]
pub(super) struct Prim {
    /// The mesh (or edge-mesh) triangle it came from.
    pub source: u32,
    /// Indices into the rasterizer's window-vertex table.
    pub v: [u32; 3],
    /// Sub-pixel uncertainty of each vertex position: snapping plus f32 error.
    pub radius: f64,
    pub bbox: Bbox,
    /// False: the GPU may not draw it at all (culling undecided, ambiguous silhouette), so it
    /// covers nothing for certain.
    pub certain: bool,
    edges: [Edge; 3],
    nominal: Option<NominalTri>,
    /// λᵢ(x, y) = l[i][0]·x + l[i][1]·y + l[i][2]; `None` where the triangle is degenerate or
    /// a varying undefined, so its varyings are unconstrained.
    lambda: Option<[[f64; 3]; 3]>,
    /// The depth planes through the lower and upper ends of the vertex depths.
    z_lo: [f64; 3],
    z_hi: [f64; 3],
    /// L1 gradient of the depth planes (the larger of the two), times the radius.
    z_reach: f64,
    z_slack: f64,
    slack: [f64; 6],
    /// The outline pass's depth bias (zero for the surface).
    pub bias: Interval,
    pub nominal_bias: f64,
}

fn plane_at(p: &[f64; 3], x: f64, y: f64) -> f64 {
    p[0] * x + p[1] * y + p[2]
}

impl Prim {
    /// Sets up the triangle with window vertices `v` (ids `ids`), or `None` where the GPU
    /// certainly draws nothing of it in the viewport.
    pub(super) fn new(
        source: u32,
        ids: [u32; 3],
        v: [&WinVertex; 3],
        vp: &Viewport,
        kind: Kind,
    ) -> Option<Prim> {
        let (a, b, c) = (v[0].xy, v[1].xy, v[2].xy);
        let grid = (-f64::from(vp.sub_pixel_bits)).exp2();
        let radius = grid + v.iter().map(|w| w.float_radius).fold(0.0, f64::max);
        let a2 = area2(a, b, c);
        let da2 = area2_uncertainty(a, b, c, radius);
        // Window y points down, so the pipeline's counter-clockwise front faces (in NDC, y up)
        // have negative area here.
        let (mut certain, drawn_nominally) = match kind {
            Kind::Surface if a2 > da2 => return None,
            Kind::Surface => (a2 < -da2, true),
            Kind::Outline { certain, nominal } => (certain, nominal),
        };
        let [px, py] = [0, 1].map(|k| {
            let lo = v.iter().map(|w| w.xy[k]).fold(f64::INFINITY, f64::min) - radius;
            let hi = v.iter().map(|w| w.xy[k]).fold(f64::NEG_INFINITY, f64::max) + radius;
            (lo, hi)
        });
        // Pixel i has its centre at i + 0.5.
        let range = |(lo, hi): (f64, f64), n: u32| {
            let first = (lo - 0.5).ceil().max(0.0);
            let last = (hi - 0.5).floor().min(f64::from(n) - 1.0);
            (first <= last).then_some((first as u32, last as u32))
        };
        let (x0, x1) = range(px, vp.width)?;
        let (y0, y1) = range(py, vp.height)?;

        let s = if a2 >= 0.0 { 1.0 } else { -1.0 };
        let edges = [(0, 1), (1, 2), (2, 0)].map(|(i, j)| {
            let (p, q) = (v[i].xy, v[j].xy);
            let (ea, eb) = (-s * (q[1] - p[1]), s * (q[0] - p[0]));
            let norm = ea.abs() + eb.abs();
            if norm > 0.0 {
                Edge {
                    a: ea / norm,
                    b: eb / norm,
                    c: -(ea * p[0] + eb * p[1]) / norm,
                }
            } else {
                // Two vertices at one position: the other two edges bound the triangle.
                Edge {
                    a: 0.0,
                    b: 0.0,
                    c: f64::INFINITY,
                }
            }
        });
        let front_only = matches!(kind, Kind::Surface);
        let nominal = drawn_nominally
            .then(|| nominal_tri(v.map(|w| snap(w.xy, vp.sub_pixel_bits)), front_only))
            .flatten();

        let defined = v.iter().all(|w| w.defined);
        let extent = f64::from(vp.width + vp.height);
        let outside = v
            .iter()
            .map(|w| {
                (w.xy[0] - w.xy[0].clamp(0.0, f64::from(vp.width))).abs()
                    + (w.xy[1] - w.xy[1].clamp(0.0, f64::from(vp.height))).abs()
            })
            .fold(0.0, f64::max);
        let l = extent + outside;
        let spread =
            (b[0] - a[0]).abs() + (b[1] - a[1]).abs() + (c[0] - a[0]).abs() + (c[1] - a[1]).abs();
        let k = spread * l / a2.abs();
        let lambda = (a2 != 0.0 && k.is_finite()).then(|| barycentric(a, b, c, a2));
        if lambda.is_none() {
            certain = false;
        }

        let depth: [Interval; 3] = v.map(|w| w.depth);
        let (z_lo, z_hi, z_reach, z_slack) = match &lambda {
            Some(lam) => {
                let lo = plane(lam, depth.map(|z| z.lo));
                let hi = plane(lam, depth.map(|z| z.hi));
                let grad = (lo[0].abs() + lo[1].abs()).max(hi[0].abs() + hi[1].abs());
                let z_max = depth.iter().map(|z| z.mag()).fold(0.0, f64::max);
                let spread = spread_of(depth);
                // Plus one rounding of the f32 depth that is tested and stored.
                let slack = plane_slack(z_max, spread, grad, k, l) + U * z_max;
                (lo, hi, grad * radius, slack)
            }
            None => {
                let lo = depth.iter().map(|z| z.lo).fold(f64::INFINITY, f64::min);
                let hi = depth.iter().map(|z| z.hi).fold(f64::NEG_INFINITY, f64::max);
                (
                    [0.0, 0.0, lo],
                    [0.0, 0.0, hi],
                    0.0,
                    U * hi.abs().max(lo.abs()),
                )
            }
        };
        let slack = match (&lambda, defined) {
            (Some(lam), true) => attribute_slack(lam, v, k, l),
            _ => [f64::INFINITY; 6],
        };
        let (bias, nominal_bias) = match kind {
            Kind::Surface => (Interval::point(0.0), 0.0),
            Kind::Outline { .. } => super::setup::depth_bias(v, radius),
        };
        Some(Prim {
            source,
            v: ids,
            radius,
            bbox: Bbox { x0, x1, y0, y1 },
            certain,
            edges,
            nominal,
            lambda: if defined { lambda } else { None },
            z_lo,
            z_hi,
            z_reach,
            z_slack,
            slack,
            bias,
            nominal_bias,
        })
    }

    /// The coverage class of the sample at (x, y).
    pub(super) fn coverage(&self, x: f64, y: f64) -> Coverage {
        let d = self
            .edges
            .iter()
            .map(|e| e.a * x + e.b * y + e.c)
            .fold(f64::INFINITY, f64::min);
        if d < -self.radius {
            Coverage::None
        } else if d > self.radius && self.certain {
            Coverage::Full
        } else {
            Coverage::Partial
        }
    }

    /// The depth the GPU may give a fragment at (x, y) (before any bias).
    pub(super) fn depth(&self, x: f64, y: f64) -> Interval {
        let lo = plane_at(&self.z_lo, x, y) - self.z_reach - self.z_slack;
        let hi = plane_at(&self.z_hi, x, y) + self.z_reach + self.z_slack;
        Interval::new(lo, hi)
    }

    /// Whether the triangle, snapped and with the top-left rule, covers (x, y).
    pub(super) fn covers_nominally(&self, x: f64, y: f64) -> bool {
        let Some(t) = &self.nominal else {
            return false;
        };
        (0..3).all(|i| {
            let (p, q) = (t.p[i], t.p[(i + 1) % 3]);
            let e = (q[0] - p[0]) * (y - p[1]) - (q[1] - p[1]) * (x - p[0]);
            e > 0.0 || (e == 0.0 && t.top_left[i])
        })
    }

    /// The depth at (x, y) from the middles of the vertex depths.
    pub(super) fn nominal_depth(&self, x: f64, y: f64) -> f64 {
        0.5 * (plane_at(&self.z_lo, x, y) + plane_at(&self.z_hi, x, y))
    }

    /// Perspective-correct weights at (x, y), or `None` where the perspective denominator is
    /// not positive (far outside the triangle).
    fn weights(&self, lam: &[[f64; 3]; 3], inv_w: [f64; 3], x: f64, y: f64) -> Option<[f64; 3]> {
        let u: [f64; 3] = std::array::from_fn(|i| plane_at(&lam[i], x, y) * inv_w[i]);
        let sum = u[0] + u[1] + u[2];
        (sum > 0.0).then(|| u.map(|ui| ui / sum))
    }

    /// The range of every varying over the sample-position square about (x, y), widened by
    /// the interpolation slack; `None` where unconstrained.
    pub(super) fn varyings(&self, verts: &[WinVertex], x: f64, y: f64) -> Option<Varyings> {
        let lam = self.lambda.as_ref()?;
        let v = self.v.map(|i| &verts[i as usize]);
        let inv_w = v.map(|w| w.inv_w);
        let mut lo = [f64::INFINITY; 6];
        let mut hi = [f64::NEG_INFINITY; 6];
        let r = self.radius;
        for (cx, cy) in [
            (x - r, y - r),
            (x + r, y - r),
            (x - r, y + r),
            (x + r, y + r),
        ] {
            let w = self.weights(lam, inv_w, cx, cy)?;
            for k in 0..6 {
                let l: f64 = (0..3).map(|i| w[i] * v[i].attrs[k].lo).sum();
                let h: f64 = (0..3).map(|i| w[i] * v[i].attrs[k].hi).sum();
                lo[k] = lo[k].min(l);
                hi[k] = hi[k].max(h);
            }
        }
        let out: [Interval; 6] =
            std::array::from_fn(|k| Interval::new(lo[k] - self.slack[k], hi[k] + self.slack[k]));
        Some(Varyings {
            position_eye: [out[0], out[1], out[2]],
            normal_eye: [out[3], out[4], out[5]],
        })
    }

    /// The varyings at (x, y) from the middles of the vertex values.
    pub(super) fn nominal_varyings(
        &self,
        verts: &[WinVertex],
        x: f64,
        y: f64,
    ) -> Option<NominalVaryings> {
        let lam = self.lambda.as_ref()?;
        let v = self.v.map(|i| &verts[i as usize]);
        let w = self.weights(lam, v.map(|w| w.inv_w), x, y)?;
        let a: [f32; 6] = std::array::from_fn(|k| {
            (0..3)
                .map(|i| w[i] * 0.5 * (v[i].attrs[k].lo + v[i].attrs[k].hi))
                .sum::<f64>() as f32
        });
        Some(NominalVaryings {
            position_eye: [a[0], a[1], a[2]],
            normal_eye: [a[3], a[4], a[5]],
        })
    }
}

/// The snapped triangle oriented for positive edge functions, with its top and left edges;
/// `None` where it has zero area, or (surface) faces away.
///
/// The fill rule is Vulkan's and Direct3D's top-left rule: a sample exactly on an edge belongs
/// to the triangle when the edge is a top edge (horizontal, the triangle below it) or a left
/// edge (the triangle to its right). With y down and positive edge functions inside, edge
/// p → q is top when q − p points along +x with no y change and left when it points up (−y).
/// Snapped coordinates have 8 to 16 fraction bits and at most 15 integer bits, so the edge
/// functions are exact in f64 and a sample on a shared edge is owned by exactly one side.
fn nominal_tri(p: [[f64; 2]; 3], front_only: bool) -> Option<NominalTri> {
    let a2 = area2(p[0], p[1], p[2]);
    if a2 == 0.0 || (front_only && a2 > 0.0) {
        return None;
    }
    let p = if a2 > 0.0 { p } else { [p[0], p[2], p[1]] };
    let top_left = [0, 1, 2].map(|i| {
        let (s, e) = (p[i], p[(i + 1) % 3]);
        let (dx, dy) = (e[0] - s[0], e[1] - s[1]);
        dy < 0.0 || (dy == 0.0 && dx > 0.0)
    });
    Some(NominalTri { p, top_left })
}

/// λ₁ and λ₂ from the edge functions through vertex 0, λ₀ = 1 − λ₁ − λ₂.
fn barycentric(a: [f64; 2], b: [f64; 2], c: [f64; 2], a2: f64) -> [[f64; 3]; 3] {
    let l1 = [
        (c[1] - a[1]) / a2,
        -(c[0] - a[0]) / a2,
        (-a[0] * (c[1] - a[1]) + (c[0] - a[0]) * a[1]) / a2,
    ];
    let l2 = [
        -(b[1] - a[1]) / a2,
        (b[0] - a[0]) / a2,
        (a[0] * (b[1] - a[1]) - (b[0] - a[0]) * a[1]) / a2,
    ];
    let l0 = [-l1[0] - l2[0], -l1[1] - l2[1], 1.0 - l1[2] - l2[2]];
    [l0, l1, l2]
}

/// The affine function through the three vertex values.
fn plane(lam: &[[f64; 3]; 3], values: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|k| (0..3).map(|i| lam[i][k] * values[i]).sum())
}

/// The largest difference between two vertex values (interval ends included).
fn spread_of(v: [Interval; 3]) -> f64 {
    let lo = v.iter().map(|z| z.lo).fold(f64::INFINITY, f64::min);
    let hi = v.iter().map(|z| z.hi).fold(f64::NEG_INFINITY, f64::max);
    hi - lo
}

/// The interpolation slack of each varying: the GPU evaluates P = a/w and Q = 1/w as planes
/// in f32 and divides; |δa| ≤ (δP + |a|·δQ) / Q_min, plus the division's 2.5 ULP and the
/// relative error of each vertex's w, which moves its weight by twice as much.
fn attribute_slack(lam: &[[f64; 3]; 3], v: [&WinVertex; 3], k: f64, l: f64) -> [f64; 6] {
    let q = v.map(|w| w.inv_w);
    let q_min = q.iter().copied().fold(f64::INFINITY, f64::min);
    let q_plane = plane(lam, q);
    let dq = plane_slack(
        q.iter().copied().fold(0.0, f64::max),
        spread_of(q.map(|x| Interval::new(x, x))),
        q_plane[0].abs() + q_plane[1].abs(),
        k,
        l,
    );
    let w_rel = v.iter().map(|w| w.w_rel).fold(0.0, f64::max);
    std::array::from_fn(|c| {
        let p: [Interval; 3] = std::array::from_fn(|i| {
            Interval::new(v[i].attrs[c].lo * q[i], v[i].attrs[c].hi * q[i])
        });
        let p_mid = p.map(|x| 0.5 * (x.lo + x.hi));
        let p_plane = plane(lam, p_mid);
        let dp = plane_slack(
            p.iter().map(|x| x.mag()).fold(0.0, f64::max),
            spread_of(p),
            p_plane[0].abs() + p_plane[1].abs(),
            k,
            l,
        );
        let a_max = v.iter().map(|w| w.attrs[c].mag()).fold(0.0, f64::max);
        (dp + a_max * dq) / q_min + (4.0 * U + 2.0 * w_rel) * a_max
    })
}
