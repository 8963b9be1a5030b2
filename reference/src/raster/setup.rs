//! The reference rasterizer's front end: vertex stage, near and far clipping, perspective
//! divide, viewport mapping, culling and triangle setup. See the derivations in [`super`].

use glam::Vec3;

use crate::bounds;
use crate::edge_mesh::EdgeMesh;
use crate::inflate::InflatedVertex;
use crate::inflate_bounds;
use crate::interval::{self as iv, Interval, F32_UNIT_ROUNDOFF as U};
use crate::mesh::Mesh;
use crate::scene::{Frame, WorldFrame};

use super::values::Viewport;

/// What the vertex stage hands the rasterizer for one vertex: the clip position and the
/// varyings (eye-space position, then eye-space normal), each as the interval the GPU's f32
/// arithmetic may land in. `defined` is false where the GPU's varyings have no value
/// (`normalize` of a zero normal).
#[derive(Clone, Copy, Debug)]
pub(super) struct StageOut {
    pub clip: [Interval; 4],
    pub attrs: [Interval; 6],
    pub defined: bool,
}

/// `vs_surface` (shaders/surface.wgsl) in interval arithmetic.
pub(super) fn surface_vertex(frame: &Frame, p: Vec3, n: Vec3) -> StageOut {
    let one = Interval::point(1.0);
    let [px, py, pz] = iv::vec(p.to_array());
    let pe = iv::mat4_mul_vec4(&frame.model_view, [px, py, pz, one]);
    let clip = iv::mat4_mul_vec4(&frame.proj, pe);
    stage_out(clip, pe, &frame.normal_matrix, n)
}

/// The world vertex stage of the WebGL2 course's scene (`world_vertex` of
/// `shaders/world.wgsl`): the world position model · (p, 1), the unit world normal by the
/// normal matrix, and the clip position projection · view · world in any association.
pub(super) fn world_vertex(world: &WorldFrame, p: Vec3, n: Vec3) -> StageOut {
    let one = Interval::point(1.0);
    let [px, py, pz] = iv::vec(p.to_array());
    let pw = iv::mat4_mul_vec4(&world.model, [px, py, pz, one]);
    let clip = iv::mat4_chain_vec4(
        &[&world.projection, &world.view],
        [pw[0], pw[1], pw[2], one],
    );
    stage_out(clip, pw, &world.normal_matrix, n)
}

/// A vertex's outputs: its clip position, the position `p` and the normal `n` taken by
/// `normal_matrix` (w = 0) and normalised, undefined where its length may be 0.
fn stage_out(
    clip: [Interval; 4],
    p: [Interval; 4],
    normal_matrix: &[[f32; 4]; 4],
    n: Vec3,
) -> StageOut {
    let zero = Interval::point(0.0);
    let [nx, ny, nz] = iv::vec(n.to_array());
    let ne = iv::mat4_mul_vec4(normal_matrix, [nx, ny, nz, zero]);
    let ne = [ne[0], ne[1], ne[2]];
    let defined = iv::dot(ne, ne).lo > 0.0;
    let ne = if defined {
        iv::normalize(ne)
    } else {
        [zero; 3]
    };
    StageOut {
        clip,
        attrs: [p[0], p[1], p[2], ne[0], ne[1], ne[2]],
        defined,
    }
}

/// One position the outline vertex stage may give an edge-quad vertex: the object-space
/// position as intervals, its f32 bits (two vertices with equal bits land on the same pixel
/// position on any GPU, so a triangle with two of them is never drawn), and whether the
/// nominal decision takes it.
#[derive(Clone, Copy, Debug)]
pub(super) struct OutlineOption {
    pub position: [Interval; 3],
    pub bits: [u32; 3],
    pub nominal: bool,
}

/// A silhouette decision this far from 0, relative to the sum of the dot product's term
/// magnitudes, is certain without the interval bounds: the f64 eye-space values differ from
/// the GPU's f32 ones by a few units of 2⁻²⁴ relative, which [`bounds::outline_vertex`]
/// bounds at about 1e-6; 1e-4 leaves a hundredfold margin. Only vertices inside the margin pay
/// for the interval bounds (most edges of a large mesh are far from the silhouette).
const CERTAIN_FACING: f64 = 1e-4;

