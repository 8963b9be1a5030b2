//! A scalar reference rasterizer: for a mesh, its edge mesh and a [`Frame`], what the GPU may
//! legally show at every pixel of a W × H target. Read it against `Renderer::render`
//! (src/gpu/render.rs) and shaders/surface.wgsl, outline.wgsl:
//!
//! 1. **Vertex stage** (`raster/setup.rs`): clip = proj · (model_view · p), eye-space position and
//!    normal (normalised per vertex, as vs_surface does), all in [`crate::interval`]
//!    arithmetic; for the WebGL2 course's scene ([`Rasterizer::new_world`]) the world-space
//!    position and normal of `shaders/world.wgsl`, clip = projection · view · world; outline vertices through [`crate::bounds::outline_vertex`], both positions
//!    where the silhouette decision is ambiguous.
//! 2. **Clipping** against wgpu's 0 ≤ z ≤ w (near and far; x and y go to the guard band),
//!    **divide** and **viewport**: x = (x_ndc + 1)·W/2, y = (1 − y_ndc)·H/2 (y down), depth
//!    z_ndc; pixel centres at (x + 0.5, y + 0.5).
//! 3. **Culling**: mesh triangles are front faces when counter-clockwise in NDC
//!    (`FrontFace::Ccw`, `Face::Back`); the edge-mesh outline culls nothing, the inflated
//!    outline culls back faces as the surface does.
//! 4. **Coverage classes** per pixel and triangle, as dEQP does: [`Coverage::Full`] when the
//!    centre is inside by more than the sub-pixel uncertainty r, [`Coverage::Partial`] within
//!    r of an edge, [`Coverage::None`] further out.
//! 5. **Depth**: `Less` against a 32-bit float depth buffer cleared to 1.0; two fragments whose
//!    depth intervals overlap may land either way. The edge-mesh outline adds the course's
//!    depth bias. **Stencil** (the inflated outline): the surface writes 1 wherever a fragment
//!    passes the depth test, into a stencil cleared to 0, and the inflated mesh shows only where
//!    the stencil is still 0, that is where no surface fragment passed. The depth buffer there
//!    is still 1.0, or an earlier outline fragment's of the same colour, so its `LessEqual`
//!    passes for every fragment the clipper keeps and decides nothing that shows.
//! 6. **Varyings**: perspective-correct, as the interval each takes over the sample-position
//!    uncertainty plus the slack of the GPU's interpolation arithmetic.
//!
//! # Sub-pixel uncertainty r
//!
//! The GPU snaps each window position to a grid of 2^-bits pixel (Vulkan's
//! `subPixelPrecisionBits`), by rounding or truncation, so it moves by less than one grid step,
//! g = 2^-bits, in x and in y; before that its f32 position differs from ours by the
//! half-width of the vertex stage's interval (e). So every vertex lies within r = g + e (L∞)
//! of ours. Two facts follow for a triangle T whose vertices each move by at most r to T':
//!
//! - **Coverage**: if the square of half-width r about the sample lies inside T, the sample is
//!   inside T' (were it outside, a line would separate it from T', and the square's corner
//!   furthest across that line would lie outside T); if the sample lies more than r outside
//!   one of T's edge lines, it is outside T' (T' ⊂ T + square(r)). Hence FULL and NONE above;
//!   distances are measured in L∞, a·x + b·y + c over |a| + |b|.
//! - **Varyings**: a sample q inside T' has barycentrics λ' in T'; the point q'' = Σλ'ᵢvᵢ of T
//!   has the same barycentrics there and |q − q''|∞ ≤ Σλ'ᵢ·r = r. The GPU's value at q (screen
//!   barycentrics, then perspective weights λᵢ/wᵢ normalised) is exactly the reference's value
//!   at q''. A perspective-correct varying is a ratio of affine functions of the window
//!   position, so over the square its extremes are at the four corners: the reference
//!   evaluates the lower and upper ends of each varying there. Depth is affine: the centre
//!   value ± r·(|∂z/∂x| + |∂z/∂y|).
//!
//! Where culling depends on the snapping (|2·area| within `setup::area2_uncertainty`) the
//! triangle may be drawn or not: its coverage is at most PARTIAL.
//!
//! # Interpolation arithmetic
//!
//! No API bounds the precision of interpolation, so the slack models an f32 implementation:
//! the GPU evaluates P = a/w and Q = 1/w as planes P₀ + Pₓ·(x − x₀) + P_y·(y − y₀) set up from
//! the snapped vertices, with (x₀, y₀) a vertex or the framebuffer origin. The setup's
//! coefficients carry an error of a few u·S·(Σ|Δx| + Σ|Δy|)/|2·area| (S the largest
//! difference of the value between vertices, u = 2⁻²⁴), which the distance to the reference
//! point, up to L = W + H, multiplies: with the shape factor K = (Σ|Δx| + Σ|Δy|)·L/|2·area| that
//! is u·S·K; the evaluation adds a few u·(|P| + |∇P|₁·L). `setup::plane_slack` takes 16 u of
//! each (four times the operation count, as the order and fusing of the operations are not
//! known), then a = P/Q adds (δP + |a|·δQ)/Q_min, 2.5 ULP and the relative error of each w.
//! Depth adds one rounding for the f32 it is stored as. For the course's sphere at 1024 × 768
//! the whole interval of a unit normal's component is about 1e-4 wide (median; 7.5e-4 at the
//! 99th percentile, near the silhouette), mostly this slack, and depth about 1e-5: a few
//! hundredths of 1/255 on the diffuse colour, under 1/255 at the specular peak, far below
//! what a wrong shader changes.

