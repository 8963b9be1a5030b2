//! The viewer's camera controls as pure functions: a virtual trackball that orbits the camera
//! about the model's centre, its momentum, panning and dollying.
//!
//! The state is an [`Orbit`]: the camera sits at `distance` from `target` along the rig's +z,
//! with the rig turned by `orientation`. Orbiting the camera (rather than turning the model)
//! keeps the light fixed in world space, as `artrender render --yaw --pitch` does, so the
//! highlight moves across the model when it is turned.
//!
//! Screen positions are given in **trackball coordinates**: the window's centre is the origin,
//! +y is up, and the shorter side spans −1..1 (see [`to_trackball`]).

use glam::{Quat, Vec2, Vec3};

use crate::camera::Camera;

/// Each wheel step (one "line") moves the camera this factor closer.
pub const DOLLY_STEP: f32 = 0.9;
/// The nearest the camera may come to the target: the near plane is at 1, and the built-in
/// models reach at most √3/2 from their centre.
pub const MIN_DISTANCE: f32 = 1.5;
/// The farthest the camera may go: the far plane is at 20.
pub const MAX_DISTANCE: f32 = 15.0;
/// Momentum loses half its speed in this many seconds.
pub const MOMENTUM_HALF_LIFE: f32 = 0.4;
/// Below this angular speed (radians per second) momentum stops.
pub const MOMENTUM_REST_SPEED: f32 = 0.05;

/// A pixel position (y down, origin top left) in a window of `size` pixels, in trackball
/// coordinates: origin at the centre, +y up, the shorter side spanning −1..1, so the trackball
/// sphere fits the window whatever its aspect.
pub fn to_trackball(pixel: Vec2, size: Vec2) -> Vec2 {
    let half = 0.5 * size.min_element().max(1.0);
    Vec2::new(pixel.x - 0.5 * size.x, 0.5 * size.y - pixel.y) / half
}

/// The point of the trackball surface under a screen point: the unit sphere near the centre,
/// joined smoothly to a hyperbolic sheet outside (Bell's trackball), so a drag that leaves the
/// sphere keeps turning instead of jumping. The result has unit length; +z points at the eye.
pub fn sphere_point(p: Vec2) -> Vec3 {
    let d2 = p.length_squared();
    // The sphere x² + y² + z² = 1 meets the sheet z = 1 / (2 d) where d² = 1/2.
    let z = if d2 <= 0.5 {
        (1.0 - d2).sqrt()
    } else {
        0.5 / d2.sqrt()
    };
    Vec3::new(p.x, p.y, z).normalize()
}

/// The rotation, in eye space, that a drag from `from` to `to` (trackball coordinates) gives
/// the model as seen: the shortest arc between their points on the trackball. Zero drag is the
/// identity.
pub fn drag_rotation(from: Vec2, to: Vec2) -> Quat {
    let (a, b) = (sphere_point(from), sphere_point(to));
    if a.abs_diff_eq(b, 1e-7) {
        return Quat::IDENTITY;
    }
    Quat::from_rotation_arc(a, b)
}

/// The camera rig: where the camera is, relative to the point it turns about.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    /// The rig's rotation: the camera looks along `orientation · (0, 0, −1)` with up
    /// `orientation · (0, 1, 0)`.
    pub orientation: Quat,
    /// The point the camera looks at and turns about (the model's centre until panned).
    pub target: Vec3,
    /// The camera's distance from `target`.
    pub distance: f32,
}

impl Orbit {
    /// The rig of [`Camera::course_default`]: from (0, 0, 3) at the origin, y up.
    pub fn course_default() -> Self {
        Orbit {
            orientation: Quat::IDENTITY,
            target: Vec3::ZERO,
            distance: 3.0,
        }
    }

    /// The rig of `camera`: its target, its distance from it, and the rotation that looks
    /// along its view with its up (made perpendicular to the view).
    pub fn of(camera: &Camera) -> Self {
        let offset = camera.eye - camera.target;
        let back = offset.normalize();
        let right = camera.up.cross(back).normalize();
        let up = back.cross(right);
        Orbit {
            orientation: Quat::from_mat3(&glam::Mat3::from_cols(right, up, back)).normalize(),
            target: camera.target,
            distance: offset.length(),
        }
    }

    /// The eye position in world space.
    pub fn eye(&self) -> Vec3 {
        self.target + self.orientation * Vec3::new(0.0, 0.0, self.distance)
    }

    /// `base` (its field of view and planes) placed by this rig.
    pub fn camera(&self, base: &Camera) -> Camera {
        Camera {
            eye: self.eye(),
            target: self.target,
            up: self.orientation * Vec3::Y,
            ..*base
        }
    }