/// `vs_outline` (shaders/outline.wgsl) for edge-mesh vertex `k`: one option, or two where
/// [`bounds::outline_vertex`] finds the silhouette decision ambiguous.
pub(super) fn outline_options(frame: &Frame, edges: &EdgeMesh, k: usize) -> Vec<OutlineOption> {
    let v = &edges.vertices[k];
    let still = OutlineOption {
        position: iv::vec(v.position),
        bits: v.position.map(f32::to_bits),
        nominal: true,
    };
    // The GPU's displaced position is position + thickness·normal in f32: exactly `position`
    // where the normal is zero (the on-edge vertices), which then stay where they are.
    let displaced: [f32; 3] =
        std::array::from_fn(|c| v.position[c] + frame.thickness * v.normal[c]);
    if displaced.map(f32::to_bits) == still.bits {
        return vec![still];
    }
    let t = frame.transforms();
    let (mv, nm) = (t.model_view.as_dmat4(), t.normal_matrix.as_dmat4());
    let pe = mv.transform_point3(Vec3::from(v.position).as_dvec3());
    let facing = |n: [f32; 3]| {
        let ne = nm.transform_vector3(Vec3::from(n).as_dvec3());
        let d = -ne.dot(pe);
        (
            d > 0.0,
            d.abs() > CERTAIN_FACING * (ne * pe).abs().element_sum(),
        )
    };
    let ((left, sure_l), (right, sure_r)) = (facing(v.left_normal), facing(v.right_normal));
    if sure_l && sure_r && left == right {
        return vec![still];
    }
    let b = bounds::outline_vertex(frame, v);
    let moved = |nominal| OutlineOption {
        position: b.displaced,
        bits: displaced.map(f32::to_bits),
        nominal,
    };
    match b.silhouette {
        Some(true) => vec![moved(true)],
        Some(false) => vec![still],
        None => {
            let nominal = crate::silhouette::outline_vertex(frame, v).silhouette;
            vec![
                moved(nominal),
                OutlineOption {
                    nominal: !nominal,
                    ..still
                },
            ]
        }
    }
}

/// The stage output of an outline vertex at `position`: no varyings (fs_outline is constant).
pub(super) fn outline_vertex(frame: &Frame, position: [Interval; 3]) -> StageOut {
    StageOut {
        clip: bounds::OutlineBounds::clip_of(frame, position),
        attrs: [Interval::point(0.0); 6],
        defined: true,
    }
}

/// A vertex after the divide and viewport mapping, in window coordinates (pixels, y down).
#[derive(Clone, Copy, Debug)]
pub(super) struct WinVertex {
    /// The middle of the window position's interval.
    pub xy: [f64; 2],
    /// The half-width of that interval: how far the GPU's f32 position may lie from `xy`,
    /// before snapping.
    pub float_radius: f64,
    /// 1 / w (nominal), for perspective-correct interpolation.
    pub inv_w: f64,
    /// The relative half-width of w.
    pub w_rel: f64,
    /// z / w: the fragment depth with the viewport's 0..1 depth range.
    pub depth: Interval,
    /// The varyings (see [`StageOut`]).
    pub attrs: [Interval; 6],
    pub defined: bool,
}

/// A vertex in clip space during clipping: nominal values, intervals, and whether the clipper
/// made it (its window position then comes from f64 arithmetic with a wider radius).
#[derive(Clone, Copy, Debug)]
struct ClipVertex {
    out: StageOut,
    generated: bool,
}

fn mid(i: Interval) -> f64 {
    0.5 * (i.lo + i.hi)
}