mod band;
mod prim;
mod setup;
mod values;

#[cfg(test)]
mod tests;

use std::ops::Range;

use crate::edge_mesh::EdgeMesh;
use crate::interval::Interval;
use crate::mesh::Mesh;
use crate::scene::{Frame, WorldFrame};

use prim::{Kind, Prim};
use setup::{StageOut, WinVertex};
pub use values::{Coverage, NominalVaryings, Outline, PixelClass, Varyings, Viewport};

/// A surface triangle that may be the one seen at a pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Candidate {
    /// Index into the mesh's triangles.
    pub triangle: u32,
    /// How it covers the pixel.
    pub coverage: Coverage,
    /// The depth its fragment may have.
    pub depth: Interval,
    /// Its varyings, or `None` where they are unconstrained (a degenerate triangle or an
    /// undefined vertex normal): any colour may show.
    pub varyings: Option<Varyings>,
}

/// One pixel of the reference frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Pixel {
    /// The class.
    pub class: PixelClass,
    /// The surface triangle the nominal (snapped, top-left, nominal depth) rasterization shows,
    /// or `None` for the background.
    pub triangle: Option<u32>,
    /// Its varyings at the pixel centre.
    pub nominal: Option<NominalVaryings>,
    /// Whether the nominal rasterization shows the outline here.
    pub nominal_outline: bool,
    /// Whether the outline pass shows.
    pub outline: Outline,
    /// Whether the clear colour may show.
    pub background: bool,
    /// More triangles may show than the rasterizer tracks per pixel ([`MAX_CANDIDATES`]):
    /// anything may show. Always [`PixelClass::Ambiguous`].
    pub unresolved: bool,
    /// The surface triangles that may show, in [`Band::candidates`]; empty where the outline
    /// certainly shows.
    pub candidates: Range<u32>,
}

/// The most surface triangles tracked at one pixel. More are possible only within r of a
/// vertex shared by many triangles at equal depth; such a pixel is unresolved.
pub const MAX_CANDIDATES: usize = 4;

/// Rows per band: the unit of work (and of threads, for callers that split the frame).
pub const BAND_ROWS: u32 = 16;

/// A horizontal band of the reference frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// The first row.
    pub y0: u32,
    /// The width in pixels.
    pub width: u32,
    /// Row-major pixels of rows y0 .. y0 + pixels.len() / width.
    pub pixels: Vec<Pixel>,
    /// The candidates the pixels refer to.
    pub candidates: Vec<Candidate>,
}

impl Band {
    /// The pixel at (x, y) of the frame; y must lie in the band.
    pub fn pixel(&self, x: u32, y: u32) -> &Pixel {
        &self.pixels[((y - self.y0) * self.width + x) as usize]
    }

    /// The candidates of a pixel of this band.
    pub fn candidates_of(&self, p: &Pixel) -> &[Candidate] {
        &self.candidates[p.candidates.start as usize..p.candidates.end as usize]
    }
}

