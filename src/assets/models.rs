//! Built-in models, made in code: the project ships no model it did not make itself.
//!
//! Every model is centred, fits the box −0.5..0.5 on its longest axis (as the course's models
//! did), has unit normals and counter-clockwise triangles facing outward, and is closed.

use std::collections::HashMap;
use std::f32::consts::{PI, TAU};

use glam::Vec3;

use crate::reference::mesh::{face_normal, Mesh};

/// The names [`builtin`] knows, in the order a user interface lists them.
pub const BUILTIN_MODELS: &[&str] = &["sphere", "cube", "torus", "blob"];

/// The built-in model called `name`, or `None` if there is none.
///
/// - `sphere`: a UV sphere of 24 slices and 12 stacks with single poles, like the course's
///   sphere.obj (266 vertices, 528 triangles, 792 edges), with analytic normals.
/// - `cube`: a chamfered cube like the course's chamferedCube (24 vertices, 44 triangles).
/// - `torus`: major radius 0.35, minor 0.15, a 48 × 24 grid (1152 vertices, 2304 triangles).
/// - `blob`: a bumpy sphere, an icosahedron subdivided 7 times (163,842 vertices, 327,680
///   triangles), for timing the pipelines on a large mesh.
pub fn builtin(name: &str) -> Option<Mesh> {
    let mut mesh = match name {
        "sphere" => sphere(),
        "cube" => chamfered_cube(),
        "torus" => torus(),
        "blob" => blob(),
        _ => return None,
    };
    mesh.normalize_to_unit_box();
    Some(mesh)
}

/// Index of the vertex in row `i`, column `j` of a grid whose columns wrap around.
fn grid(row_start: u32, columns: u32, i: u32, j: u32) -> u32 {
    row_start + i * columns + j % columns
}

/// Two counter-clockwise triangles of the grid cell whose corners are `a` (u, v), `b` (u + 1,
/// v), `c` (u + 1, v + 1), `d` (u, v + 1), where ∂u × ∂v points outward.
fn cell(a: u32, b: u32, c: u32, d: u32) -> [[u32; 3]; 2] {
    [[a, b, c], [a, c, d]]
}

fn sphere() -> Mesh {
    const SLICES: u32 = 24;
    const STACKS: u32 = 12;
    // θ from the north pole, φ about +y; ∂θ × ∂φ points outward.
    let dir = |theta: f32, phi: f32| {
        Vec3::new(
            theta.sin() * phi.cos(),
            theta.cos(),
            -theta.sin() * phi.sin(),
        )
    };
    let mut normals = vec![Vec3::Y];
    for i in 1..STACKS {
        for j in 0..SLICES {
            let (theta, phi) = (
                PI * i as f32 / STACKS as f32,
                TAU * j as f32 / SLICES as f32,
            );
            normals.push(dir(theta, phi));
        }
    }
    normals.push(-Vec3::Y);
    let south = normals.len() as u32 - 1;
    let ring = |i: u32, j: u32| grid(1, SLICES, i - 1, j);

    let mut triangles = Vec::new();
    for j in 0..SLICES {
        triangles.push([0, ring(1, j), ring(1, j + 1)]);
        for i in 1..STACKS - 1 {
            triangles.extend(cell(
                ring(i, j),
                ring(i + 1, j),
                ring(i + 1, j + 1),
                ring(i, j + 1),
            ));
        }
        triangles.push([ring(STACKS - 1, j), south, ring(STACKS - 1, j + 1)]);
    }
    Mesh {
        uvs: Vec::new(),
        positions: normals.iter().map(|n| 0.5 * *n).collect(),
        normals,
        triangles,
    }
}

fn torus() -> Mesh {
    const MAJOR: f32 = 0.35;
    const MINOR: f32 = 0.15;
    const AROUND: u32 = 48;
    const TUBE: u32 = 24;
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    // u about +y, v about the tube; ∂u × ∂v points outward.
    for i in 0..AROUND {
        let u = TAU * i as f32 / AROUND as f32;
        for j in 0..TUBE {
            let v = TAU * j as f32 / TUBE as f32;
            let n = Vec3::new(v.cos() * u.cos(), v.sin(), -v.cos() * u.sin());
            let core = Vec3::new(u.cos(), 0.0, -u.sin()) * MAJOR;
            positions.push(core + MINOR * n);
            normals.push(n);
        }
    }
    let at = |i: u32, j: u32| (i % AROUND) * TUBE + j % TUBE;
    let mut triangles = Vec::new();
    for i in 0..AROUND {
        for j in 0..TUBE {
            triangles.extend(cell(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)));
        }
    }
    Mesh {
        uvs: Vec::new(),
        positions,
        normals,
        triangles,
    }
}

