//! Indexed triangle meshes: the input of every pipeline and of the edge-mesh build.

use std::fmt;

use glam::{DVec3, Vec2, Vec3};

/// An indexed triangle mesh with one normal per vertex.
///
/// Triangles are counter-clockwise when seen from outside (the front face of the render
/// pipelines). Vertices may be split at normal seams; [`crate::edge_mesh::EdgeMesh::build`]
/// welds them by position.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions in object space.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, one per position.
    pub normals: Vec<Vec3>,
    /// Vertex indices, three per triangle.
    pub triangles: Vec<[u32; 3]>,
    /// Texture coordinates, one per vertex, or none at all (empty): what a normal map and a
    /// surface texture are read at.
    pub uvs: Vec<Vec2>,
}

/// Below this, `|normalize(b − a) × normalize(c − a)|` (the sine of the angle at `a`) is
/// treated as zero.
///
/// The maths runs in f64 on f32 inputs, so the edge vectors are exact (unless the coordinates
/// differ in magnitude by more than 2^29) and exactly collinear corners leave a sine of about
/// 1e-16 from rounding alone: 1e-12 is far above that noise. A triangle that is collinear only
/// up to f32 rounding (sine near 1e-8) keeps a normal, which is correct for the corners as
/// stored; calling it degenerate would open its three edges as boundaries instead.
const MIN_SINE: f64 = 1e-12;

/// The unit normal of the triangle `(a, b, c)`, counter-clockwise seen from the front.
///
/// The course computed `normalize(b − a) × normalize(c − a)` and used only its direction. We
/// also normalise the cross product, so that error bounds on facing dot products mean the same
/// for thin and fat triangles alike. The arithmetic is done in f64, where the differences of f32
/// inputs are exact.
///
/// Returns `None` for a degenerate triangle: a non-finite corner, a side of length zero, or
/// corners so nearly collinear that the sine of the angle at `a` is at most 1e-12.
#[inline]
pub fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Option<Vec3> {
    let (a, b, c) = (a.as_dvec3(), b.as_dvec3(), c.as_dvec3());
    let u = (b - a).try_normalize()?;
    let v = (c - a).try_normalize()?;
    let w = u.cross(v);
    let sine = w.length();
    if !sine.is_finite() || sine <= MIN_SINE {
        return None;
    }
    Some((w / sine).as_vec3())
}

/// The unit normal and twice the area times the unit normal, or `None` where [`face_normal`] is.
fn unit_and_weighted_normal(a: Vec3, b: Vec3, c: Vec3) -> Option<(Vec3, DVec3)> {
    let unit = face_normal(a, b, c)?;
    let (a, b, c) = (a.as_dvec3(), b.as_dvec3(), c.as_dvec3());
    Some((unit, (b - a).cross(c - a)))
}

impl Mesh {
    /// The positions of triangle `t`'s corners, or `None` if an index is out of range.
    pub fn corners(&self, t: usize) -> Option<[Vec3; 3]> {
        let [i, j, k] = *self.triangles.get(t)?;
        let p = |i: u32| self.positions.get(i as usize).copied();
        Some([p(i)?, p(j)?, p(k)?])
    }

    /// Replaces the normals with the area-weighted average of the adjacent faces' normals.
    ///
    /// Each non-degenerate face adds its unnormalised cross product `(b − a) × (c − a)` to its
    /// three corners, so large faces count more than slivers and the result does not depend on
    /// how a flat region is triangulated. Degenerate faces and faces with out-of-range indices
    /// add nothing.
    ///
    /// Where the sum cancels (two faces back to back on the same vertices) the vertex takes the
    /// normal of its first non-degenerate face; a vertex with no such face gets +Z, an
    /// arbitrary unit vector, because no triangle that is drawn uses it.
    pub fn compute_normals(&mut self) {
        let n = self.positions.len();
        let mut sums = vec![DVec3::ZERO; n];
        let mut first: Vec<Option<Vec3>> = vec![None; n];
        for (t, tri) in self.triangles.iter().enumerate() {
            let Some([a, b, c]) = self.corners(t) else {
                continue;
            };
            let Some((unit, weighted)) = unit_and_weighted_normal(a, b, c) else {
                continue;
            };
            for &i in tri {
                sums[i as usize] += weighted;
                first[i as usize].get_or_insert(unit);
            }
        }
        self.normals = sums
            .iter()
            .zip(&first)
            .map(|(sum, first)| match sum.try_normalize() {
                Some(n) => n.as_vec3(),
                None => first.unwrap_or(Vec3::Z),
            })
            .collect();
    }

