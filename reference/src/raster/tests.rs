//! Unit tests of the reference rasterizer on hand-made triangles.

use glam::{Mat4, Vec3};

use super::*;
use crate::camera::Transforms;
use crate::edge_mesh::EdgeMesh;
use crate::scene::WorldFrame;

/// Model-view, normal matrix and projection all identity: clip = (x, y, z, 1), so NDC is the
/// object-space position itself and every varying is affine on screen.
fn flat() -> Frame {
    flat_with_thickness(0.1)
}

fn flat_with_thickness(thickness: f32) -> Frame {
    Frame::new(
        &Transforms {
            model_view: Mat4::IDENTITY,
            normal_matrix: Mat4::IDENTITY,
            proj: Mat4::IDENTITY,
        },
        thickness,
    )
}

/// Every matrix of the inflated outline the identity, as [`flat`]'s: NDC is the view-space
/// position itself.
fn unmoved(thickness: f32) -> WorldFrame {
    let identity = Mat4::IDENTITY.to_cols_array_2d();
    WorldFrame {
        model: identity,
        normal_matrix: identity,
        view: identity,
        projection: identity,
        thickness,
        _pad: [0.0; 3],
    }
}

fn mesh(triangles: &[[Vec3; 3]]) -> Mesh {
    let positions: Vec<Vec3> = triangles.iter().flatten().copied().collect();
    Mesh {
        uvs: Vec::new(),
        normals: vec![Vec3::Z; positions.len()],
        triangles: (0..triangles.len() as u32)
            .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
            .collect(),
        positions,
    }
}

const VP: Viewport = Viewport {
    width: 32,
    height: 32,
    sub_pixel_bits: 8,
};