/// The outline pass of a frame.
#[derive(Clone, Copy, Debug)]
pub enum OutlinePass<'a> {
    /// The Card & Mitchell edge mesh (the C++ course's and Spring 2022's outline).
    Edges(&'a EdgeMesh),
    /// The mesh inflated in view space and drawn where the stencil the surface left is 0
    /// (the WebGL2 course's from Fall 2022).
    Inflated(&'a WorldFrame),
}

/// A frame set up for rasterization: every triangle through the vertex stage, clipped, culled
/// and set up, and binned by band. Bands are independent, so callers may rasterize them on
/// several threads.
#[derive(Clone, Debug)]
pub struct Rasterizer {
    viewport: Viewport,
    verts: Vec<WinVertex>,
    surface: Vec<Prim>,
    outline: Vec<Prim>,
    surface_bins: Vec<Vec<u32>>,
    outline_bins: Vec<Vec<u32>>,
    /// Whether the outline primitives are the inflated mesh's (else the edge mesh's).
    inflated: bool,
}

impl Rasterizer {
    /// Sets up `mesh` (drawn with back faces culled) and, if given, the `outline` pass for
    /// `frame` on `viewport`.
    ///
    /// # Panics
    /// If the viewport is empty or `sub_pixel_bits` exceeds 16.
    pub fn new(
        mesh: &Mesh,
        outline: Option<OutlinePass>,
        frame: &Frame,
        viewport: Viewport,
    ) -> Rasterizer {
        Rasterizer::with_stage(mesh, outline, frame, None, viewport)
    }

    /// [`Rasterizer::new`] for the WebGL2 course's scene: the surface through the world vertex
    /// stage of `world` (`shaders/world.wgsl`), so that the varyings are the world position
    /// and normal; `frame` serves the edge mesh only.
    ///
    /// # Panics
    /// As [`Rasterizer::new`].
    pub fn new_world(
        mesh: &Mesh,
        outline: Option<OutlinePass>,
        frame: &Frame,
        world: &WorldFrame,
        viewport: Viewport,
    ) -> Rasterizer {
        Rasterizer::with_stage(mesh, outline, frame, Some(world), viewport)
    }

    fn with_stage(
        mesh: &Mesh,
        outline: Option<OutlinePass>,
        frame: &Frame,
        world: Option<&WorldFrame>,
        viewport: Viewport,
    ) -> Rasterizer {
        assert!(viewport.width > 0 && viewport.height > 0 && viewport.sub_pixel_bits <= 16);
        let mut r = Rasterizer {
            viewport,
            verts: Vec::new(),
            surface: Vec::new(),
            outline: Vec::new(),
            surface_bins: Vec::new(),
            outline_bins: Vec::new(),
            inflated: matches!(outline, Some(OutlinePass::Inflated(_))),
        };
        let outs = setup::surface_vertices(mesh, frame, world);
        // Vertices the clipper leaves alone are projected once and shared by their triangles.
        let shared: Vec<Option<u32>> = outs
            .iter()
            .map(|o| {
                let v = setup::to_window(o, false, &viewport)?;
                setup::surely_inside(o).then(|| r.push_vertex(v))
            })
            .collect();
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let ids = tri.map(|i| i as usize);
            if ids.iter().any(|&i| i >= outs.len()) {
                continue;
            }
            let bits = ids.map(|i| mesh.positions[i].to_array().map(f32::to_bits));
            if bits[0] == bits[1] || bits[1] == bits[2] || bits[0] == bits[2] {
                // Two corners at one position: zero area on every GPU.
                continue;
            }
            let known = ids.map(|i| shared[i]);
            let tri_outs = ids.map(|i| outs[i]);
            r.add_triangle(t as u32, known, tri_outs, Kind::Surface, true);
        }
        match outline {
            Some(OutlinePass::Edges(edges)) => r.add_outline(edges, frame),
            Some(OutlinePass::Inflated(inflate)) => r.add_inflated(mesh, inflate),
            None => {}
        }
        r.bin();
        r
    }

    fn push_vertex(&mut self, v: WinVertex) -> u32 {
        self.verts.push(v);
        (self.verts.len() - 1) as u32
    }

    /// Adds the primitives of one triangle: itself when all three vertices were projected
    /// already, else the fan of its clipped polygon.
    fn add_triangle(
        &mut self,
        source: u32,
        known: [Option<u32>; 3],
        outs: [StageOut; 3],
        kind: Kind,
        surface: bool,
    ) {
        let ids: Vec<u32> = if let [Some(a), Some(b), Some(c)] = known {
            vec![a, b, c]
        } else {
            setup::clipped_window_polygon(outs, &self.viewport)
                .into_iter()
                .map(|v| self.push_vertex(v))
                .collect()
        };
        for k in 1..ids.len().saturating_sub(1) {
            let tri = [ids[0], ids[k], ids[k + 1]];
            let v = tri.map(|i| &self.verts[i as usize]);
            if let Some(p) = Prim::new(source, tri, v, &self.viewport, kind) {
                if surface {
                    self.surface.push(p);
                } else {
                    self.outline.push(p);
                }
            }
        }
    }

    /// Adds the outline pass: every edge-mesh triangle, in each variant its vertices'
    /// possible silhouette decisions allow (one, unless a decision is ambiguous).
    fn add_outline(&mut self, edges: &EdgeMesh, frame: &Frame) {
        let options: Vec<Vec<setup::OutlineOption>> = (0..edges.vertices.len())
            .map(|k| setup::outline_options(frame, edges, k))
            .collect();
        for (t, tri) in edges.triangles.iter().enumerate() {
            let o = tri.map(|k| &options[k as usize]);
            let certain = o.iter().all(|v| v.len() == 1);
            for a in o[0] {
                for b in o[1] {
                    for c in o[2] {
                        if a.bits == b.bits || b.bits == c.bits || a.bits == c.bits {
                            continue;
                        }
                        let kind = Kind::Outline {
                            certain,
                            nominal: a.nominal && b.nominal && c.nominal,
                        };
                        let outs = [a, b, c].map(|v| setup::outline_vertex(frame, v.position));
                        self.add_triangle(t as u32, [None; 3], outs, kind, false);
                    }
                }
            }
        }
    }

    /// Adds the inflated outline: every mesh triangle with its vertices inflated, back faces
    /// culled. A triangle whose three vertices have the same position and normal has zero
    /// area on every GPU, as on the surface.
    fn add_inflated(&mut self, mesh: &Mesh, frame: &WorldFrame) {
        let outs = setup::inflated_vertices(mesh, frame);
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let ids = tri.map(|i| i as usize);
            if ids.iter().any(|&i| i >= outs.len()) {
                continue;
            }
            let bits = ids.map(|i| {
                let (p, n) = (mesh.positions[i], mesh.normals.get(i).copied());
                let n = n.unwrap_or_default();
                [p.x, p.y, p.z, n.x, n.y, n.z].map(f32::to_bits)
            });
            if bits[0] == bits[1] || bits[1] == bits[2] || bits[0] == bits[2] {
                continue;
            }
            let tri = ids.map(|i| outs[i]);
            // A vertex whose direction may be undefined may also be NaN, which drops the
            // triangle: it covers nothing for certain (and is not culled, which only widens).
            let kind = if tri.iter().all(|(_, defined)| *defined) {
                Kind::Surface
            } else {
                Kind::Outline {
                    certain: false,
                    nominal: false,
                }
            };
            self.add_triangle(t as u32, [None; 3], tri.map(|(out, _)| out), kind, false);
        }
    }

    fn bin(&mut self) {
        let bands = self.band_count();
        let bin = |prims: &[Prim]| {
            let mut bins = vec![Vec::new(); bands];
            for (i, p) in prims.iter().enumerate() {
                for b in p.bbox.y0 / BAND_ROWS..=p.bbox.y1 / BAND_ROWS {
                    bins[b as usize].push(i as u32);
                }
            }
            bins
        };
        self.surface_bins = bin(&self.surface);
        self.outline_bins = bin(&self.outline);
    }

    /// The viewport.
    pub fn viewport(&self) -> Viewport {
        self.viewport
    }

    /// The number of bands of [`BAND_ROWS`] rows (the last may be shorter).
    pub fn band_count(&self) -> usize {
        self.viewport.height.div_ceil(BAND_ROWS) as usize
    }

    /// Every band, in order, on this thread.
    pub fn rasterize(&self) -> Vec<Band> {
        (0..self.band_count()).map(|b| self.band(b)).collect()
    }
}
