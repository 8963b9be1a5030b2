//! One band of the reference frame: the surface pass into pruned per-pixel candidate lists,
//! the outline pass against the depth (the edge mesh) or the stencil (the inflated mesh) those
//! leave, and the pixels' classes.

use crate::interval::Interval;

use super::prim::Prim;
use super::{
    Band, Candidate, Coverage, Outline, Pixel, PixelClass, Rasterizer, BAND_ROWS, MAX_CANDIDATES,
};

impl Rasterizer {
    /// Rasterizes band `index`.
    pub fn band(&self, index: usize) -> Band {
        let width = self.viewport.width;
        let y0 = index as u32 * BAND_ROWS;
        let y1 = (y0 + BAND_ROWS).min(self.viewport.height);
        let mut s = Slots::new((width * (y1 - y0)) as usize);
        let surface = (&self.surface[..], &self.surface_bins[index][..]);
        self.each_covered(surface, y0, y1, |id, p, (qx, qy), coverage, i| {
            let depth = p.depth(qx, qy);
            // Cleared to 1.0 and tested with Less: at 1.0 or beyond a fragment fails.
            if depth.lo < 1.0 {
                let full = coverage == Coverage::Full && depth.hi < 1.0;
                s.insert(
                    i,
                    Slot {
                        prim: id,
                        full,
                        depth,
                    },
                );
            }
            if p.covers_nominally(qx, qy) {
                let z = p.nominal_depth(qx, qy);
                if z < s.nominal_depth[i] {
                    s.nominal_depth[i] = z;
                    s.nominal[i] = Some(id);
                }
            }
        });

        let mut outline = vec![Outline::No; s.count.len()];
        let mut nominal_outline = vec![false; s.count.len()];
        if self.inflated {
            self.inflated_pass(index, y0, y1, &s, &mut outline, &mut nominal_outline);
        } else {
            self.edge_pass(index, y0, y1, &s, &mut outline, &mut nominal_outline);
        }
        self.assemble(y0, y1, &s, &outline, &nominal_outline)
    }

    /// The edge-mesh outline against the depth the surface left: certainly shown where a
    /// FULL fragment lies in front of every surface fragment, perhaps where one may.
    fn edge_pass(
        &self,
        index: usize,
        y0: u32,
        y1: u32,
        s: &Slots,
        outline: &mut [Outline],
        nominal_outline: &mut [bool],
    ) {
        // The depth buffer after the surface pass lies in [lowest, highest].
        let lowest: Vec<f64> = (0..s.count.len())
            .map(|i| s.list(i).iter().map(|c| c.depth.lo).fold(1.0, f64::min))
            .collect();
        let highest: Vec<f64> = s.best_full.iter().map(|b| b.min(1.0)).collect();
        let prims = (&self.outline[..], &self.outline_bins[index][..]);
        self.each_covered(prims, y0, y1, |_, p, (qx, qy), coverage, i| {
            let z = p.depth(qx, qy);
            let (lo, hi) = (z.lo + p.bias.lo, z.hi + p.bias.hi);
            if coverage == Coverage::Full && hi < lowest[i] {
                outline[i] = Outline::Yes;
            } else if lo < highest[i] {
                outline[i] = outline[i].max(Outline::Maybe);
            }
            if p.covers_nominally(qx, qy)
                && p.nominal_depth(qx, qy) + p.nominal_bias < s.nominal_depth[i]
            {
                nominal_outline[i] = true;
            }
        });
    }

    /// The inflated outline through the stencil the surface left: certainly shown where a
    /// FULL fragment covers a pixel that no surface fragment can reach (the stencil certainly
    /// 0), perhaps where one covers it at all and no FULL surface fragment passed the depth
    /// test (the stencil may be 0).
    fn inflated_pass(
        &self,
        index: usize,
        y0: u32,
        y1: u32,
        s: &Slots,
        outline: &mut [Outline],
        nominal_outline: &mut [bool],
    ) {
        let zero_certain = |i: usize| s.count[i] == 0 && !s.overflow[i];
        let zero_possible = |i: usize| s.best_full[i] == f64::INFINITY;
        let prims = (&self.outline[..], &self.outline_bins[index][..]);
        self.each_covered(prims, y0, y1, |_, p, (qx, qy), coverage, i| {
            if !zero_possible(i) {
                return;
            }
            outline[i] = if coverage == Coverage::Full && zero_certain(i) {
                Outline::Yes
            } else {
                outline[i].max(Outline::Maybe)
            };
            if p.covers_nominally(qx, qy) && s.nominal[i].is_none() {
                nominal_outline[i] = true;
            }
        });
    }

