//! Card & Mitchell edge quads: one degenerate quad per mesh edge, which the outline pass
//! fattens on silhouette edges.
//!
//! [`EdgeMesh::build`] follows the course's support code, with welding and explicit rules for
//! the cases the course never met:
//!
//! 1. **Welding.** Vertices are first welded by exact position (the bits of x, y and z, with
//!    −0.0 equal to 0.0), so a mesh split at normal or texture seams yields the edges of the
//!    welded mesh instead of a boundary along every seam.
//! 2. **Half-edges.** Each non-degenerate triangle (t0, t1, t2) adds the half-edges (t0, t1),
//!    (t1, t2), (t2, t0) on welded ids. A half-edge (a, b) first looks for an unmatched quad
//!    created by the reverse half-edge (b, a): if there is one, this face's normal becomes that
//!    quad's right normal on all four vertices and the quad is matched. Otherwise it creates a
//!    quad of four vertices (a, displacement 0), (a, smooth normal of a), (b, displacement 0),
//!    (b, smooth normal of b), all with left normal = this face's normal and right = −left; its
//!    triangles are (k0, k2, k3) and (k0, k3, k1).
//! 3. **Non-manifold edges** (three or more faces): faces are paired in the order they appear,
//!    each with the earliest unmatched quad of the reverse direction; a face left over opens its
//!    own quad, which stays unmatched and is drawn like a boundary edge. **Inconsistent
//!    winding** (two faces crossing an edge in the same direction) gives two unmatched quads.
//! 4. **Boundary edges** are the quads that end unmatched. Their right normal stays −left, so
//!    the two facing signs always differ and they are always outlined.
//! 5. **Degenerate triangles** (where [`face_normal`] is `None`, or with an index out of
//!    range) add no edges and are counted.
//! 6. **Displacement.** The smooth normal of a corner is the normalised sum of the normals of
//!    all mesh vertices welded at its position, so hard-edged meshes with split normals get
//!    joined outlines; where that sum (nearly) cancels, the corner's own normal is used. The
//!    position stored is the corner's own position.
//!
//! The output order depends only on the order of the triangles: hash tables serve lookups only.

use std::collections::HashMap;

use glam::{DVec3, Vec3};

use crate::mesh::{face_normal, Mesh};

#[cfg(test)]
mod simple;

/// One vertex of an edge quad, as the outline pipeline's vertex buffer holds it.
///
/// Keep in sync with shaders/outline.wgsl (attribute locations 0 to 3, stride 48 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct EdgeVertex {
    /// Object-space position of the edge end (location 0).
    pub position: [f32; 3],
    /// Displacement direction: zero on the two on-edge vertices, the smooth normal on the other
    /// two (location 1).
    pub normal: [f32; 3],
    /// Normal of the face that created the quad (location 2).
    pub left_normal: [f32; 3],
    /// Normal of the face on the other side, or −left on a boundary edge (location 3).
    pub right_normal: [f32; 3],
}

/// The edge quads of a mesh: four vertices and two triangles per edge.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EdgeMesh {
    /// Four vertices per edge, in the order of the module's rule 2.
    pub vertices: Vec<EdgeVertex>,
    /// Two triangles per edge, indexing [`EdgeMesh::vertices`].
    pub triangles: Vec<[u32; 3]>,
    /// Edges with a single face (right = −left), including the leftovers of non-manifold
    /// edges and of inconsistent winding.
    pub boundary_edges: usize,
    /// Triangles skipped because [`face_normal`] is `None` or an index is out of range.
    pub degenerate_triangles: usize,
}

/// Marks an empty slot of a lookup table, and a quad that no face has matched yet.
const NONE: u32 = u32::MAX;

/// A sum of normals shorter than this fraction of the sum of their lengths has cancelled:
/// its direction is rounding noise.
const CANCELLED: f64 = 1e-6;

/// The welding key of a position: −0.0 + 0.0 is +0.0, so both zeros share one key.
fn weld_key(p: Vec3) -> [u32; 3] {
    let p = p + Vec3::ZERO;
    [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]
}