    /// Turns the view so that the model appears rotated by `eye_rotation` (in eye space) about
    /// the target: the camera turns the opposite way about the target, so its distance stays.
    pub fn rotate(&mut self, eye_rotation: Quat) {
        // Seen from the camera, world points go through orientation⁻¹; turning them by q means
        // the new orientation⁻¹ is q · orientation⁻¹.
        self.orientation = (self.orientation * eye_rotation.inverse()).normalize();
    }

    /// Moves the target (and the camera with it) across the view by `delta` in trackball
    /// coordinates, so that a point at the target's depth follows the pointer.
    /// `fovy_deg` is the camera's vertical field of view; `size` the window in pixels.
    pub fn pan(&mut self, delta: Vec2, fovy_deg: f32, size: Vec2) {
        // Trackball units are half the shorter side; at the target's depth half the height
        // spans distance · tan(fovy / 2).
        let half_height = self.distance * (0.5 * fovy_deg.to_radians()).tan();
        let units_per_half_short = half_height * size.min_element() / size.y.max(1.0);
        let shift = Vec3::new(delta.x, delta.y, 0.0) * units_per_half_short;
        // The scene follows the pointer, so the camera moves the opposite way.
        self.target -= self.orientation * shift;
    }

    /// Moves the camera towards the target by `steps` wheel steps (negative: away), each a
    /// factor [`DOLLY_STEP`], within [`MIN_DISTANCE`]..[`MAX_DISTANCE`].
    pub fn dolly(&mut self, steps: f32) {
        self.distance = (self.distance * DOLLY_STEP.powf(steps)).clamp(MIN_DISTANCE, MAX_DISTANCE);
    }
}

/// The angular velocity (axis times radians per second, eye space) of a rotation made in `dt`
/// seconds; zero for no time or no rotation.
pub fn angular_velocity(rotation: Quat, dt: f32) -> Vec3 {
    if dt <= 0.0 {
        return Vec3::ZERO;
    }
    let (axis, angle) = rotation.normalize().to_axis_angle();
    // to_axis_angle returns angles in 0..2π; the short way round is the same turn.
    let angle = if angle > std::f32::consts::PI {
        angle - std::f32::consts::TAU
    } else {
        angle
    };
    if !axis.is_finite() || angle == 0.0 {
        return Vec3::ZERO;
    }
    axis * (angle / dt)
}

/// A spin that goes on after the pointer let go while moving, slowing down geometrically: its
/// speed halves every [`MOMENTUM_HALF_LIFE`] seconds, whatever the frame rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Momentum {
    /// The angular velocity: axis (eye space) times radians per second.
    pub velocity: Vec3,
}

impl Momentum {
    /// The spin of a release at `velocity`, or `None` if that is already at rest.
    pub fn new(velocity: Vec3) -> Option<Momentum> {
        (velocity.is_finite() && velocity.length() >= MOMENTUM_REST_SPEED)
            .then_some(Momentum { velocity })
    }

    /// Advances `dt` seconds: the rotation made meanwhile (eye space) and the spin left, or
    /// `None` once its speed falls below [`MOMENTUM_REST_SPEED`].
    pub fn step(self, dt: f32) -> (Quat, Option<Momentum>) {
        let dt = dt.max(0.0);
        let speed = self.velocity.length();
        let decay = 0.5f32.powf(dt / MOMENTUM_HALF_LIFE);
        // The angle is the integral of speed · 2^(−t / half-life) over the step, so a spin
        // turns as far in ten short frames as in one long one.
        let angle = speed * MOMENTUM_HALF_LIFE / std::f32::consts::LN_2 * (1.0 - decay);
        let rotation = Quat::from_axis_angle(self.velocity / speed, angle);
        (rotation, Momentum::new(self.velocity * decay))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3, eps: f32) -> bool {
        (a - b).length() <= eps
    }

    #[test]
    fn the_rig_of_a_camera_gives_the_camera_back() {
        let course = Orbit::of(&Camera::course_default());
        assert!(course.orientation.abs_diff_eq(Quat::IDENTITY, 1e-6));
        assert!((course.distance - 3.0).abs() < 1e-6);
        let turned = Quat::from_rotation_y(0.3) * Quat::from_rotation_x(-0.5);
        let camera = Camera {
            eye: Vec3::new(0.1, 0.2, 0.0) + turned * Vec3::new(0.0, 0.0, 2.0),
            target: Vec3::new(0.1, 0.2, 0.0),
            up: turned * Vec3::Y,
            ..Camera::course_default()
        };
        let back = Orbit::of(&camera).camera(&camera);
        assert!((back.eye - camera.eye).length() < 1e-5);
        assert!((back.up - camera.up).length() < 1e-5);
        assert!((back.target - camera.target).length() < 1e-6);
    }