/// Signed distances to the two clip planes that depth limits: z ≥ 0 (near) and z ≤ w (far).
/// wgpu's clip volume is −w ≤ x, y ≤ w, 0 ≤ z ≤ w; GPUs clip only near and far and rasterize
/// the rest in a guard band, which covers the same pixels as clipping at the viewport.
fn plane(v: &StageOut, k: usize) -> f64 {
    let (z, w) = (mid(v.clip[2]), mid(v.clip[3]));
    if k == 0 {
        z
    } else {
        w - z
    }
}

/// Certainly inside both planes, with w bounded away from zero.
pub(super) fn surely_inside(v: &StageOut) -> bool {
    let (z, w) = (v.clip[2], v.clip[3]);
    w.lo > 0.0 && z.lo >= 0.0 && z.hi <= w.lo
}

/// Relative slack on the values of a vertex the clipper made: the GPU computes the crossing
/// t = d₀ / (d₀ − d₁) and lerps in f32, a few rounding steps on each component; 64 u
/// leaves a wide margin for that and for our crossing differing from the GPU's.
const CLIP_SLACK: f64 = 64.0 * U;

fn lerp(a: Interval, b: Interval, t: f64) -> Interval {
    let lo = a.lo + t * (b.lo - a.lo);
    let hi = a.hi + t * (b.hi - a.hi);
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    Interval::new(lo, hi).widen(CLIP_SLACK * a.mag().max(b.mag()))
}

/// Sutherland–Hodgman against the near and far planes, on the nominal values.
fn clip_polygon(tri: [StageOut; 3]) -> Vec<ClipVertex> {
    let mut poly: Vec<ClipVertex> = tri
        .iter()
        .map(|&out| ClipVertex {
            out,
            generated: false,
        })
        .collect();
    for k in 0..2 {
        let mut next = Vec::with_capacity(poly.len() + 1);
        for i in 0..poly.len() {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            let (da, db) = (plane(&a.out, k), plane(&b.out, k));
            if da >= 0.0 {
                next.push(a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                let t = da / (da - db);
                let out = StageOut {
                    clip: std::array::from_fn(|c| lerp(a.out.clip[c], b.out.clip[c], t)),
                    attrs: std::array::from_fn(|c| lerp(a.out.attrs[c], b.out.attrs[c], t)),
                    defined: a.out.defined && b.out.defined,
                };
                next.push(ClipVertex {
                    out,
                    generated: true,
                });
            }
        }
        poly = next;
        if poly.len() < 3 {
            return Vec::new();
        }
    }
    poly
}

/// The divide and viewport transform: x_win = (x/w + 1)·W/2, y_win = (1 − y/w)·H/2 (y down),
/// depth z/w. In interval arithmetic for the vertex stage's own outputs; for vertices the
/// clipper made, in f64 with a radius of 64 u of the window extent (the clipper's f32 error,
/// see [`CLIP_SLACK`], carried through the divide).
pub(super) fn to_window(out: &StageOut, generated: bool, vp: &Viewport) -> Option<WinVertex> {
    let [x, y, z, w] = out.clip;
    let (hw, hh) = (f64::from(vp.width) / 2.0, f64::from(vp.height) / 2.0);
    if !generated && w.lo > 0.0 {
        let (hwi, hhi) = (Interval::new(hw, hw), Interval::new(hh, hh));
        let xw = x.div(w).mul(hwi).add(hwi);
        let yw = hhi.sub(y.div(w).mul(hhi));
        return Some(WinVertex {
            xy: [mid(xw), mid(yw)],
            float_radius: 0.5 * xw.width().max(yw.width()),
            inv_w: 1.0 / mid(w),
            w_rel: 0.5 * w.width() / w.lo,
            depth: z.div(w),
            attrs: out.attrs,
            defined: out.defined,
        });
    }
    let wm = mid(w);
    if wm <= 0.0 {
        return None;
    }
    let (xn, yn) = (mid(x) / wm, mid(y) / wm);
    let zn = mid(z) / wm;
    Some(WinVertex {
        xy: [(xn + 1.0) * hw, (1.0 - yn) * hh],
        float_radius: CLIP_SLACK * (hw + hh) * (1.0 + xn.abs() + yn.abs()),
        inv_w: 1.0 / wm,
        w_rel: CLIP_SLACK + 0.5 * w.width() / wm,
        depth: Interval::new(zn, zn).widen(CLIP_SLACK * (1.0 + zn.abs())),
        attrs: out.attrs,
        defined: out.defined,
    })
}

/// The window-space polygon of a triangle after clipping (3 to 5 vertices), or empty.
pub(super) fn clipped_window_polygon(tri: [StageOut; 3], vp: &Viewport) -> Vec<WinVertex> {
    let poly: Vec<ClipVertex> = if tri.iter().all(surely_inside) {
        tri.iter()
            .map(|&out| ClipVertex {
                out,
                generated: false,
            })
            .collect()
    } else {
        clip_polygon(tri)
    };
    let win: Option<Vec<WinVertex>> = poly
        .iter()
        .map(|v| to_window(&v.out, v.generated, vp))
        .collect();
    win.unwrap_or_default()
}

/// Twice the signed area of a window-space triangle (positive: clockwise on screen, since y
/// points down; the pipeline's counter-clockwise front faces in NDC are negative here).
pub(super) fn area2(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
}

/// How much twice the area can change when every vertex moves by at most `r` in x and y:
/// A₂ = (b − a) × (c − a) changes by (δb − δa) × (c − a) + (b − a) × (δc − δa) + (δb − δa) ×
/// (δc − δa), and |u × v| ≤ ‖u‖∞·‖v‖₁ with ‖δb − δa‖∞ ≤ 2r, ‖δc − δa‖₁ ≤ 4r.
pub(super) fn area2_uncertainty(a: [f64; 2], b: [f64; 2], c: [f64; 2], r: f64) -> f64 {
    let l1 = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).abs() + (p[1] - q[1]).abs();
    2.0 * r * (l1(c, a) + l1(b, a)) + 8.0 * r * r
}

