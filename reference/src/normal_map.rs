//! Normal mapping's vertex shader (`normal.vert`, Fall 2022 on): the TBN matrix that takes
//! world-space vectors to tangent space, built from the world tangent and normal, and the
//! position, eye and lights taken through it. Its bounds are [`crate::normal_map_bounds`],
//! function by function.
//!
//! The normal goes to world space by the normal matrix and is normalised; the tangent by the
//! model matrix (a direction along the surface), or, as the tutorial the course points to
//! (learnopengl.com's "Normal Mapping") writes it, by the normal matrix: the course accepts
//! both ([`TangentBy`]). The tangent is then made orthogonal to the normal (Gram-Schmidt, as
//! the course's README asks: the app's tangents, averaged per vertex, are not), and the
//! bitangent is N × T. The TBN matrix's rows are T, B and N: the transpose of mat3(T, B, N),
//! which is its inverse.

use glam::{Mat4, Vec3, Vec4};

/// One vertex as `normal.vert` reads it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentVertex {
    /// The position attribute, object space.
    pub position: [f32; 3],
    /// The normal attribute, object space, not necessarily unit.
    pub normal: [f32; 3],
    /// The tangent attribute, object space, not necessarily unit or orthogonal to the normal.
    pub tangent: [f32; 3],
    /// `modelMatrix`, column-major.
    pub model: [[f32; 4]; 4],
    /// `normalMatrix`: the model matrix's inverse transpose, column-major.
    pub normal_matrix: [[f32; 4]; 4],
}

/// How the world tangent is taken from the tangent attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TangentBy {
    /// By the model matrix, as a direction along the surface.
    Model,
    /// By the normal matrix, as learnopengl.com writes it.
    NormalMatrix,
}

/// Both, the model matrix first.
pub const TANGENT_BY: [TangentBy; 2] = [TangentBy::Model, TangentBy::NormalMatrix];

fn m(a: &[[f32; 4]; 4]) -> Mat4 {
    Mat4::from_cols_array_2d(a)
}

/// The world position, (model · (p, 1)).xyz.
pub fn world_position(v: &TangentVertex) -> Vec3 {
    (m(&v.model) * Vec3::from(v.position).extend(1.0)).truncate()
}

/// The unit world normal, normalize((normalMatrix · (n, 0)).xyz).
pub fn world_normal(v: &TangentVertex) -> Vec3 {
    (m(&v.normal_matrix) * Vec3::from(v.normal).extend(0.0))
        .truncate()
        .normalize()
}

/// The unit world tangent, taken as `by` says.
pub fn world_tangent(v: &TangentVertex, by: TangentBy) -> Vec3 {
    let matrix = match by {
        TangentBy::Model => &v.model,
        TangentBy::NormalMatrix => &v.normal_matrix,
    };
    (m(matrix) * Vec3::from(v.tangent).extend(0.0))
        .truncate()
        .normalize()
}

/// Gram-Schmidt: the tangent `t` made orthogonal to the unit normal `n`, normalised.
pub fn gram_schmidt(t: Vec3, n: Vec3) -> Vec3 {
    (t - t.dot(n) * n).normalize()
}

/// The TBN matrix's rows: the orthogonal tangent, the bitangent N × T, and the normal.
pub fn tbn(v: &TangentVertex, by: TangentBy) -> [Vec3; 3] {
    let n = world_normal(v);
    let t = gram_schmidt(world_tangent(v, by), n);
    [t, n.cross(t), n]
}

/// A world-space vector (or point) in tangent space: the TBN matrix's rows dotted with it.
pub fn to_tangent(rows: &[Vec3; 3], x: Vec3) -> Vec3 {
    Vec3::new(rows[0].dot(x), rows[1].dot(x), rows[2].dot(x))
}

/// The clip position: projection · view · (world position, 1).
pub fn clip_position(v: &TangentVertex, view: &[[f32; 4]; 4], projection: &[[f32; 4]; 4]) -> Vec4 {
    m(projection) * m(view) * world_position(v).extend(1.0)
}

/// The normal a normal map's texel `t` gives in tangent space: 2t − 1, from [0, 1] to
/// [−1, 1]; with no map, (0, 0, 1).
pub fn mapped_normal(texel: Option<[f32; 3]>) -> Vec3 {
    match texel {
        Some(t) => Vec3::from(t) * 2.0 - 1.0,
        None => Vec3::Z,
    }
}