    #[test]
    fn trackball_coordinates_centre_and_fit_the_shorter_side() {
        let size = Vec2::new(1024.0, 768.0);
        assert_eq!(to_trackball(Vec2::new(512.0, 384.0), size), Vec2::ZERO);
        assert_eq!(to_trackball(Vec2::new(512.0, 0.0), size), Vec2::Y);
        assert_eq!(to_trackball(Vec2::new(896.0, 384.0), size), Vec2::X);
    }

    #[test]
    fn sphere_points_have_unit_length_and_face_the_eye() {
        for p in [
            Vec2::ZERO,
            Vec2::new(0.3, -0.2),
            Vec2::new(std::f32::consts::FRAC_1_SQRT_2, 0.0),
            Vec2::new(5.0, 3.0),
        ] {
            let s = sphere_point(p);
            assert!((s.length() - 1.0).abs() < 1e-6, "{p}");
            assert!(s.z > 0.0, "{p}");
        }
        assert_eq!(sphere_point(Vec2::ZERO), Vec3::Z);
    }

    #[test]
    fn zero_drag_is_the_identity() {
        for p in [Vec2::ZERO, Vec2::new(0.4, 0.1), Vec2::new(-3.0, 2.0)] {
            assert_eq!(drag_rotation(p, p), Quat::IDENTITY);
        }
        let mut orbit = Orbit::course_default();
        orbit.rotate(drag_rotation(Vec2::new(0.2, 0.2), Vec2::new(0.2, 0.2)));
        assert_eq!(orbit, Orbit::course_default());
    }

    #[test]
    fn rotation_about_the_centre_keeps_the_distance() {
        let mut orbit = Orbit {
            target: Vec3::new(0.3, -0.2, 0.1),
            ..Orbit::course_default()
        };
        let d = orbit.eye().distance(orbit.target);
        for (a, b) in [
            ((0.1, 0.0), (0.6, 0.3)),
            ((-0.5, 0.5), (0.2, -0.9)),
            ((2.0, 0.0), (-2.0, 1.0)),
        ] {
            orbit.rotate(drag_rotation(Vec2::from(a), Vec2::from(b)));
            assert!((orbit.eye().distance(orbit.target) - d).abs() < 1e-5);
            let c = orbit.camera(&Camera::course_default());
            // The target stays in the middle of the view.
            let t = c.view().transform_point3(orbit.target);
            assert!(
                t.x.abs() < 1e-5 && t.y.abs() < 1e-5 && (t.z + d).abs() < 1e-5,
                "{t}"
            );
        }
    }

    #[test]
    fn a_drag_across_the_centre_rotates_about_the_perpendicular_axis() {
        // Left to right through the centre: about the screen's vertical axis, the front of the
        // model moving right.
        let q = drag_rotation(Vec2::new(-0.3, 0.0), Vec2::new(0.3, 0.0));
        let (axis, angle) = q.to_axis_angle();
        assert!(close(axis, Vec3::Y, 1e-6), "{axis}");
        assert!(angle > 0.5);
        assert!((q * Vec3::Z).x > 0.0);
        // Bottom to top: about the horizontal axis, the front moving up.
        let q = drag_rotation(Vec2::new(0.0, -0.3), Vec2::new(0.0, 0.3));
        let (axis, _) = q.to_axis_angle();
        assert!(close(axis, -Vec3::X, 1e-6), "{axis}");
        assert!((q * Vec3::Z).y > 0.0);
        // Diagonal: the axis is perpendicular to the drag, in the screen plane.
        let q = drag_rotation(Vec2::new(-0.2, -0.2), Vec2::new(0.2, 0.2));
        let (axis, _) = q.to_axis_angle();
        assert!(
            close(axis, Vec3::new(-1.0, 1.0, 0.0).normalize(), 1e-6),
            "{axis}"
        );
    }

    #[test]
    fn orbiting_the_camera_turns_the_model_as_seen_by_the_drag() {
        // Dragging right turns the model's front to the right: the camera moves left.
        let mut orbit = Orbit::course_default();
        orbit.rotate(drag_rotation(Vec2::new(-0.3, 0.0), Vec2::new(0.3, 0.0)));
        assert!(orbit.eye().x < -0.5, "{}", orbit.eye());
        let view = orbit.camera(&Camera::course_default()).view();
        // The model's front point (0, 0, 0.5) now appears right of the centre.
        assert!(view.transform_point3(Vec3::new(0.0, 0.0, 0.5)).x > 0.1);
    }