/// Multiplies by 2⁶⁴ / φ, so that the top bits of the product, which pick a table slot, depend
/// on every bit of the key (Fibonacci hashing). The keys come from a model the user chose, so
/// hash flooding is no concern.
fn spread(key: u64) -> u64 {
    key.wrapping_mul(0x9e37_79b9_7f4a_7c15)
}

/// The slot count (a power of two, at least twice `len` so that probe runs stay short) and the
/// shift that takes a [`spread`] hash to a slot.
fn table_size(len: usize) -> (usize, u32) {
    let slots = (2 * len).max(16).next_power_of_two();
    (slots, 64 - slots.trailing_zeros())
}

/// What a quad needs of each mesh vertex: its own position and its displacement direction.
struct Ends {
    /// The welded id of each mesh vertex: equal ids, equal weld keys.
    id: Vec<u32>,
    /// The displacement direction of each mesh vertex (rule 6).
    displacement: Vec<Vec3>,
}

/// Welds the mesh vertices by position (rule 1) and sums their normals (rule 6).
fn weld(mesh: &Mesh) -> Ends {
    let n = mesh.positions.len();
    let (slots, shift) = table_size(n);
    // Open addressing with linear probing; a slot holds a welded id, whose key is `keys[id]`.
    let mut table = with_large_pages(slots);
    table.resize(slots, NONE);
    let mut keys: Vec<[u32; 3]> = Vec::with_capacity(n);
    // Per welded id: the sum of the finite normals and the sum of their lengths, in the order
    // of the mesh vertices (the order matters to the last bit).
    let mut sums: Vec<(DVec3, f64)> = with_large_pages(n);
    let mut id = Vec::with_capacity(n);
    for (i, p) in mesh.positions.iter().enumerate() {
        let key = weld_key(*p);
        let hash = spread(spread(u64::from(key[0]) << 32 | u64::from(key[1])) ^ u64::from(key[2]));
        let mut slot = (hash >> shift) as usize;
        let w = loop {
            match table[slot] {
                NONE => {
                    let w = keys.len() as u32;
                    table[slot] = w;
                    keys.push(key);
                    sums.push((DVec3::ZERO, 0.0));
                    break w;
                }
                w if keys[w as usize] == key => break w,
                _ => slot = (slot + 1) & (slots - 1),
            }
        };
        let n = mesh.normals.get(i).map_or(DVec3::ZERO, |n| n.as_dvec3());
        if n.is_finite() {
            let sum = &mut sums[w as usize];
            sum.0 += n;
            sum.1 += n.length();
        }
        id.push(w);
    }
    let displacement = id
        .iter()
        .enumerate()
        .map(|(v, &w)| {
            let (sum, total) = sums[w as usize];
            // The smooth normal, worked out again for each vertex of the position: it is the
            // same to the bit, and one welded position has few vertices.
            (sum.length() > CANCELLED * total)
                .then(|| sum.normalize().as_vec3())
                .filter(|n| n.is_finite())
                .unwrap_or_else(|| mesh.normals.get(v).copied().unwrap_or(Vec3::ZERO))
        })
        .collect();
    Ends { id, displacement }
}

/// A quad by the mesh vertices at its ends and the triangles on its left and right.
struct Quad {
    ends: [u32; 2],
    left: u32,
    /// [`NONE`] on a boundary edge.
    right: u32,
}

/// A slot of [`OpenQuads`]: the unmatched quads of one edge, oldest first.
#[derive(Clone, Copy)]
struct Open {
    /// The half-edge (a, b) on welded ids that opened the quads, as `a << 32 | b`: all the
    /// unmatched quads of an edge run the same way, since a face crossing the other way
    /// would have matched one.
    half_edge: u64,
    /// The oldest unmatched quad, or [`NONE`] in an empty slot.
    first: u32,
    /// The newest; equal to `first` unless a non-manifold edge has several.
    last: u32,
}

/// The half-edge `a << 32 | b` the other way round.
fn reverse(half_edge: u64) -> u64 {
    half_edge.rotate_left(32)
}