    /// Centres the bounding box at the origin and scales uniformly so that its longest axis
    /// spans −0.5 to 0.5, as the course's models were.
    ///
    /// Normals are unchanged (the transform is a uniform scale and a translation). Non-finite
    /// positions are left out of the box; an empty mesh is left alone and a mesh whose box has
    /// zero extent is only moved to the origin.
    pub fn normalize_to_unit_box(&mut self) {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for p in self.positions.iter().filter(|p| p.is_finite()) {
            lo = lo.min(p.as_dvec3());
            hi = hi.max(p.as_dvec3());
        }
        if lo.x > hi.x {
            // Not one finite position: there is no box to fit.
            return;
        }
        // In f64 so that neither the extent of a huge box nor the reciprocal of a tiny one
        // overflows; differences of f32 values are exact here, so the box lands on ±0.5.
        let centre = (lo + hi) * 0.5;
        let extent = (hi - lo).max_element();
        let scale = if extent > 0.0 { 1.0 / extent } else { 1.0 };
        for p in &mut self.positions {
            *p = ((p.as_dvec3() - centre) * scale).as_vec3();
        }
    }

    /// Checks that every index is in range, that there is one normal per position and that all
    /// positions and normals are finite.
    ///
    /// Reports the first problem found, in that order of checks.
    pub fn validate(&self) -> Result<(), MeshError> {
        let vertex_count = self.positions.len();
        for (triangle, tri) in self.triangles.iter().enumerate() {
            if let Some(&index) = tri.iter().find(|&&i| i as usize >= vertex_count) {
                return Err(MeshError::IndexOutOfRange {
                    triangle,
                    index,
                    vertex_count,
                });
            }
        }
        if self.normals.len() != vertex_count {
            return Err(MeshError::NormalCount {
                positions: vertex_count,
                normals: self.normals.len(),
            });
        }
        if !self.uvs.is_empty() && self.uvs.len() != vertex_count {
            return Err(MeshError::UvCount {
                positions: vertex_count,
                uvs: self.uvs.len(),
            });
        }
        if let Some(vertex) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::NonFinitePosition { vertex });
        }
        if let Some(vertex) = self.normals.iter().position(|n| !n.is_finite()) {
            return Err(MeshError::NonFiniteNormal { vertex });
        }
        Ok(())
    }
}

/// Why a [`Mesh`] is unusable, as found by [`Mesh::validate`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MeshError {
    /// A triangle refers to a vertex that does not exist.
    IndexOutOfRange {
        /// The triangle's position in [`Mesh::triangles`].
        triangle: usize,
        /// The offending index.
        index: u32,
        /// How many vertices there are.
        vertex_count: usize,
    },
    /// There is not exactly one normal per position.
    NormalCount {
        /// The number of positions.
        positions: usize,
        /// The number of normals.
        normals: usize,
    },
    /// Texture coordinates are given, but not exactly one per position.
    UvCount {
        /// The number of positions.
        positions: usize,
        /// The number of texture coordinates.
        uvs: usize,
    },
    /// A position has an infinite or NaN coordinate.
    NonFinitePosition {
        /// The vertex index.
        vertex: usize,
    },
    /// A normal has an infinite or NaN component.
    NonFiniteNormal {
        /// The vertex index.
        vertex: usize,
    },
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::IndexOutOfRange {
                triangle,
                index,
                vertex_count,
            } => write!(
                f,
                "triangle {triangle} refers to vertex {index}, but there are only {vertex_count} vertices"
            ),
            Self::NormalCount { positions, normals } => {
                write!(f, "{normals} normals for {positions} positions")
            }
            Self::UvCount { positions, uvs } => {
                write!(f, "{uvs} texture coordinates for {positions} positions")
            }
            Self::NonFinitePosition { vertex } => {
                write!(f, "vertex {vertex} has a non-finite position")
            }
            Self::NonFiniteNormal { vertex } => write!(f, "vertex {vertex} has a non-finite normal"),
        }
    }
}

