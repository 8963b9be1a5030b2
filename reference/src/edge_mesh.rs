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
//! The output order depends only on the order of the triangles: hash maps serve lookups only.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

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

impl EdgeMesh {
    /// Builds the edge quads of `mesh` by the rules of the module documentation.
    ///
    /// Never panics: indices out of range make a triangle count as degenerate and missing
    /// normals count as zero. Run [`Mesh::validate`] first to reject such meshes instead.
    pub fn build(mesh: &Mesh) -> EdgeMesh {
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
                    let q = out.add_quad(mesh, &welded, [vi, vj], left);
                    open.push((a, b), q);
                }
            }
        }
        out.boundary_edges = out.edge_count() - matched;
        out
    }

    /// The number of edges (and of quads).
    pub fn edge_count(&self) -> usize {
        self.vertices.len() / 4
    }

    /// Appends the quad of the half-edge from mesh vertex `ends[0]` to `ends[1]`; returns its
    /// index.
    fn add_quad(&mut self, mesh: &Mesh, welded: &Welded, ends: [usize; 2], left: Vec3) -> u32 {
        let q = self.edge_count() as u32;
        let k0 = 4 * q;
        for v in ends {
            let own = mesh.normals.get(v).copied().unwrap_or(Vec3::ZERO);
            let smooth = welded.smooth[welded.id[v] as usize].unwrap_or(own);
            for normal in [Vec3::ZERO, smooth] {
                self.vertices.push(EdgeVertex {
                    position: mesh.positions[v].to_array(),
                    normal: normal.to_array(),
                    left_normal: left.to_array(),
                    right_normal: (-left).to_array(),
                });
            }
        }
        let [k1, k2, k3] = [k0 + 1, k0 + 2, k0 + 3];
        self.triangles.push([k0, k2, k3]);
        self.triangles.push([k0, k3, k1]);
        q
    }
}

#[cfg(test)]
mod tests {
    use proptest::collection::vec;
    use proptest::prelude::*;
    use proptest::sample::Index;

    use super::*;

    fn mesh(positions: &[Vec3], triangles: &[[u32; 3]]) -> Mesh {
        let mut mesh = Mesh {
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
