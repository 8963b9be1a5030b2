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