impl std::error::Error for MeshError {}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_close(a: Vec3, b: Vec3) {
        assert!((a - b).length() < 1e-6, "{a} != {b}");
    }

    #[test]
    fn face_normal_is_unit_and_counter_clockwise() {
        let n = face_normal(
            Vec3::ZERO,
            Vec3::new(3.0, 0.0, 0.0),
            Vec3::new(0.0, 0.01, 0.0),
        );
        assert_eq!(n, Some(Vec3::Z));
        let n = face_normal(
            Vec3::ZERO,
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
        );
        assert_eq!(n, Some(-Vec3::Z));
        let n = face_normal(Vec3::X, Vec3::Y, Vec3::Z).unwrap();
        assert_close(n, Vec3::ONE.normalize());
        assert!((n.length() - 1.0).abs() < 1e-7);
    }

    #[test]
    fn face_normal_rejects_degenerate_triangles() {
        let (a, b) = (Vec3::new(0.1, 0.2, 0.3), Vec3::new(0.7, -0.4, 0.9));
        assert_eq!(face_normal(a, a, b), None);
        assert_eq!(face_normal(a, b, b), None);
        assert_eq!(face_normal(a, b, a), None);
        // Exactly collinear in f32, with `a` at the end and in the middle.
        let (p, d) = (Vec3::new(0.25, -1.5, 3.0), Vec3::new(0.125, 0.5, -0.75));
        assert_eq!(face_normal(p, p + d, p + 3.0 * d), None);
        assert_eq!(face_normal(p, p + d, p - 3.0 * d), None);
        assert_eq!(face_normal(a, b, Vec3::new(f32::NAN, 0.0, 0.0)), None);
        assert_eq!(face_normal(a, b, Vec3::new(f32::INFINITY, 0.0, 0.0)), None);
        // A thin but genuine triangle keeps its normal.
        let thin = face_normal(Vec3::ZERO, Vec3::X, Vec3::new(0.5, 1e-5, 0.0));
        assert_eq!(thin, Some(Vec3::Z));
    }

    /// Two triangles of a unit square in z = 0 and one big triangle folded down from its edge.
    fn folded() -> Mesh {
        Mesh {
            uvs: Vec::new(),
            positions: vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(0.5, -4.0, -4.0),
            ],
            normals: Vec::new(),
            triangles: vec![[0, 1, 2], [0, 2, 3], [1, 0, 4]],
        }
    }

    #[test]
    fn compute_normals_weights_by_area() {
        let mut mesh = folded();
        mesh.compute_normals();
        assert_eq!(mesh.normals.len(), 5);
        assert_close(mesh.normals[2], Vec3::Z);
        assert_close(mesh.normals[4], Vec3::new(0.0, -1.0, 1.0).normalize());
        // Vertex 1: square triangle (area 0.5, +Z) and the fold (area 2.83, (0,-1,1)/√2).
        let expected = (Vec3::Z * 1.0 + Vec3::new(0.0, -4.0, 4.0)).normalize();
        assert_close(mesh.normals[1], expected);
        for n in &mesh.normals {
            assert!((n.length() - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn compute_normals_fallbacks() {
        let mut mesh = Mesh {
            uvs: Vec::new(),
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ONE, Vec3::ONE],
            normals: Vec::new(),
            // Back to back, then a degenerate one, then one out of range.
            triangles: vec![[0, 1, 2], [0, 2, 1], [3, 4, 3], [0, 1, 9]],
        };
        mesh.compute_normals();
        assert_eq!(mesh.normals[0], Vec3::Z);
        assert_eq!(mesh.normals[1], Vec3::Z);
        assert_eq!(mesh.normals[3], Vec3::Z);
        assert!(mesh.validate().is_err());
    }

    #[test]
    fn unit_box_centres_and_scales() {
        let mut mesh = folded();
        mesh.compute_normals();
        let normals = mesh.normals.clone();
        mesh.normalize_to_unit_box();
        assert_eq!(mesh.normals, normals);
        let lo = mesh.positions.iter().fold(Vec3::INFINITY, |m, p| m.min(*p));
        let hi = mesh
            .positions
            .iter()
            .fold(Vec3::NEG_INFINITY, |m, p| m.max(*p));
        assert_eq!(lo.y, -0.5);
        assert_eq!(hi.y, 0.5);
        assert_eq!(lo.z + hi.z, 0.0);
        assert_close(lo, Vec3::new(-0.1, -0.5, -0.4));
        assert_close(hi, Vec3::new(0.1, 0.5, 0.4));
    }

    #[test]
    fn unit_box_handles_empty_flat_and_extreme_meshes() {
        let mut empty = Mesh::default();
        empty.normalize_to_unit_box();
        assert_eq!(empty, Mesh::default());

        let mut point = Mesh {
            positions: vec![Vec3::splat(7.0); 3],
            ..Mesh::default()
        };
        point.normalize_to_unit_box();
        assert!(point.positions.iter().all(|p| *p == Vec3::ZERO));

        let mut huge = Mesh {
            positions: vec![Vec3::splat(-3e38), Vec3::splat(3e38)],
            ..Mesh::default()
        };
        huge.normalize_to_unit_box();
        assert_eq!(huge.positions, vec![Vec3::splat(-0.5), Vec3::splat(0.5)]);

        let mut tiny = Mesh {
            positions: vec![Vec3::ZERO, Vec3::new(1e-45, 0.0, 0.0)],
            ..Mesh::default()
        };
        tiny.normalize_to_unit_box();
        assert_eq!(tiny.positions[1], Vec3::new(0.5, 0.0, 0.0));
    }

    #[test]
    fn validate_reports_each_problem() {
        let mut mesh = folded();
        assert_eq!(
            mesh.validate(),
            Err(MeshError::NormalCount {
                positions: 5,
                normals: 0
            })
        );
        mesh.compute_normals();
        assert_eq!(mesh.validate(), Ok(()));

        let mut bad = mesh.clone();
        bad.triangles.push([0, 1, 5]);
        let err = bad.validate().unwrap_err();
        assert_eq!(
            err,
            MeshError::IndexOutOfRange {
                triangle: 3,
                index: 5,
                vertex_count: 5
            }
        );
        assert!(err.to_string().contains("vertex 5"));

        let mut bad = mesh.clone();
        bad.positions[3].y = f32::NAN;
        assert_eq!(
            bad.validate(),
            Err(MeshError::NonFinitePosition { vertex: 3 })
        );

        let mut bad = mesh;
        bad.normals[2] = Vec3::INFINITY;
        assert_eq!(
            bad.validate(),
            Err(MeshError::NonFiniteNormal { vertex: 2 })
        );
    }
}