/// GopherGfx's `Vector3.normalize`: a vector with |v|² < 10⁻⁸ is left as it is.
fn normalize_or_keep(v: Vec3) -> Vec3 {
    if v.length_squared() < 1e-8 {
        v
    } else {
        v.normalize()
    }
}

/// The tangent attribute of each vertex of `mesh` as the course's app computes it
/// (`NormalMapMaterial.ts`, `updateTangentBuffers`): for each triangle, with edges E₁, E₂ and
/// texture-coordinate differences (ΔU₁, ΔV₁), (ΔU₂, ΔV₂), learnopengl.com's
/// T = f·(ΔV₂·E₁ − ΔV₁·E₂), f = 1/(ΔU₁·ΔV₂ − ΔU₂·ΔV₁), normalised; each triangle's T added to
/// its three vertices, and each vertex's sum normalised. There is no Gram-Schmidt here: the
/// course asks `normal.vert` to do it. A triangle whose texture coordinates have no area gives
/// the app infinities and NaN; here it adds nothing. `None` where the mesh has no texture
/// coordinates.
pub fn mesh_tangents(mesh: &crate::mesh::Mesh) -> Option<Vec<Vec3>> {
    if mesh.uvs.len() != mesh.positions.len() || mesh.uvs.is_empty() {
        return None;
    }
    let mut sums = vec![Vec3::ZERO; mesh.positions.len()];
    for tri in &mesh.triangles {
        let [a, b, c] = tri.map(|i| i as usize);
        let (e1, e2) = (
            mesh.positions[b] - mesh.positions[a],
            mesh.positions[c] - mesh.positions[a],
        );
        let (d1, d2) = (mesh.uvs[b] - mesh.uvs[a], mesh.uvs[c] - mesh.uvs[a]);
        let det = d1.x * d2.y - d2.x * d1.y;
        if det == 0.0 || !det.is_finite() {
            continue;
        }
        let t = normalize_or_keep((1.0 / det) * (d2.y * e1 - d1.y * e2));
        for v in [a, b, c] {
            sums[v] += t;
        }
    }
    Some(sums.into_iter().map(normalize_or_keep).collect())
}

#[cfg(test)]
mod tangent_tests {
    use super::*;
    use crate::mesh::Mesh;
    use glam::Vec2;

    /// A square in the xy plane, u along x and v along y: every tangent is +x.
    #[test]
    fn a_square_mapped_along_x_has_tangents_along_x() {
        let mesh = Mesh {
            positions: vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
            ],
            normals: vec![Vec3::Z; 4],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
            uvs: vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y],
        };
        let t = mesh_tangents(&mesh).expect("texture coordinates");
        assert!(t.iter().all(|t| (*t - Vec3::X).length() < 1e-6), "{t:?}");
    }

    /// u along y turns the tangent with it; a triangle without texture area adds nothing, and
    /// a vertex only it touches keeps a zero sum (GopherGfx leaves such a vector as it is).
    #[test]
    fn the_tangent_follows_u_and_skips_triangles_without_area() {
        let mesh = Mesh {
            positions: vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(0.0, 2.0, 0.0),
                Vec3::new(-1.0, 0.0, 0.0),
                Vec3::new(5.0, 5.0, 0.0),
            ],
            normals: vec![Vec3::Z; 4],
            triangles: vec![[0, 1, 2], [0, 1, 3]],
            uvs: vec![Vec2::ZERO, Vec2::X, Vec2::Y, Vec2::X * 0.5],
        };
        let t = mesh_tangents(&mesh).expect("texture coordinates");
        // The first triangle: T = +y. The second's coordinates are collinear: no area.
        assert!((t[0] - Vec3::Y).length() < 1e-6, "{t:?}");
        assert_eq!(t[3], Vec3::ZERO);
        assert_eq!(mapped_normal(None), Vec3::Z);
        assert_eq!(
            mapped_normal(Some([0.5, 0.5, 1.0])),
            Vec3::new(0.0, 0.0, 1.0)
        );
        assert!(mesh_tangents(&Mesh::default()).is_none());
    }
}