/// What [`OpenQuads::visit`] did with a half-edge.
enum Visit {
    /// It matched this quad, opened by the reverse half-edge.
    Matched(u32),
    /// No quad of the reverse half-edge was open: it opened the quad it was given.
    Opened,
}

/// The quads still unmatched, by their edge; first in, first out where a non-manifold edge has
/// several.
///
/// An open-addressing table with linear probing, keyed by the undirected edge so that one probe
/// finds either the quads to match or the slot for a new one. It holds only the unmatched
/// quads, which for a mesh whose triangles come in any spatially coherent order are few (the
/// border of the part built so far): it stays small and in cache however large the mesh.
struct OpenQuads {
    slots: Vec<Open>,
    shift: u32,
    len: usize,
    /// The quad after each one in the chain of its edge, for the rare edge that has several
    /// unmatched quads.
    later: HashMap<u32, u32>,
}

impl OpenQuads {
    const EMPTY: Open = Open {
        half_edge: 0,
        first: NONE,
        last: NONE,
    };

    fn new() -> Self {
        let (slots, shift) = table_size(1024);
        OpenQuads {
            slots: vec![Self::EMPTY; slots],
            shift,
            len: 0,
            later: HashMap::new(),
        }
    }

    /// The slot where the edge of `half_edge` is looked for first: the same both ways round.
    fn home(&self, half_edge: u64) -> usize {
        (spread(half_edge.min(reverse(half_edge))) >> self.shift) as usize
    }

    /// Matches `half_edge` with the oldest open quad of its reverse, or else opens quad `q`
    /// for it.
    fn visit(&mut self, half_edge: u64, q: u32) -> Visit {
        let mask = self.slots.len() - 1;
        let mut slot = self.home(half_edge);
        let reversed = reverse(half_edge);
        loop {
            let s = &mut self.slots[slot];
            if s.first == NONE {
                *s = Open {
                    half_edge,
                    first: q,
                    last: q,
                };
                self.len += 1;
                if 4 * self.len > self.slots.len() {
                    self.grow();
                }
                return Visit::Opened;
            }
            if s.half_edge == reversed {
                let first = s.first;
                if first == s.last {
                    self.remove(slot);
                } else {
                    s.first = self
                        .later
                        .remove(&first)
                        .expect("a chain links to its last");
                }
                return Visit::Matched(first);
            }
            if s.half_edge == half_edge {
                // A second face crossing the edge the same way (non-manifold edge or
                // inconsistent winding): its quad waits behind the others.
                self.later.insert(s.last, q);
                s.last = q;
                return Visit::Opened;
            }
            slot = (slot + 1) & mask;
        }
    }

    /// Empties `slot`, moving later entries of its probe run back so that every entry stays
    /// reachable from its home slot without crossing an empty one (no tombstones).
    fn remove(&mut self, mut slot: usize) {
        let mask = self.slots.len() - 1;
        let mut next = slot;
        loop {
            next = (next + 1) & mask;
            let s = self.slots[next];
            if s.first == NONE {
                break;
            }
            let home = self.home(s.half_edge);
            // The entry may move to `slot` unless its home lies cyclically in (slot, next].
            if (next.wrapping_sub(home) & mask) >= (next.wrapping_sub(slot) & mask) {
                self.slots[slot] = s;
                slot = next;
            }
        }
        self.slots[slot] = Self::EMPTY;
        self.len -= 1;
    }

    fn grow(&mut self) {
        let (slots, shift) = table_size(self.slots.len());
        let old = std::mem::replace(&mut self.slots, vec![Self::EMPTY; slots]);
        self.shift = shift;
        let mask = slots - 1;
        for s in old.into_iter().filter(|s| s.first != NONE) {
            let mut slot = self.home(s.half_edge);
            while self.slots[slot].first != NONE {
                slot = (slot + 1) & mask;
            }
            self.slots[slot] = s;
        }
    }
}

