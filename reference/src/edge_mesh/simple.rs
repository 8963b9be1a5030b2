//! The first form of [`EdgeMesh::build`], kept unchanged as the reference that the property
//! tests compare the fast build with: the same rules in their plainest form (a hash map of
//! welded positions, a hash map of open quads, every vertex pushed as it comes).

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use glam::{DVec3, Vec3};

use super::{EdgeMesh, EdgeVertex};
use crate::mesh::{face_normal, Mesh};

/// A multiply-rotate hash for the integer keys of the build's lookups, twice as fast overall
/// as the default SipHash; the keys come from a model the user chose, so hash flooding is no
/// concern.
#[derive(Default)]
struct IdHasher(u64);

impl Hasher for IdHasher {
    fn finish(&self) -> u64 {
        // Folds the well-mixed high bits into the low bits that pick the bucket.
        self.0 ^ (self.0 >> 32)
    }
    fn write(&mut self, bytes: &[u8]) {
        // Not reached by the build's keys, which are tuples of u32.
        bytes.iter().for_each(|&b| self.write_u32(b.into()));
    }
    fn write_u32(&mut self, i: u32) {
        self.0 = (self.0.rotate_left(26) ^ u64::from(i)).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
}

type Map<K, V> = HashMap<K, V, BuildHasherDefault<IdHasher>>;

/// Marks the end of a chain of unmatched quads.
const NONE: u32 = u32::MAX;

/// A sum of normals shorter than this fraction of the sum of their lengths has cancelled:
/// its direction is rounding noise.
const CANCELLED: f64 = 1e-6;

/// The welding key of a position: −0.0 + 0.0 is +0.0, so both zeros share one key.
fn weld_key(p: Vec3) -> (u32, u32, u32) {
    let p = p + Vec3::ZERO;
    (p.x.to_bits(), p.y.to_bits(), p.z.to_bits())
}

/// Welded vertex ids and the smooth normal of each welded position.
struct Welded {
    id: Vec<u32>,
    smooth: Vec<Option<Vec3>>,
}

fn weld(mesh: &Mesh) -> Welded {
    let mut ids: Map<(u32, u32, u32), u32> = Map::default();
    ids.reserve(mesh.positions.len());
    let mut sums: Vec<(DVec3, f64)> = Vec::new();
    let mut id = Vec::with_capacity(mesh.positions.len());
    for (i, p) in mesh.positions.iter().enumerate() {
        let next = sums.len() as u32;
        let w = *ids.entry(weld_key(*p)).or_insert(next);
        if w == next {
            sums.push((DVec3::ZERO, 0.0));
        }
        let n = mesh.normals.get(i).map_or(DVec3::ZERO, |n| n.as_dvec3());
        if n.is_finite() {
            sums[w as usize].0 += n;
            sums[w as usize].1 += n.length();
        }
        id.push(w);
    }
    let smooth = sums
        .iter()
        .map(|&(sum, total)| {
            (sum.length() > CANCELLED * total)
                .then(|| sum.normalize().as_vec3())
                .filter(|n| n.is_finite())
        })
        .collect();
    Welded { id, smooth }
}

/// The quads still unmatched, by the half-edge (a, b) that created them; first in, first out
/// where a non-manifold edge has several.
#[derive(Default)]
struct OpenQuads {
    first: Map<(u32, u32), u32>,
    /// The next open quad of the same half-edge, or [`NONE`].
    next: Vec<u32>,
}

impl OpenQuads {
    fn push(&mut self, half_edge: (u32, u32), q: u32) {
        self.next.push(NONE);
        if let Some(&first) = self.first.get(&half_edge) {
            // A chain longer than one needs a non-manifold edge: rare, and short.
            let mut last = first;
            while self.next[last as usize] != NONE {
                last = self.next[last as usize];
            }
            self.next[last as usize] = q;
        } else {
            self.first.insert(half_edge, q);
        }
    }

    fn take(&mut self, half_edge: (u32, u32)) -> Option<u32> {
        let q = *self.first.get(&half_edge)?;
        match self.next[q as usize] {
            NONE => self.first.remove(&half_edge),
            next => self.first.insert(half_edge, next),
        };
        Some(q)
    }
}

/// Builds the edge quads of `mesh` as the first form of [`EdgeMesh::build`] did.
pub(super) fn build(mesh: &Mesh) -> EdgeMesh {
    let welded = weld(mesh);
    let mut out = EdgeMesh::default();
    let mut open = OpenQuads::default();
    let mut matched = 0;

    for (t, tri) in mesh.triangles.iter().enumerate() {
        let Some(left) = mesh.corners(t).and_then(|[a, b, c]| face_normal(a, b, c)) else {
            out.degenerate_triangles += 1;
            continue;
        };
        for (i, j) in [(0, 1), (1, 2), (2, 0)] {
            let (vi, vj) = (tri[i] as usize, tri[j] as usize);
            let (a, b) = (welded.id[vi], welded.id[vj]);
            if let Some(q) = open.take((b, a)) {
                let start = 4 * q as usize;
                for v in &mut out.vertices[start..start + 4] {
                    v.right_normal = left.to_array();
                }
                matched += 1;
            } else {
                let q = add_quad(&mut out, mesh, &welded, [vi, vj], left);
                open.push((a, b), q);
            }
        }
    }
    out.boundary_edges = out.edge_count() - matched;
    out
}

/// Appends the quad of the half-edge from mesh vertex `ends[0]` to `ends[1]`; returns its index.
fn add_quad(out: &mut EdgeMesh, mesh: &Mesh, welded: &Welded, ends: [usize; 2], left: Vec3) -> u32 {
    let q = out.edge_count() as u32;
    let k0 = 4 * q;
    for v in ends {
        let own = mesh.normals.get(v).copied().unwrap_or(Vec3::ZERO);
        let smooth = welded.smooth[welded.id[v] as usize].unwrap_or(own);
        for normal in [Vec3::ZERO, smooth] {
            out.vertices.push(EdgeVertex {
                position: mesh.positions[v].to_array(),
                normal: normal.to_array(),
                left_normal: left.to_array(),
                right_normal: (-left).to_array(),
            });
        }
    }
    let [k1, k2, k3] = [k0 + 1, k0 + 2, k0 + 3];
    out.triangles.push([k0, k2, k3]);
    out.triangles.push([k0, k3, k1]);
    q
}