    #[test]
    fn momentum_decays_geometrically_to_rest() {
        let mut spin = Momentum::new(Vec3::new(0.0, 2.0, 0.0)).unwrap();
        let dt = 1.0 / 60.0;
        let ratio = 0.5f32.powf(dt / MOMENTUM_HALF_LIFE);
        let mut steps = 0;
        let mut turned = 0.0;
        loop {
            let before = spin.velocity.length();
            let (q, next) = spin.step(dt);
            let (axis, angle) = q.to_axis_angle();
            assert!(close(axis, Vec3::Y, 1e-5));
            turned += angle;
            steps += 1;
            match next {
                Some(n) => {
                    assert!((n.velocity.length() / before - ratio).abs() < 1e-5);
                    spin = n;
                }
                None => break,
            }
            assert!(steps < 10_000, "never came to rest");
        }
        // At rest after log2(2 / 0.05) half-lives; the total turn is the integral
        // 2 · half-life / ln 2 less the tail below the rest speed.
        let expected_steps =
            ((2.0f32 / MOMENTUM_REST_SPEED).log2() * MOMENTUM_HALF_LIFE / dt).ceil();
        assert!(
            (steps as f32 - expected_steps).abs() <= 1.0,
            "{steps} steps"
        );
        let total = (2.0 - MOMENTUM_REST_SPEED) * MOMENTUM_HALF_LIFE / std::f32::consts::LN_2;
        assert!((turned - total).abs() < 1e-2, "{turned} against {total}");
        // Frame-rate independent: one long step turns as far as many short ones.
        let spin = Momentum::new(Vec3::new(0.0, 2.0, 0.0)).unwrap();
        let (long, _) = spin.step(0.5);
        let mut s = Some(spin);
        let mut short = 0.0;
        for _ in 0..50 {
            let (q, next) = s.unwrap().step(0.01);
            short += q.to_axis_angle().1;
            s = next;
        }
        assert!((long.to_axis_angle().1 - short).abs() < 1e-4);
        assert!(Momentum::new(Vec3::splat(0.01)).is_none());
        assert!(Momentum::new(Vec3::NAN).is_none());
    }

    #[test]
    fn angular_velocity_of_a_drag() {
        let q = Quat::from_axis_angle(Vec3::Y, 0.2);
        assert!(close(
            angular_velocity(q, 0.1),
            Vec3::new(0.0, 2.0, 0.0),
            1e-5
        ));
        assert!(close(
            angular_velocity(q.inverse(), 0.1),
            Vec3::new(0.0, -2.0, 0.0),
            1e-5
        ));
        assert_eq!(angular_velocity(Quat::IDENTITY, 0.1), Vec3::ZERO);
        assert_eq!(angular_velocity(q, 0.0), Vec3::ZERO);
    }

    #[test]
    fn pan_moves_the_target_with_the_pointer_and_keeps_the_view_direction() {
        let size = Vec2::new(1024.0, 768.0);
        let mut orbit = Orbit::course_default();
        let camera = Camera::course_default();
        // A point at the target's depth under the pointer at (0.2, 0.1) stays under it.
        let world = Vec3::ZERO;
        orbit.pan(Vec2::new(0.2, 0.1), camera.fovy_deg, size);
        let c = orbit.camera(&camera);
        let ndc = c
            .proj(size.x / size.y)
            .project_point3(c.view().transform_point3(world));
        let pixel = Vec2::new((ndc.x + 1.0) * 0.5 * size.x, (1.0 - ndc.y) * 0.5 * size.y);
        assert!(
            (to_trackball(pixel, size) - Vec2::new(0.2, 0.1)).length() < 1e-4,
            "{pixel}"
        );
        assert_eq!(orbit.distance, 3.0);
        assert_eq!(orbit.orientation, Quat::IDENTITY);
        assert!(orbit.target.x < 0.0 && orbit.target.y < 0.0 && orbit.target.z == 0.0);
    }

    #[test]
    fn dolly_moves_along_the_view_within_the_planes() {
        let mut orbit = Orbit::course_default();
        orbit.dolly(1.0);
        assert!((orbit.distance - 2.7).abs() < 1e-6);
        orbit.dolly(-2.0);
        assert!((orbit.distance - 3.0 / 0.9).abs() < 1e-5);
        assert_eq!(orbit.target, Vec3::ZERO);
        orbit.dolly(100.0);
        assert_eq!(orbit.distance, MIN_DISTANCE);
        orbit.dolly(-100.0);
        assert_eq!(orbit.distance, MAX_DISTANCE);
    }

    #[test]
    fn the_default_rig_is_the_course_camera() {
        let c = Orbit::course_default().camera(&Camera::course_default());
        assert_eq!(c, Camera::course_default());
    }
}