impl EdgeMesh {
    /// Builds the edge quads of `mesh` by the rules of the module documentation.
    ///
    /// Never panics: indices out of range make a triangle count as degenerate and missing
    /// normals count as zero. Run [`Mesh::validate`] first to reject such meshes instead.
    pub fn build(mesh: &Mesh) -> EdgeMesh {
        let ends = weld(mesh);
        // Every face normal first, in a loop of its own: the square roots and divisions of
        // neighbouring triangles then overlap instead of waiting on one another.
        let mut faces: Vec<Option<Vec3>> = with_large_pages(mesh.triangles.len());
        faces.extend(
            (0..mesh.triangles.len())
                .map(|t| mesh.corners(t).and_then(|[a, b, c]| face_normal(a, b, c))),
        );
        let quads = pair(mesh, &ends, &faces);
        // The face normal of a quad's side; quads come only from faces that have one.
        let normal = |t: u32| faces[t as usize].unwrap_or_default();

        // Then the output, written once, in order, into vectors of the exact size.
        let mut vertices = with_large_pages(4 * quads.len());
        let mut boundary_edges = 0;
        for q in &quads {
            let left = normal(q.left);
            let right = if q.right == NONE {
                boundary_edges += 1;
                -left
            } else {
                normal(q.right)
            };
            let (left_normal, right_normal) = (left.to_array(), right.to_array());
            let vertex = |v: u32, normal: [f32; 3]| EdgeVertex {
                position: mesh.positions[v as usize].to_array(),
                normal,
                left_normal,
                right_normal,
            };
            let [a, b] = q
                .ends
                .map(|v| (v, ends.displacement[v as usize].to_array()));
            vertices.extend_from_slice(&[
                vertex(a.0, [0.0; 3]),
                vertex(a.0, a.1),
                vertex(b.0, [0.0; 3]),
                vertex(b.0, b.1),
            ]);
        }
        // (k0, k2, k3) and (k0, k3, k1) for each quad; a mapped range is written in place.
        let mut triangles = with_large_pages(2 * quads.len());
        triangles.extend((0..2 * quads.len() as u32).map(|k| {
            let (k0, odd) = (4 * (k / 2), k % 2);
            [k0, k0 + 2 + odd, k0 + 3 - 2 * odd]
        }));
        EdgeMesh {
            vertices,
            triangles,
            boundary_edges,
            degenerate_triangles: faces.iter().filter(|f| f.is_none()).count(),
        }
    }

    /// The number of edges (and of quads).
    pub fn edge_count(&self) -> usize {
        self.vertices.len() / 4
    }
}

/// An empty vector with room for `len` items, whose memory the kernel is asked to back with
/// large (2 MiB) pages where it can: writing hundreds of megabytes of fresh output then takes
/// one page fault for every 2 MiB instead of every 4 KiB. Only a hint; the contents and the
/// vector's behaviour are the same either way.
fn with_large_pages<T>(len: usize) -> Vec<T> {
    let v: Vec<T> = Vec::with_capacity(len);
    #[cfg(target_os = "linux")]
    {
        const PAGE: usize = 4096;
        let start = (v.as_ptr() as usize).next_multiple_of(PAGE);
        let end = (v.as_ptr() as usize + len * std::mem::size_of::<T>()) / PAGE * PAGE;
        if end >= start + (2 << 20) {
            // SAFETY: [start, end) is page-aligned and inside the vector's own allocation,
            // which nothing else uses; MADV_HUGEPAGE changes how the kernel backs those pages,
            // never their contents, and its failure (an old kernel) changes nothing.
            unsafe {
                libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
            }
        }
    }
    v
}

/// The quads of rules 2 to 4, in the order they are created, each with the faces on its sides.
fn pair(mesh: &Mesh, ends: &Ends, faces: &[Option<Vec3>]) -> Vec<Quad> {
    // At most three quads a triangle; capacity never written costs no memory.
    let mut quads: Vec<Quad> = with_large_pages(3 * mesh.triangles.len());
    let mut open = OpenQuads::new();
    for (t, (tri, face)) in mesh.triangles.iter().zip(faces).enumerate() {
        if face.is_none() {
            continue;
        }
        let w = tri.map(|v| u64::from(ends.id[v as usize]));
        for (i, j) in [(0, 1), (1, 2), (2, 0)] {
            match open.visit(w[i] << 32 | w[j], quads.len() as u32) {
                Visit::Matched(q) => quads[q as usize].right = t as u32,
                Visit::Opened => quads.push(Quad {
                    ends: [tri[i], tri[j]],
                    left: t as u32,
                    right: NONE,
                }),
            }
        }
    }
    quads
}