/// The vertex position on the GPU's sub-pixel grid (round to nearest; the radius allows a
/// whole step, so truncating hardware is covered too).
pub(super) fn snap(p: [f64; 2], bits: u32) -> [f64; 2] {
    let s = f64::from(1u32 << bits);
    p.map(|c| (c * s).round() / s)
}

/// The mesh's vertex-stage outputs, one per vertex: by the C++ course's eye-space stage, or
/// by the WebGL2 course's world-space stage where `world` is given.
pub(super) fn surface_vertices(
    mesh: &Mesh,
    frame: &Frame,
    world: Option<&WorldFrame>,
) -> Vec<StageOut> {
    mesh.positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let n = mesh.normals.get(i).copied().unwrap_or(Vec3::ZERO);
            match world {
                Some(w) => world_vertex(w, *p, n),
                None => surface_vertex(frame, *p, n),
            }
        })
        .collect()
}

/// The inflated outline's vertex-stage outputs, one per mesh vertex: the clip position of
/// [`inflate_bounds::inflated_clip`], no varyings, and whether the inflation's direction is
/// defined; where it may not be (the view normal's x and y may both be 0), the position of
/// [`inflate_bounds::inflated_clip_undefined`], whose triangles may also not be drawn.
pub(super) fn inflated_vertices(mesh: &Mesh, frame: &WorldFrame) -> Vec<(StageOut, bool)> {
    mesh.positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let n = mesh.normals.get(i).copied().unwrap_or(Vec3::ZERO);
            let v = InflatedVertex::new(frame, p.to_array(), n.to_array());
            let (clip, defined) = match inflate_bounds::inflated_clip(&v) {
                Some(clip) => (clip, true),
                None => (inflate_bounds::inflated_clip_undefined(&v), false),
            };
            let out = StageOut {
                clip,
                attrs: [Interval::point(0.0); 6],
                defined: true,
            };
            (out, defined)
        })
        .collect()
}