/// Swaps two corners of every triangle that faces the origin: only for shapes that are
/// star-shaped about the origin, where facing away from it is facing outward.
fn orient_outward(mesh: &mut Mesh) {
    for t in 0..mesh.triangles.len() {
        let Some([a, b, c]) = mesh.corners(t) else {
            continue;
        };
        if face_normal(a, b, c).is_some_and(|n| n.dot(a + b + c) < 0.0) {
            mesh.triangles[t].swap(1, 2);
        }
    }
}

fn chamfered_cube() -> Mesh {
    // The course's chamferedCube had faces at ±0.4 inset to ±0.38: the same proportion.
    const HALF: f32 = 0.5;
    const INSET: f32 = 0.475;
    // Vertex of face `axis` (on the side of signs[axis]) near the corner `signs`.
    let vid = |axis: usize, signs: [bool; 3]| {
        (axis * 8 + signs[0] as usize + 2 * signs[1] as usize + 4 * signs[2] as usize) as u32
    };
    let mut positions = vec![Vec3::ZERO; 24];
    for axis in 0..3 {
        for bits in 0..8 {
            let signs = [bits & 1 != 0, bits & 2 != 0, bits & 4 != 0];
            let coord = |a: usize| {
                let size = if a == axis { HALF } else { INSET };
                if signs[a] {
                    size
                } else {
                    -size
                }
            };
            positions[vid(axis, signs) as usize] = Vec3::new(coord(0), coord(1), coord(2));
        }
    }
    let with = |mut signs: [bool; 3], axis: usize, sign: bool| {
        signs[axis] = sign;
        signs
    };
    let mut triangles = Vec::new();
    for k in 0..3 {
        let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
        for s in [false, true] {
            // The face of axis k on side s, then the bevels between it and the faces of k1.
            let face = [(false, false), (true, false), (true, true), (false, true)]
                .map(|(u, v)| vid(k, with(with(with([false; 3], k, s), k1, u), k2, v)));
            triangles.extend(cell(face[0], face[1], face[2], face[3]));
            for s1 in [false, true] {
                let signs = with(with([false; 3], k, s), k1, s1);
                let [a0, a1, b0, b1] = [(k, false), (k, true), (k1, false), (k1, true)]
                    .map(|(axis, along)| vid(axis, with(signs, k2, along)));
                triangles.extend(cell(a0, a1, b1, b0));
            }
        }
    }
    for bits in 0..8 {
        let signs = [bits & 1 != 0, bits & 2 != 0, bits & 4 != 0];
        triangles.push([vid(0, signs), vid(1, signs), vid(2, signs)]);
    }
    let mut mesh = Mesh {
        uvs: Vec::new(),
        positions,
        normals: Vec::new(),
        triangles,
    };
    orient_outward(&mut mesh);
    mesh.compute_normals();
    mesh
}

fn icosahedron() -> Mesh {
    let g = (1.0 + 5f32.sqrt()) / 2.0;
    let mut positions = Vec::new();
    for a in [-1.0, 1.0] {
        for b in [-g, g] {
            positions.extend([
                Vec3::new(a, b, 0.0),
                Vec3::new(0.0, a, b),
                Vec3::new(b, 0.0, a),
            ]);
        }
    }
    // The faces are the triples of mutually adjacent vertices, at distance 2 from each other.
    let adjacent = |i: usize, j: usize| (positions[i].distance(positions[j]) - 2.0).abs() < 1e-3;
    let mut triangles = Vec::new();
    for i in 0..12 {
        for j in i + 1..12 {
            for k in j + 1..12 {
                if adjacent(i, j) && adjacent(j, k) && adjacent(i, k) {
                    triangles.push([i as u32, j as u32, k as u32]);
                }
            }
        }
    }
    let mut mesh = Mesh {
        uvs: Vec::new(),
        positions: positions.iter().map(|p| p.normalize()).collect(),
        normals: Vec::new(),
        triangles,
    };
    orient_outward(&mut mesh);
    mesh
}

/// Splits every triangle into four, with the new vertices pushed out onto the unit sphere.
fn subdivide(mesh: &Mesh) -> Mesh {
    let mut positions = mesh.positions.clone();
    let mut midpoints: HashMap<u64, u32> = HashMap::with_capacity(mesh.triangles.len() * 3 / 2);
    let mut midpoint = |a: u32, b: u32| {
        let key = ((a.min(b) as u64) << 32) | a.max(b) as u64;
        *midpoints.entry(key).or_insert_with(|| {
            let p = (positions[a as usize] + positions[b as usize]).normalize();
            positions.push(p);
            positions.len() as u32 - 1
        })
    };
    let mut triangles = Vec::with_capacity(mesh.triangles.len() * 4);
    for &[a, b, c] in &mesh.triangles {
        let (ab, bc, ca) = (midpoint(a, b), midpoint(b, c), midpoint(c, a));
        triangles.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
    }
    Mesh {
        uvs: Vec::new(),
        positions,
        normals: Vec::new(),
        triangles,
    }
}