fn pixels(r: &Rasterizer) -> Vec<(Pixel, Vec<Candidate>)> {
    r.rasterize()
        .into_iter()
        .flat_map(|b| {
            let bands = b.clone();
            b.pixels
                .into_iter()
                .map(move |p| {
                    let c = bands.candidates_of(&p).to_vec();
                    (p, c)
                })
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The NDC position of pixel (x, y)'s centre on a W × H viewport.
fn ndc(x: u32, y: u32, vp: Viewport) -> (f32, f32) {
    let nx = 2.0 * (x as f32 + 0.5) / vp.width as f32 - 1.0;
    let ny = 1.0 - 2.0 * (y as f32 + 0.5) / vp.height as f32;
    (nx, ny)
}

#[test]
fn a_big_triangle_is_covered_inside_and_its_varyings_hold_the_exact_value() {
    // Counter-clockwise in NDC: a front face.
    let t = [
        Vec3::new(-0.9, -0.9, 0.5),
        Vec3::new(0.9, -0.9, 0.5),
        Vec3::new(-0.9, 0.9, 0.5),
    ];
    let r = Rasterizer::new(&mesh(&[t]), None, &flat(), VP);
    let all = pixels(&r);
    let (mut covered, mut outside, mut ambiguous) = (0, 0, 0);
    for (i, (p, c)) in all.iter().enumerate() {
        let (x, y) = (i as u32 % VP.width, i as u32 / VP.width);
        let (nx, ny) = ndc(x, y, VP);
        // Inside: x > -0.9, y > -0.9, x + y < 0; the pixel centres are 1/16 apart in NDC.
        let inside = nx > -0.9 && ny > -0.9 && nx + ny < 0.0;
        match p.class {
            PixelClass::Covered => {
                covered += 1;
                assert!(inside, "({x}, {y}) covered");
                assert_eq!((p.triangle, c.len()), (Some(0), 1));
                let v = c[0].varyings.expect("defined");
                assert!(v.position_eye[0].contains(nx) && v.position_eye[1].contains(ny));
                assert!(v.position_eye[0].width() < 1e-3, "{:?}", v.position_eye[0]);
                assert!(v.normal_eye[2].contains(1.0) && v.normal_eye[0].contains(0.0));
                assert!(c[0].depth.contains(0.5) && c[0].depth.width() < 1e-5);
                let n = p.nominal.expect("nominal varyings");
                assert!((n.position_eye[0] - nx).abs() < 1e-5);
            }
            PixelClass::NotCovered => {
                outside += 1;
                assert!(!inside, "({x}, {y}) not covered");
                assert_eq!(p.triangle, None);
            }
            PixelClass::Ambiguous => ambiguous += 1,
        }
    }
    // Legs of 28.8 pixels: 415 pixels of area, less the 28 centres exactly on the hypotenuse
    // (x = y), which are ambiguous.
    assert!((360..=420).contains(&covered), "{covered}");
    assert!(outside > 550 && ambiguous <= 30, "{outside} {ambiguous}");
}

#[test]
fn a_shared_edge_is_covered_exactly_once_away_from_ambiguity() {
    // The whole viewport as two triangles sharing the diagonal from window (0, 0) to (32, 32):
    // the centres (i + 0.5, i + 0.5) lie exactly on it.
    let (tl, bl, br, tr) = (
        Vec3::new(-1.0, 1.0, 0.5),
        Vec3::new(-1.0, -1.0, 0.5),
        Vec3::new(1.0, -1.0, 0.5),
        Vec3::new(1.0, 1.0, 0.5),
    );
    let r = Rasterizer::new(&mesh(&[[tl, bl, br], [tl, br, tr]]), None, &flat(), VP);
    assert_eq!(r.surface.len(), 2);
    let all = pixels(&r);
    for y in 0..VP.height {
        for x in 0..VP.width {
            let (qx, qy) = (x as f64 + 0.5, y as f64 + 0.5);
            let owners = r
                .surface
                .iter()
                .filter(|p| p.covers_nominally(qx, qy))
                .count();
            assert_eq!(
                owners, 1,
                "pixel ({x}, {y}) nominally covered {owners} times"
            );
            let (p, c) = &all[(y * VP.width + x) as usize];
            if x == y {
                // Within the sub-pixel uncertainty of both triangles' edge.
                assert_eq!(p.class, PixelClass::Ambiguous);
                assert!(c.iter().all(|c| c.coverage == Coverage::Partial) && c.len() == 2);
            } else {
                assert_eq!(p.class, PixelClass::Covered, "({x}, {y})");
                assert_eq!(c.len(), 1);
                assert_eq!(c[0].coverage, Coverage::Full);
                // The first triangle is the lower left one, below the diagonal (y > x).
                assert_eq!(c[0].triangle, u32::from(x > y));
            }
        }
    }
}

#[test]
fn a_triangle_through_the_near_plane_is_clipped() {
    let camera = crate::camera::Camera {
        near: 1.0,
        ..crate::camera::Camera::course_default()
    };
    let frame = Frame::new(
        &Transforms {
            model_view: Mat4::IDENTITY,
            normal_matrix: Mat4::IDENTITY,
            proj: camera.proj(1.0),
        },
        0.0,
    );
    let vp = Viewport {
        width: 48,
        height: 48,
        sub_pixel_bits: 8,
    };
    // Two corners in front of the eye, one behind it (w < 0): only clipping draws this right.
    let t = [
        Vec3::new(-0.6, -0.6, -3.0),
        Vec3::new(0.6, -0.6, -3.0),
        Vec3::new(0.0, 0.3, 0.5),
    ];
    let r = Rasterizer::new(&mesh(&[t]), None, &frame, vp);
    assert!(r.surface.len() >= 2, "the clipped quadrilateral is a fan");
    let all = pixels(&r);
    let mut covered = 0;
    for (p, c) in &all {
        for cand in c {
            assert!(cand.depth.lo >= -1e-5, "depth {:?}", cand.depth);
            // Only the part in front of the near plane (z_eye ≤ −1) is drawn.
            let v = cand.varyings.unwrap();
            assert!(v.position_eye[2].lo <= -1.0 + 1e-4 && v.position_eye[2].hi < -0.999);
        }
        covered += usize::from(p.class == PixelClass::Covered);
    }
    assert!(covered > 100, "{covered}");
    // Behind the near plane altogether: nothing.
    let behind = t.map(|v| Vec3::new(v.x, v.y, -0.5));
    let r = Rasterizer::new(&mesh(&[behind]), None, &frame, vp);
    assert!(r.surface.is_empty());
}

#[test]
fn back_faces_are_culled() {
    let front = [
        Vec3::new(-0.8, -0.8, 0.5),
        Vec3::new(0.8, -0.8, 0.5),
        Vec3::new(0.0, 0.8, 0.5),
    ];
    let back = [front[0], front[2], front[1]];
    assert_eq!(
        Rasterizer::new(&mesh(&[front]), None, &flat(), VP)
            .surface
            .len(),
        1
    );
    let r = Rasterizer::new(&mesh(&[back]), None, &flat(), VP);
    assert!(r.surface.is_empty());
    assert!(pixels(&r)
        .iter()
        .all(|(p, _)| p.class == PixelClass::NotCovered));
}

#[test]
fn the_nearer_of_two_overlapping_triangles_wins_in_either_order() {
    let at = |z: f32| {
        [
            Vec3::new(-0.8, -0.8, z),
            Vec3::new(0.8, -0.8, z),
            Vec3::new(0.0, 0.8, z),
        ]
    };
    for (order, near) in [([at(0.6), at(0.3)], 1), ([at(0.3), at(0.6)], 0)] {
        let r = Rasterizer::new(&mesh(&order), None, &flat(), VP);
        let (p, c) = &pixels(&r)[(16 * VP.width + 16) as usize];
        assert_eq!((p.class, p.triangle), (PixelClass::Covered, Some(near)));
        assert_eq!(c.len(), 1, "the farther one is certainly hidden");
        assert_eq!(c[0].triangle, near);
    }
    // At equal depth the order of the depth test decides: both may show.
    let r = Rasterizer::new(&mesh(&[at(0.5), at(0.5)]), None, &flat(), VP);
    let (p, c) = &pixels(&r)[(16 * VP.width + 16) as usize];
    assert_eq!(
        (p.class, p.triangle, c.len()),
        (PixelClass::Covered, Some(0), 2)
    );
}

#[test]
fn an_outline_rims_a_triangle_whose_normals_point_outward() {
    let t = [
        Vec3::new(-0.6, -0.6, 0.5),
        Vec3::new(0.6, -0.6, 0.5),
        Vec3::new(0.0, 0.6, 0.5),
    ];
    let mut m = mesh(&[t]);
    // Radial normals in the screen plane: the edge quads fan out around the triangle.
    let centre = (t[0] + t[1] + t[2]) / 3.0;
    m.normals = t.iter().map(|p| (*p - centre).normalize()).collect();
    let edges = EdgeMesh::build(&m);
    let r = Rasterizer::new(
        &m,
        Some(OutlinePass::Edges(&edges)),
        &flat_with_thickness(0.2),
        VP,
    );
    let all = pixels(&r);
    let at = |x: u32, y: u32| &all[(y * VP.width + x) as usize].0;
    // The bottom edge lies at window y = 25.6; its corners move down by 0.2 · 0.555 in NDC, so
    // the quad reaches y = 27.4: row 26 is rim, row 25 the triangle.
    assert_eq!(at(16, 25).outline, Outline::No, "inside the triangle");
    assert_eq!(at(16, 25).class, PixelClass::Covered);
    assert_eq!(at(16, 26).outline, Outline::Yes);
    assert_eq!(at(16, 28).class, PixelClass::NotCovered);
    assert_eq!(at(16, 8).outline, Outline::No, "centre");
    let rim: Vec<_> = all
        .iter()
        .filter(|(p, _)| p.outline == Outline::Yes)
        .collect();
    assert!(rim.len() > 20, "{}", rim.len());
    assert!(rim
        .iter()
        .all(|(p, _)| p.class == PixelClass::Covered && p.nominal_outline));
    // Each edge is an outline (a lone triangle's edges are boundary edges).
    for (x, y) in [(12, 12), (19, 12)] {
        assert_ne!(at(x, y).outline, Outline::No, "({x}, {y})");
    }
}

#[test]
fn the_inflated_outline_shows_only_where_the_surface_left_the_stencil_at_zero() {
    let t = [
        Vec3::new(-0.6, -0.6, 0.5),
        Vec3::new(0.6, -0.6, 0.5),
        Vec3::new(0.0, 0.6, 0.5),
    ];
    let mut m = mesh(&[t]);
    // Normals tilted outward and towards the viewer: each vertex moves away from the centre
    // across the screen, so the inflated triangle holds the triangle with a rim around it.
    let centre = (t[0] + t[1] + t[2]) / 3.0;
    m.normals = t
        .iter()
        .map(|p| ((*p - centre).normalize() - Vec3::Z).normalize())
        .collect();
    let inflate = unmoved(0.2);
    let r = Rasterizer::new(&m, Some(OutlinePass::Inflated(&inflate)), &flat(), VP);
    let all = pixels(&r);
    let at = |x: u32, y: u32| &all[(y * VP.width + x) as usize].0;
    // The bottom edge lies at window y = 25.6, and its corners move 0.2 along their screen
    // directions, down by 0.2 · 0.447 in NDC, to y = 27.0: rows 25 and 26 are triangle and rim.
    assert_eq!(at(16, 25).outline, Outline::No, "the surface covers it");
    assert_eq!(at(16, 25).class, PixelClass::Covered);
    assert!(
        all[(25 * VP.width + 16) as usize].1.len() == 1,
        "the surface shows"
    );
    assert_eq!(at(16, 26).outline, Outline::Yes, "the rim");
    assert_eq!(at(16, 29).class, PixelClass::NotCovered);
    // Inside, the inflated triangle covers every pixel too, and the stencil hides it.
    assert_eq!(at(16, 16).outline, Outline::No, "centre");
    let rim: Vec<_> = all
        .iter()
        .filter(|(p, _)| p.outline == Outline::Yes)
        .collect();
    assert!(rim.len() > 20, "{}", rim.len());
    assert!(rim
        .iter()
        .all(|(p, c)| p.class == PixelClass::Covered && p.nominal_outline && c.is_empty()));
}

#[test]
fn an_inflated_vertex_whose_direction_is_undefined_may_move_by_the_thickness_or_drop_out() {
    let t = [
        Vec3::new(-0.6, -0.6, 0.5),
        Vec3::new(0.6, -0.6, 0.5),
        Vec3::new(0.0, 0.6, 0.5),
    ];
    // Normals facing the camera: the view normal's x and y are 0.
    let m = mesh(&[t]);
    let inflate = unmoved(0.2);
    let r = Rasterizer::new(&m, Some(OutlinePass::Inflated(&inflate)), &flat(), VP);
    let all = pixels(&r);
    let at = |x: u32, y: u32| &all[(y * VP.width + x) as usize].0;
    // Below the bottom edge (window y = 25.6) within 0.2 in NDC (3.2 pixels): perhaps.
    assert_eq!(at(16, 26).outline, Outline::Maybe);
    assert_eq!(at(16, 26).class, PixelClass::Ambiguous);
    // Further out, no vertex can reach.
    assert_eq!(at(16, 30).outline, Outline::No);
    assert_eq!(at(16, 30).class, PixelClass::NotCovered);
    assert_eq!(at(16, 16).outline, Outline::No, "the surface covers it");
    assert!(all.iter().all(|(p, _)| p.outline != Outline::Yes));
}