    /// Calls `visit(id, prim, centre, coverage, i)` for every pixel of rows `y0..y1` that a
    /// primitive of the band's bin `(prims, bin)` may cover: the primitive's index, the pixel's
    /// centre, the coverage class (never NONE) and the pixel's index in the band.
    fn each_covered(
        &self,
        (prims, bin): (&[Prim], &[u32]),
        y0: u32,
        y1: u32,
        mut visit: impl FnMut(u32, &Prim, (f64, f64), Coverage, usize),
    ) {
        let width = self.viewport.width;
        for &id in bin {
            let p = &prims[id as usize];
            for y in p.bbox.y0.max(y0)..=p.bbox.y1.min(y1 - 1) {
                for x in p.bbox.x0..=p.bbox.x1 {
                    let centre = (f64::from(x) + 0.5, f64::from(y) + 0.5);
                    let coverage = p.coverage(centre.0, centre.1);
                    if coverage != Coverage::None {
                        visit(id, p, centre, coverage, ((y - y0) * width + x) as usize);
                    }
                }
            }
        }
    }

    fn assemble(
        &self,
        y0: u32,
        y1: u32,
        s: &Slots,
        outline: &[Outline],
        nominal_outline: &[bool],
    ) -> Band {
        let width = self.viewport.width;
        let mut pixels = Vec::with_capacity(s.count.len());
        let mut candidates = Vec::new();
        for (i, &o) in outline.iter().enumerate() {
            let (x, y) = (i as u32 % width, y0 + i as u32 / width);
            let (qx, qy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            let start = candidates.len() as u32;
            let unresolved = s.overflow[i];
            let background = s.best_full[i] == f64::INFINITY;
            if o != Outline::Yes {
                for c in s.list(i) {
                    let p = &self.surface[c.prim as usize];
                    candidates.push(Candidate {
                        triangle: p.source,
                        coverage: if c.full {
                            Coverage::Full
                        } else {
                            Coverage::Partial
                        },
                        depth: c.depth,
                        varyings: p.varyings(&self.verts, qx, qy),
                    });
                }
            }
            let n = candidates.len() as u32 - start;
            let class = if unresolved {
                PixelClass::Ambiguous
            } else if o == Outline::Yes {
                PixelClass::Covered
            } else {
                let sources = n + u32::from(background) + u32::from(o == Outline::Maybe);
                match (n, sources) {
                    (0, 1) => PixelClass::NotCovered,
                    (_, 1) => PixelClass::Covered,
                    // Overlapping triangles of the surface alone still cover the pixel.
                    (_, _) if !background && o == Outline::No => PixelClass::Covered,
                    _ => PixelClass::Ambiguous,
                }
            };
            let nominal_prim = s.nominal[i].map(|id| &self.surface[id as usize]);
            pixels.push(Pixel {
                class,
                triangle: nominal_prim.map(|p| p.source),
                nominal: nominal_prim.and_then(|p| p.nominal_varyings(&self.verts, qx, qy)),
                nominal_outline: nominal_outline[i],
                outline: o,
                background,
                unresolved,
                candidates: start..start + n,
            });
        }
        debug_assert_eq!(pixels.len() as u32, width * (y1 - y0));
        Band {
            y0,
            width,
            pixels,
            candidates,
        }
    }
}

/// A surface fragment that may be visible at a pixel.
#[derive(Clone, Copy, Debug)]
struct Slot {
    prim: u32,
    full: bool,
    depth: Interval,
}

/// Per-pixel candidate lists of one band, pruned as they fill: a fragment is dropped once a
/// FULL fragment is certainly in front of it (its depth's upper end below the other's lower
/// end), since `Less` then rejects it in either drawing order.
struct Slots {
    count: Vec<u8>,
    slots: Vec<[Slot; MAX_CANDIDATES]>,
    /// The lowest upper depth of a FULL fragment (∞: none, the background may show).
    best_full: Vec<f64>,
    overflow: Vec<bool>,
    nominal: Vec<Option<u32>>,
    nominal_depth: Vec<f64>,
}

impl Slots {
    fn new(n: usize) -> Slots {
        let empty = Slot {
            prim: 0,
            full: false,
            depth: Interval::point(0.0),
        };
        Slots {
            count: vec![0; n],
            slots: vec![[empty; MAX_CANDIDATES]; n],
            best_full: vec![f64::INFINITY; n],
            overflow: vec![false; n],
            nominal: vec![None; n],
            nominal_depth: vec![1.0; n],
        }
    }

    fn list(&self, i: usize) -> &[Slot] {
        &self.slots[i][..self.count[i] as usize]
    }

    fn insert(&mut self, i: usize, c: Slot) {
        if c.depth.lo > self.best_full[i] {
            return;
        }
        if c.full && c.depth.hi < self.best_full[i] {
            let best = c.depth.hi;
            self.best_full[i] = best;
            let list = &mut self.slots[i];
            let mut kept = 0;
            for j in 0..self.count[i] as usize {
                if list[j].depth.lo <= best {
                    list[kept] = list[j];
                    kept += 1;
                }
            }
            self.count[i] = kept as u8;
        }
        let n = self.count[i] as usize;
        if n < MAX_CANDIDATES {
            self.slots[i][n] = c;
            self.count[i] += 1;
        } else {
            self.overflow[i] = true;
        }
    }
}
