//! The outline of the WebGL2 course from Fall 2022 (`outline.vert`): the mesh drawn again,
//! each vertex inflated in view space. Its bounds are [`crate::inflate_bounds`], function by
//! function.
//!
//! The position and the normal are taken to view space; the normal's z is set to 0 and the
//! rest normalised, which is the direction outward from the vertex across the screen; the
//! position moves by the thickness in that direction, and is projected. The outline shows
//! where the base material left the stencil at 0, outside the model's own pixels.
//!
//! Where the view normal's x and y are both 0 (the normal faces the camera, or away from it),
//! the direction normalises a zero vector, which GLSL ES leaves undefined: most GPUs give NaN,
//! and the triangles of that vertex are not drawn. The reference gives no position there
//! (`None`), and the checks accept whatever a shader writes at such a vertex.

use glam::{Mat4, Vec3, Vec4};

use crate::scene::WorldFrame;

/// One vertex of the inflated outline as `outline.vert` reads it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InflatedVertex {
    /// The position attribute, object space.
    pub position: [f32; 3],
    /// The normal attribute, object space, not necessarily unit.
    pub normal: [f32; 3],
    /// `modelMatrix`, column-major.
    pub model: [[f32; 4]; 4],
    /// `normalMatrix`: the model matrix's inverse transpose, column-major.
    pub normal_matrix: [[f32; 4]; 4],
    /// `viewMatrix`, column-major.
    pub view: [[f32; 4]; 4],
    /// `projectionMatrix`, column-major.
    pub projection: [[f32; 4]; 4],
    /// `thickness`: how far the vertex moves, in view-space units.
    pub thickness: f32,
}

impl InflatedVertex {
    /// A vertex of a mesh with the uniforms of `frame`.
    pub fn new(frame: &WorldFrame, position: [f32; 3], normal: [f32; 3]) -> InflatedVertex {
        InflatedVertex {
            position,
            normal,
            model: frame.model,
            normal_matrix: frame.normal_matrix,
            view: frame.view,
            projection: frame.projection,
            thickness: frame.thickness,
        }
    }
}

/// The view-space position: view · model · (p, 1).
pub fn view_position(v: &InflatedVertex) -> Vec4 {
    let m = |a: &[[f32; 4]; 4]| Mat4::from_cols_array_2d(a);
    m(&v.view) * (m(&v.model) * Vec3::from(v.position).extend(1.0))
}

/// The view-space normal: the world normal, normalize((normalMatrix · (n, 0)).xyz), through
/// the view matrix as a vector (w = 0). Not of unit length where the view matrix scales.
pub fn view_normal(v: &InflatedVertex) -> Vec3 {
    let m = |a: &[[f32; 4]; 4]| Mat4::from_cols_array_2d(a);
    let world = (m(&v.normal_matrix) * Vec3::from(v.normal).extend(0.0))
        .truncate()
        .normalize();
    (m(&v.view) * world.extend(0.0)).truncate()
}

/// The direction of the inflation: the view normal with its z set to 0, normalised. `None`
/// where its x and y are both 0, which GLSL ES leaves undefined.
pub fn inflate_direction(view_normal: Vec3) -> Option<Vec3> {
    let flat = Vec3::new(view_normal.x, view_normal.y, 0.0);
    (flat != Vec3::ZERO).then(|| flat.normalize())
}

/// The clip position `outline.vert` writes: the view position moved by thickness along
/// [`inflate_direction`], projected. `None` where the direction is undefined.
pub fn inflated_clip(v: &InflatedVertex) -> Option<Vec4> {
    let direction = inflate_direction(view_normal(v))?;
    let moved = view_position(v) + (v.thickness * direction).extend(0.0);
    Some(Mat4::from_cols_array_2d(&v.projection) * moved)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn identity() -> [[f32; 4]; 4] {
        Mat4::IDENTITY.to_cols_array_2d()
    }

    #[test]
    fn a_vertex_moves_outward_across_the_screen_by_the_thickness() {
        let v = InflatedVertex {
            position: [1.0, 0.0, -3.0],
            normal: [2.0, 0.0, 2.0],
            model: identity(),
            normal_matrix: identity(),
            view: identity(),
            projection: identity(),
            thickness: 0.25,
        };
        let clip = inflated_clip(&v).expect("a defined direction");
        assert!((clip - Vec4::new(1.25, 0.0, -3.0, 1.0)).length() < 1e-6);
    }

    #[test]
    fn a_normal_that_faces_the_camera_has_no_direction() {
        let v = InflatedVertex {
            position: [0.0, 0.0, -3.0],
            normal: [0.0, 0.0, 1.0],
            model: identity(),
            normal_matrix: identity(),
            view: identity(),
            projection: identity(),
            thickness: 0.25,
        };
        assert_eq!(inflated_clip(&v), None);
    }
}