fn blob() -> Mesh {
    let mut mesh = icosahedron();
    for _ in 0..7 {
        mesh = subdivide(&mesh);
    }
    // A radial height field stays star-shaped, so its triangles keep facing outward; the
    // bumps' slope stays under 1 so that they are gentle at the mesh's resolution.
    for p in &mut mesh.positions {
        let d = *p;
        let bumps = 0.06 * (5.0 * d.x + 0.5).sin() * (4.0 * d.y + 1.0).sin()
            + 0.04 * (7.0 * d.z + 2.0).sin()
            + 0.03 * (3.0 * (d.x + d.y + d.z)).sin();
        *p = d * (0.5 + 0.5 * bumps);
    }
    mesh.compute_normals();
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::edge_mesh::EdgeMesh;

    fn check_common(name: &str, vertices: usize, triangles: usize, edges: usize) -> Mesh {
        let mesh = builtin(name).unwrap();
        assert_eq!(mesh.positions.len(), vertices, "{name}");
        assert_eq!(mesh.triangles.len(), triangles, "{name}");
        mesh.validate().unwrap();
        for n in &mesh.normals {
            assert!((n.length() - 1.0).abs() < 1e-5, "{name}: normal {n}");
        }
        let lo = mesh.positions.iter().fold(Vec3::INFINITY, |m, p| m.min(*p));
        let hi = mesh
            .positions
            .iter()
            .fold(Vec3::NEG_INFINITY, |m, p| m.max(*p));
        assert!(((lo + hi) * 0.5).length() < 1e-6, "{name}: centre");
        assert!(
            ((hi - lo).max_element() - 1.0).abs() < 1e-6,
            "{name}: extent"
        );
        let edge_mesh = EdgeMesh::build(&mesh);
        assert_eq!(edge_mesh.degenerate_triangles, 0, "{name}");
        assert_eq!(edge_mesh.boundary_edges, 0, "{name}: not closed");
        assert_eq!(edge_mesh.edge_count(), edges, "{name}");
        mesh
    }

    /// Asserts that every face points away from `inside(centroid)`.
    fn check_outward(mesh: &Mesh, inside: impl Fn(Vec3) -> Vec3) {
        for t in 0..mesh.triangles.len() {
            let [a, b, c] = mesh.corners(t).unwrap();
            let centroid = (a + b + c) / 3.0;
            let n = face_normal(a, b, c).unwrap();
            assert!(n.dot(centroid - inside(centroid)) > 0.0, "triangle {t}");
            // Vertex normals agree with the face they belong to.
            for i in mesh.triangles[t] {
                assert!(mesh.normals[i as usize].dot(n) > 0.0, "triangle {t}");
            }
        }
    }

    #[test]
    fn sphere_matches_the_course_sphere() {
        let mesh = check_common("sphere", 266, 528, 792);
        let edge_mesh = EdgeMesh::build(&mesh);
        assert_eq!(edge_mesh.vertices.len(), 3168);
        assert_eq!(edge_mesh.triangles.len(), 1584);
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            assert!((*p - 0.5 * *n).length() < 1e-6);
        }
        check_outward(&mesh, |_| Vec3::ZERO);
    }

    #[test]
    fn cube_is_chamfered_like_the_course_cube() {
        let mesh = check_common("cube", 24, 44, 66);
        check_outward(&mesh, |_| Vec3::ZERO);
    }

    #[test]
    fn torus_is_a_closed_grid() {
        let mesh = check_common("torus", 48 * 24, 2 * 48 * 24, 3 * 48 * 24);
        let core = |p: Vec3| Vec3::new(p.x, 0.0, p.z).normalize() * 0.35;
        check_outward(&mesh, core);
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            assert!((*p - core(*p) - 0.15 * *n).length() < 1e-5);
        }
    }

    #[test]
    fn blob_is_large_closed_and_outward() {
        let mesh = check_common("blob", 163_842, 327_680, 491_520);
        check_outward(&mesh, |_| Vec3::ZERO);
    }

    #[test]
    fn every_listed_name_is_built_and_no_other() {
        for name in BUILTIN_MODELS {
            assert!(builtin(name).is_some(), "{name}");
        }
        assert!(builtin("teapot").is_none());
        assert!(builtin("Sphere").is_none());
    }
}