/// Slack for the GPU's evaluation of one interpolated quantity (see the module
/// documentation, "Interpolation arithmetic"): 16 u × (S·K + P + G·L), for plane values of
/// magnitude `p_max`, differences between vertices up to `spread`, screen gradient (L1) `grad`,
/// shape factor `k` and framebuffer extent `l`.
pub(super) fn plane_slack(p_max: f64, spread: f64, grad: f64, k: f64, l: f64) -> f64 {
    16.0 * U * (spread * k + p_max + grad * l)
}

/// The depth bias of the outline pass (wgpu `DepthBiasState { constant: 1, slope_scale: 1.0 }`)
/// for one triangle: the interval it may take and its nominal value.
///
/// Vulkan ("Depth Bias"): o = m × slopeFactor + r × constantFactor, m the triangle's maximum
/// depth slope in window coordinates, √((∂z/∂x)² + (∂z/∂y)²) or as implementations may
/// approximate it max(|∂z/∂x|, |∂z/∂y|); for a floating-point depth format r = 2^(e − 23), e the
/// exponent of the primitive's maximum z. OpenGL's glPolygonOffset for float depth says the
/// same. The slope comes from snapped vertices, so it is bounded first ([`slope_bounds`]); then
/// no cleverness: the bias may lie anywhere in [m_lo / 2, 2·m_hi + 8·r], a factor of two either
/// way on the slope (implementations differ in where they measure it and in f32 rounding) and
/// the constant term only above (where it is a few ULP of z, next to the slope term).
pub(super) fn depth_bias(v: [&WinVertex; 3], radius: f64) -> (Interval, f64) {
    let max_z = v
        .iter()
        .map(|w| w.depth.hi)
        .fold(f64::NEG_INFINITY, f64::max);
    let r = if max_z > 0.0 {
        (max_z.log2().floor() - 23.0).exp2()
    } else {
        (-149f64).exp2()
    };
    let (m_lo, m_hi, m_nominal) = slope_bounds(v, radius);
    (
        Interval::new(0.5 * m_lo, 2.0 * m_hi + 8.0 * r),
        m_nominal + r,
    )
}

/// Bounds on the maximum depth slope the GPU measures from its snapped vertices: (lowest with
/// the max form, highest with the √ form, nominal max form). The depth plane's gradient is
/// g = M / A₂ with M built from depth and position differences; moving the vertices by at most
/// `radius` and the depths by their interval half-widths changes M by at most δM (first order
/// in each, below) and A₂ by [`area2_uncertainty`], so |δg| ≤ (δM + |g|·δA₂) / (|A₂| − δA₂).
/// A triangle thin enough that δA₂ ≥ |A₂| / 2 gets [0, ∞).
fn slope_bounds(v: [&WinVertex; 3], radius: f64) -> (f64, f64, f64) {
    let (a, b, c) = (v[0].xy, v[1].xy, v[2].xy);
    let a2 = area2(a, b, c);
    let da2 = area2_uncertainty(a, b, c, radius);
    let z = v.map(|w| mid(w.depth));
    let (dz1, dz2) = (z[1] - z[0], z[2] - z[0]);
    let (dx1, dy1, dx2, dy2) = (b[0] - a[0], b[1] - a[1], c[0] - a[0], c[1] - a[1]);
    if a2.abs() <= 2.0 * da2 {
        return (0.0, f64::INFINITY, 0.0);
    }
    let gx = (dz1 * dy2 - dz2 * dy1) / a2;
    let gy = (dx1 * dz2 - dx2 * dz1) / a2;
    let wz = v.iter().map(|w| 0.5 * w.depth.width()).fold(0.0, f64::max);
    let d_m = 2.0 * wz * (dx1.abs() + dy1.abs() + dx2.abs() + dy2.abs() + 4.0 * radius)
        + 4.0 * radius * (dz1.abs() + dz2.abs());
    let g = gx.abs().max(gy.abs());
    let err = (d_m + g * da2) / (a2.abs() - da2);
    let m_lo = (g - err).max(0.0);
    let m_hi = (gx.abs() + err).hypot(gy.abs() + err);
    (m_lo, m_hi, g)
}