#[cfg(test)]
mod tests {
    use proptest::collection::vec;
    use proptest::prelude::*;
    use proptest::sample::Index;

    use super::*;

    fn mesh(positions: &[Vec3], triangles: &[[u32; 3]]) -> Mesh {
        let mut mesh = Mesh {
            uvs: Vec::new(),
            positions: positions.to_vec(),
            normals: Vec::new(),
            triangles: triangles.to_vec(),
        };
        mesh.compute_normals();
        mesh
    }

    const SQUARE: [Vec3; 4] = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];

    fn tetrahedron() -> Mesh {
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        mesh(&p, &[[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    }

    /// A unit cube with one vertex per corner, or (split) four per face, as an OBJ loader
    /// splitting vertices at normal seams gives.
    fn cube(split: bool) -> Mesh {
        let corner = |i: u32| Vec3::new((i & 1) as f32, (i >> 1 & 1) as f32, (i >> 2) as f32);
        const QUADS: [u32; 24] = [
            0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5,
        ];
        let (positions, ids): (Vec<Vec3>, Vec<u32>) = if split {
            (
                QUADS.iter().map(|&i| corner(i)).collect(),
                (0..24).collect(),
            )
        } else {
            ((0..8).map(corner).collect(), QUADS.to_vec())
        };
        let triangles = ids
            .chunks_exact(4)
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]);
        let mut m = Mesh {
            uvs: Vec::new(),
            positions,
            normals: Vec::new(),
            triangles: triangles.collect(),
        };
        m.compute_normals();
        m
    }

    #[test]
    fn vertex_layout_matches_the_shader() {
        assert_eq!(std::mem::size_of::<EdgeVertex>(), 48);
        assert_eq!(std::mem::offset_of!(EdgeVertex, position), 0);
        assert_eq!(std::mem::offset_of!(EdgeVertex, normal), 12);
        assert_eq!(std::mem::offset_of!(EdgeVertex, left_normal), 24);
        assert_eq!(std::mem::offset_of!(EdgeVertex, right_normal), 36);
    }

    #[test]
    fn one_quad_is_laid_out_as_specified() {
        let mut m = mesh(&SQUARE, &[[0, 1, 2]]);
        m.normals[1] = Vec3::X;
        let e = EdgeMesh::build(&m);
        assert_eq!((e.edge_count(), e.boundary_edges), (3, 3));
        let (z, left) = ([0.0; 3], [0.0, 0.0, 1.0]);
        let v = |position, normal| EdgeVertex {
            position,
            normal,
            left_normal: left,
            right_normal: [0.0, 0.0, -1.0],
        };
        let [p0, p1] = [SQUARE[0].to_array(), SQUARE[1].to_array()];
        let first = [v(p0, z), v(p0, left), v(p1, z), v(p1, [1.0, 0.0, 0.0])];
        assert_eq!(e.vertices[..4], first);
        assert_eq!((e.vertices[4].position, e.vertices[10].position), (p1, p0));
        assert_eq!(e.triangles[..2], [[0, 2, 3], [0, 3, 1]]);
        assert_eq!(e.triangles[4..], [[8, 10, 11], [8, 11, 9]]);

        // A face behind the edge (1, 0) sets the right normal of the first quad only.
        let below = Vec3::new(0.5, 0.0, -1.0);
        let mut m2 = mesh(&[SQUARE[0], SQUARE[1], SQUARE[2], below], &[[0, 1, 2]]);
        m2.triangles.push([1, 0, 3]);
        let e2 = EdgeMesh::build(&m2);
        assert_eq!((e2.edge_count(), e2.boundary_edges), (5, 4));
        for v in &e2.vertices[..4] {
            assert_eq!(v.left_normal, left);
            assert_eq!(v.right_normal, [0.0, -1.0, 0.0]);
        }
        for v in &e2.vertices[4..] {
            assert_eq!(v.right_normal, (-Vec3::from(v.left_normal)).to_array());
        }
    }

    #[test]
    fn square_has_four_boundary_edges() {
        let e = EdgeMesh::build(&mesh(&SQUARE, &[[0, 1, 2], [0, 2, 3]]));
        assert_eq!(
            (e.edge_count(), e.boundary_edges, e.degenerate_triangles),
            (5, 4, 0)
        );
        assert_eq!((e.vertices.len(), e.triangles.len()), (20, 10));
    }

    #[test]
    fn tetrahedron_is_closed() {
        let e = EdgeMesh::build(&tetrahedron());
        assert_eq!((e.edge_count(), e.boundary_edges), (6, 0));
        for v in &e.vertices {
            let dot = Vec3::from(v.left_normal).dot(Vec3::from(v.right_normal));
            assert!(dot.abs() < 0.99, "a closed mesh has no right = -left");
        }
    }

    #[test]
    fn seams_are_welded() {
        let (shared, split) = (cube(false), cube(true));
        assert_eq!(split.positions.len(), 24);
        let (a, b) = (EdgeMesh::build(&shared), EdgeMesh::build(&split));
        assert_eq!((a.edge_count(), a.boundary_edges), (18, 0));
        assert_eq!((b.edge_count(), b.boundary_edges), (18, 0));
        // Corner (1, 1, 1): the split normals +X, +Y, +Z sum to the diagonal.
        let diagonal = Vec3::ONE.normalize();
        let v = b
            .vertices
            .iter()
            .find(|v| v.position == [1.0; 3] && v.normal != [0.0; 3]);
        assert!((Vec3::from(v.unwrap().normal) - diagonal).length() < 1e-6);
        // Both zeros weld together.
        let mut m = shared.clone();
        m.positions.push(Vec3::new(-0.0, 0.0, -0.0));
        m.normals.push(Vec3::Z);
        m.triangles[0][0] = 8;
        let c = EdgeMesh::build(&m);
        assert_eq!((c.edge_count(), c.boundary_edges), (18, 0));
    }

    #[test]
    fn cancelled_smooth_normal_falls_back_to_the_corner() {
        let mut m = mesh(&SQUARE, &[[0, 1, 2]]);
        m.positions.push(m.positions[0]);
        m.normals.push(-m.normals[0]);
        let e = EdgeMesh::build(&m);
        assert_eq!(e.vertices[1].normal, m.normals[0].to_array());
    }

    #[test]
    fn non_manifold_edges_pair_in_order() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        // Faces on the edge 0-1 cross it as (0,1), (1,0), (1,0), (0,1).
        let tris = [[0, 1, 2], [1, 0, 3], [1, 0, 4], [0, 1, 5]];
        let e = EdgeMesh::build(&mesh(&p, &tris[..3]));
        // 3 quads from the first face, 2 new from the second, 3 from the third.
        assert_eq!((e.edge_count(), e.boundary_edges), (8, 7));
        let third = Vec3::from(e.vertices[4 * 5].left_normal);
        assert!((third - Vec3::new(0.0, -1.0, 0.0)).length() > 0.5);
        assert_eq!(e.vertices[4 * 5].right_normal, (-third).to_array());
        // The fourth face matches the quad the third face left open.
        let e = EdgeMesh::build(&mesh(&p, &tris));
        assert_eq!((e.edge_count(), e.boundary_edges), (10, 8));
        assert_ne!(e.vertices[4 * 5].right_normal, (-third).to_array());
    }

    #[test]
    fn inconsistent_winding_leaves_two_open_quads() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y, -Vec3::Y];
        let e = EdgeMesh::build(&mesh(&p, &[[0, 1, 2], [0, 1, 3]]));
        assert_eq!((e.edge_count(), e.boundary_edges), (6, 6));
    }

    #[test]
    fn degenerate_triangles_are_skipped() {
        let mut m = mesh(&SQUARE, &[[0, 1, 2], [0, 2, 3]]);
        m.positions.push(Vec3::new(2.0, 0.0, 0.0));
        m.normals.push(Vec3::Z);
        m.triangles.extend([[0, 1, 4], [1, 1, 2], [0, 1, 99]]);
        let e = EdgeMesh::build(&m);
        assert_eq!(e.degenerate_triangles, 3);
        assert_eq!((e.edge_count(), e.boundary_edges), (5, 4));
    }

    #[test]
    fn output_is_deterministic() {
        let m = cube(true);
        assert_eq!(EdgeMesh::build(&m), EdgeMesh::build(&m));
    }

    /// The output as raw bits, so that −0.0 and 0.0 (or two NaNs) count as different.
    fn bits(e: &EdgeMesh) -> (&[u32], &[[u32; 3]], usize, usize) {
        (
            bytemuck::cast_slice(&e.vertices),
            &e.triangles,
            e.boundary_edges,
            e.degenerate_triangles,
        )
    }

    fn assert_same_as_simple(m: &Mesh) {
        let (fast, simple) = (EdgeMesh::build(m), simple::build(m));
        assert!(bits(&fast) == bits(&simple), "{m:?}");
    }

    #[test]
    fn fixed_meshes_match_the_simple_build() {
        let mut meshes = vec![tetrahedron(), cube(false), cube(true)];
        meshes.push(mesh(&SQUARE, &[[0, 1, 2], [0, 2, 3], [0, 1, 9], [1, 1, 2]]));
        // One triangle forty times: forty quads open on each of its half-edges, and its flip
        // forty times then matches them oldest first.
        let mut fan = mesh(&SQUARE, &[[0, 1, 2]; 40]);
        fan.triangles.extend([[0, 2, 1]; 41]);
        meshes.push(fan);
        for m in &meshes {
            assert_same_as_simple(m);
        }
    }

    /// A mesh large enough that the build's quads (3.8 MB), vertices (23 MB) and triangles
    /// (2.9 MB) ask for 2 MiB pages ([`with_large_pages`]; 80,000 triangles; the weld table,
    /// the normal sums and the face normals stay below 2 MiB): bit for bit the simple build's
    /// output.
    #[test]
    fn large_meshes_match_the_simple_build() {
        let n = 200u32;
        let positions: Vec<Vec3> = (0..=n)
            .flat_map(|j| {
                (0..=n).map(move |i| {
                    Vec3::new(i as f32, j as f32, ((i * 7 + j * 3) % 5) as f32 * 0.25)
                })
            })
            .collect();
        let at = |i: u32, j: u32| j * (n + 1) + i;
        let triangles: Vec<[u32; 3]> = (0..n)
            .flat_map(|j| {
                (0..n).flat_map(move |i| {
                    [
                        [at(i, j), at(i + 1, j), at(i + 1, j + 1)],
                        [at(i, j), at(i + 1, j + 1), at(i, j + 1)],
                    ]
                })
            })
            .collect();
        let m = mesh(&positions, &triangles);
        let (fast, simple) = (EdgeMesh::build(&m), simple::build(&m));
        assert!(
            std::mem::size_of_val(&fast.vertices[..]) > 4 << 20,
            "large enough"
        );
        assert!(bits(&fast) == bits(&simple), "a 200 × 200 grid");
    }

    /// A coordinate from a handful of values, so that positions repeat (and weld), triangles
    /// are often degenerate, and both zeros, NaN and infinity appear.
    fn coordinate() -> impl Strategy<Value = f32> + Clone {
        prop_oneof![
            4 => Just(0.0),
            2 => Just(-0.0),
            4 => Just(1.0),
            2 => Just(-1.0),
            1 => Just(0.5),
            1 => Just(f32::NAN),
            1 => Just(f32::INFINITY),
            2 => -2.0f32..2.0,
        ]
    }

    fn vec3(c: impl Strategy<Value = f32> + Clone) -> impl Strategy<Value = Vec3> {
        (c.clone(), c.clone(), c).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    /// A normal: mostly an arbitrary vector (sums of opposite ones cancel), at times zero, NaN,
    /// or a signed zero in a component.
    fn normal() -> impl Strategy<Value = Vec3> {
        prop_oneof![
            6 => vec3(-1.0f32..1.0),
            2 => vec3(coordinate()),
            1 => Just(Vec3::ZERO),
            1 => Just(Vec3::NAN),
        ]
    }

    /// A small mesh built to hit every rule: few positions (edges repeat, in both directions,
    /// often three or more times), repeated positions (welding), indices out of range, repeated
    /// indices, fewer or more normals than positions, and copies of earlier triangles, as they
    /// are or flipped.
    fn small_mesh() -> impl Strategy<Value = Mesh> {
        (1usize..10)
            .prop_flat_map(|n| {
                (
                    vec(vec3(coordinate()), n),
                    vec(normal(), 0..=n + 1),
                    vec(proptest::array::uniform3(0..n as u32 + 2), 0..40),
                    vec((any::<Index>(), any::<bool>()), 0..20),
                )
            })
            .prop_map(|(positions, normals, mut triangles, copies)| {
                if !triangles.is_empty() {
                    for (i, flip) in copies {
                        let [a, b, c] = *i.get(&triangles);
                        triangles.push(if flip { [a, c, b] } else { [a, b, c] });
                    }
                }
                Mesh {
                    uvs: Vec::new(),
                    positions,
                    normals,
                    triangles,
                }
            })
    }

    /// A w × h grid of quads in z = 0 whose triangles come in a random order, some flipped, some
    /// given their own copies of their corners (seams to weld), some corners with −0.0: large
    /// enough that many quads are open at once.
    fn shuffled_grid() -> impl Strategy<Value = Mesh> {
        (1u32..40, 1u32..40)
            .prop_flat_map(|(w, h)| {
                let cells = (2 * w * h) as usize;
                (
                    Just((w, h)),
                    Just((0..cells).collect::<Vec<_>>()).prop_shuffle(),
                    vec((any::<bool>(), 0u8..4), cells),
                )
            })
            .prop_map(|((w, h), order, looks)| {
                let id = |x: u32, y: u32| y * (w + 1) + x;
                let mut positions: Vec<Vec3> = (0..=h)
                    .flat_map(|y| (0..=w).map(move |x| Vec3::new(x as f32, y as f32, 0.0)))
                    .collect();
                let mut triangles = Vec::new();
                for (t, (flip, look)) in order.into_iter().zip(looks) {
                    let (x, y) = ((t as u32 / 2) % w, (t as u32 / 2) / w);
                    let mut tri = if t % 2 == 0 {
                        [id(x, y), id(x + 1, y), id(x + 1, y + 1)]
                    } else {
                        [id(x, y), id(x + 1, y + 1), id(x, y + 1)]
                    };
                    if flip {
                        tri.swap(1, 2);
                    }
                    if look == 0 {
                        // A seam: this face's own copies of its corners, one as −0.0.
                        for v in &mut tri {
                            positions.push(positions[*v as usize] * Vec3::new(1.0, 1.0, -1.0));
                            *v = positions.len() as u32 - 1;
                        }
                    }
                    triangles.push(tri);
                }
                let mut m = Mesh {
                    uvs: Vec::new(),
                    positions,
                    normals: Vec::new(),
                    triangles,
                };
                m.compute_normals();
                m
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        #[test]
        fn small_meshes_match_the_simple_build(m in small_mesh()) {
            let (fast, simple) = (EdgeMesh::build(&m), simple::build(&m));
            prop_assert!(bits(&fast) == bits(&simple));
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        #[test]
        fn shuffled_grids_match_the_simple_build(m in shuffled_grid()) {
            let (fast, simple) = (EdgeMesh::build(&m), simple::build(&m));
            prop_assert!(bits(&fast) == bits(&simple));
        }
    }
}
