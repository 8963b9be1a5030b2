//! What the viewer shows and how input changes it, with no window and no GPU: the style and
//! outline settings, the light, the trackball camera and its momentum, the model shown.
//!
//! The window's mouse and keyboard handlers and the script runner both feed [`Input`]s to
//! [`ViewState::handle`], so the scripted tests exercise the handlers a person uses.

use std::path::PathBuf;

use glam::{Vec2, Vec3};

use crate::gpu::render::{OutlineStyle, Style};
use crate::harness::es_render::NamedScene;
use crate::reference::camera::Camera;
use crate::reference::scene::Scene;
use crate::reference::trackball::{angular_velocity, drag_rotation, to_trackball, Momentum, Orbit};

/// A release later than this after the last pointer motion (seconds) leaves no momentum: the
/// pointer had stopped before it let go.
pub const RELEASE_STILL_AFTER: f64 = 0.15;

/// A mouse button.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Button {
    /// Rotates.
    Left,
    /// Pans.
    Right,
    /// Unused by the view (egui may use it).
    Middle,
}

/// A key the viewer answers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Key {
    /// Reset the view.
    R,
    /// Save a screenshot.
    S,
    /// Show or hide the keys.
    H,
}

/// One input event, from the window or from a script.
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    /// The pointer moved to this position in physical pixels (origin top left).
    PointerMoved(Vec2),
    /// A button went down or up at the current pointer position.
    Button {
        /// Which.
        button: Button,
        /// Down (true) or up.
        pressed: bool,
    },
    /// The wheel turned by this many lines (positive: away from the user, dolly in).
    Wheel(f32),
    /// A key was pressed.
    Key(Key),
    /// A file was dropped on the window.
    Dropped(PathBuf),
}

/// What an input asks of the rest of the viewer.
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    /// Save the next rendered frame as a screenshot.
    Screenshot,
    /// Add this model file to the list and show it.
    OpenModel(PathBuf),
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Drag {
    None,
    Rotate {
        last: Vec2,
        last_time: f64,
        velocity: Vec3,
    },
    Pan {
        last: Vec2,
    },
}

/// Everything the viewer shows, apart from the GPU resources.
#[derive(Clone, Debug)]
pub struct ViewState {
    /// Surface shading.
    pub style: Style,
    /// Whether outlines are drawn.
    pub outline: bool,
    /// Which outline.
    pub outline_style: OutlineStyle,
    /// Outline thickness in object-space units.
    pub thickness: f32,
    /// The light position in world space.
    pub light: Vec3,
    /// The camera rig.
    pub orbit: Orbit,
    /// The spin left after a release while moving.
    pub momentum: Option<Momentum>,
    /// Whether the key help is shown.
    pub show_help: bool,
    /// The 3D view's size in pixels (the window's).
    pub size: Vec2,
    /// The index of the model shown.
    pub selected: usize,
    /// The scene the view starts from: its camera's lens, lights and material.
    base: Scene,
    /// The camera rig the view starts from and goes back to.
    start: Orbit,
    pointer: Vec2,
    drag: Drag,
    last_tick: Option<f64>,
}

impl ViewState {
    /// The course app's start: Phong shading, no outline, its light and camera.
    pub fn new(selected: usize, size: Vec2) -> Self {
        let scene = Scene::course_default();
        ViewState {
            style: Style::Phong,
            outline: false,
            outline_style: OutlineStyle::Edges,
            thickness: scene.thickness,
            light: scene.light.position,
            orbit: Orbit::course_default(),
            momentum: None,
            show_help: false,
            size,
            selected,
            base: scene,
            start: Orbit::course_default(),
            pointer: 0.5 * size,
            drag: Drag::None,
            last_tick: None,
        }
    }

    /// This state in `base`'s scene: its camera, its light (a WebGL2 term's point light, which
    /// the directional light shares) and its outline, inflated from Fall 2022 on.
    pub fn in_scene(mut self, named: NamedScene) -> Self {
        let base = named.scene;
        if base.camera != Camera::course_default() {
            self.start = Orbit::of(&base.camera);
        }
        self.orbit = self.start;
        self.thickness = base.thickness;
        self.light = match &base.world_lighting {
            Some(w) => Vec3::from(w.lights[1].position),
            None => base.light.position,
        };
        if named.inflated_outline {
            self.outline_style = OutlineStyle::Inflated;
        }
        self.base = base;
        self
    }

    /// The scene of the current frame.
    pub fn scene(&self) -> Scene {
        let mut scene = self.base;
        scene.camera = self.orbit.camera(&self.base.camera);
        scene.light.position = self.light;
        if let Some(w) = &mut scene.world_lighting {
            w.lights[1].position = self.light.to_array();
            w.lights[2].position = self.light.to_array();
        }
        scene.thickness = self.thickness;
        scene
    }

    /// Whether the view is changing by itself or under a drag.
    pub fn is_moving(&self) -> bool {
        self.momentum.is_some() || self.drag != Drag::None
    }

    /// Whether a drag of the view is in progress (it keeps the pointer even over the panel).
    pub fn dragging(&self) -> bool {
        self.drag != Drag::None
    }

    /// The pointer's last position in pixels.
    pub fn pointer(&self) -> Vec2 {
        self.pointer
    }

    /// Puts the camera back where it started and stops any spin.
    pub fn reset_view(&mut self) {
        self.orbit = self.start;
        self.momentum = None;
        if let Drag::Rotate { velocity, .. } = &mut self.drag {
            *velocity = Vec3::ZERO;
        }
    }

    /// Advances the momentum to time `now` (seconds).
    pub fn tick(&mut self, now: f64) {
        let dt = self.last_tick.map_or(0.0, |t| (now - t).max(0.0)) as f32;
        self.last_tick = Some(now);
        if let Some(spin) = self.momentum {
            let (rotation, next) = spin.step(dt);
            self.orbit.rotate(rotation);
            self.momentum = next;
        }
    }

    /// Applies one input at time `now` (seconds). `over_ui`: the pointer is over the panel (or
    /// egui holds it), so a press there is egui's; `keys_taken`: egui has the keyboard.
    pub fn handle(
        &mut self,
        input: Input,
        over_ui: bool,
        keys_taken: bool,
        now: f64,
    ) -> Option<Effect> {
        match input {
            Input::PointerMoved(p) => {
                self.pointer_moved(p, now);
                None
            }
            Input::Button { button, pressed } => {
                self.button(button, pressed, over_ui, now);
                None
            }
            Input::Wheel(lines) => {
                if !over_ui {
                    self.orbit.dolly(lines);
                }
                None
            }
            Input::Key(_) if keys_taken => None,
            Input::Key(Key::R) => {
                self.reset_view();
                None
            }
            Input::Key(Key::S) => Some(Effect::Screenshot),
            Input::Key(Key::H) => {
                self.show_help = !self.show_help;
                None
            }
            Input::Dropped(path) => Some(Effect::OpenModel(path)),
        }
    }

    fn pointer_moved(&mut self, p: Vec2, now: f64) {
        match &mut self.drag {
            Drag::None => {}
            Drag::Rotate {
                last,
                last_time,
                velocity,
            } => {
                let q = drag_rotation(to_trackball(*last, self.size), to_trackball(p, self.size));
                self.orbit.rotate(q);
                let dt = (now - *last_time) as f32;
                // Two events in the same instant carry no speed; keep the last estimate.
                if dt > 1e-4 {
                    *velocity = angular_velocity(q, dt);
                    *last_time = now;
                }
                *last = p;
            }
            Drag::Pan { last } => {
                let delta = to_trackball(p, self.size) - to_trackball(*last, self.size);
                self.orbit
                    .pan(delta, Camera::course_default().fovy_deg, self.size);
                *last = p;
            }
        }
        self.pointer = p;
    }

    fn button(&mut self, button: Button, pressed: bool, over_ui: bool, now: f64) {
        let p = self.pointer;
        match (pressed, button) {
            (true, _) if over_ui || self.drag != Drag::None => {}
            (true, Button::Left) => {
                self.momentum = None;
                self.drag = Drag::Rotate {
                    last: p,
                    last_time: now,
                    velocity: Vec3::ZERO,
                };
            }
            (true, Button::Right) => self.drag = Drag::Pan { last: p },
            (true, Button::Middle) => {}
            (false, Button::Left) => {
                if let Drag::Rotate {
                    last_time,
                    velocity,
                    ..
                } = self.drag
                {
                    self.drag = Drag::None;
                    if now - last_time <= RELEASE_STILL_AFTER {
                        self.momentum = Momentum::new(velocity);
                    }
                }
            }
            (false, Button::Right) => {
                if matches!(self.drag, Drag::Pan { .. }) {
                    self.drag = Drag::None;
                }
            }
            (false, Button::Middle) => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SIZE: Vec2 = Vec2::new(1024.0, 768.0);

    fn drag(state: &mut ViewState, button: Button, from: Vec2, to: Vec2, t0: f64, dt: f64) -> f64 {
        let mut t = t0;
        state.handle(Input::PointerMoved(from), false, false, t);
        state.handle(
            Input::Button {
                button,
                pressed: true,
            },
            false,
            false,
            t,
        );
        for k in 1..=10 {
            t += dt;
            let p = from.lerp(to, k as f32 / 10.0);
            state.handle(Input::PointerMoved(p), false, false, t);
        }
        t
    }

    #[test]
    fn left_drag_rotates_and_a_moving_release_spins_on() {
        let mut s = ViewState::new(0, SIZE);
        let t = drag(
            &mut s,
            Button::Left,
            Vec2::new(400.0, 384.0),
            Vec2::new(600.0, 384.0),
            0.0,
            0.02,
        );
        assert!(
            s.orbit.eye().x < -0.5,
            "the camera went left: {}",
            s.orbit.eye()
        );
        assert!((s.orbit.eye().length() - 3.0).abs() < 1e-4);
        s.handle(
            Input::Button {
                button: Button::Left,
                pressed: false,
            },
            false,
            false,
            t + 0.02,
        );
        let spin = s.momentum.expect("released while moving");
        assert!(spin.velocity.y > 0.0);
        let before = s.orbit;
        s.tick(t + 0.02);
        s.tick(t + 0.1);
        assert_ne!(s.orbit, before, "it keeps turning");
        for k in 0..1000 {
            s.tick(t + 0.1 + k as f64 * 0.05);
        }
        assert!(s.momentum.is_none() && !s.is_moving(), "it comes to rest");
    }

    #[test]
    fn a_still_release_leaves_no_spin() {
        let mut s = ViewState::new(0, SIZE);
        let t = drag(
            &mut s,
            Button::Left,
            Vec2::new(500.0, 300.0),
            Vec2::new(520.0, 420.0),
            0.0,
            0.02,
        );
        s.handle(
            Input::Button {
                button: Button::Left,
                pressed: false,
            },
            false,
            false,
            t + 1.0,
        );
        assert!(s.momentum.is_none());
    }

    #[test]
    fn right_drag_pans_and_the_wheel_dollies() {
        let mut s = ViewState::new(0, SIZE);
        let t = drag(
            &mut s,
            Button::Right,
            Vec2::new(512.0, 384.0),
            Vec2::new(612.0, 384.0),
            0.0,
            0.02,
        );
        s.handle(
            Input::Button {
                button: Button::Right,
                pressed: false,
            },
            false,
            false,
            t,
        );
        assert!(s.orbit.target.x < 0.0 && s.momentum.is_none());
        assert_eq!(s.orbit.distance, 3.0);
        s.handle(Input::Wheel(1.0), false, false, t);
        assert!(s.orbit.distance < 3.0);
        let d = s.orbit.distance;
        s.handle(Input::Wheel(1.0), true, false, t);
        assert_eq!(
            s.orbit.distance, d,
            "the wheel over the panel is the panel's"
        );
    }

    #[test]
    fn presses_over_the_panel_are_not_drags() {
        let mut s = ViewState::new(0, SIZE);
        s.handle(Input::PointerMoved(Vec2::new(50.0, 50.0)), true, false, 0.0);
        s.handle(
            Input::Button {
                button: Button::Left,
                pressed: true,
            },
            true,
            false,
            0.0,
        );
        s.handle(
            Input::PointerMoved(Vec2::new(300.0, 90.0)),
            false,
            false,
            0.1,
        );
        assert_eq!(s.orbit, Orbit::course_default());
    }

    #[test]
    fn keys_reset_save_and_help() {
        let mut s = ViewState::new(0, SIZE);
        s.orbit.dolly(3.0);
        s.momentum = Momentum::new(Vec3::Y);
        assert_eq!(s.handle(Input::Key(Key::R), false, false, 0.0), None);
        assert_eq!(s.orbit, Orbit::course_default());
        assert!(s.momentum.is_none());
        assert_eq!(
            s.handle(Input::Key(Key::S), false, false, 0.0),
            Some(Effect::Screenshot)
        );
        assert_eq!(
            s.handle(Input::Key(Key::S), false, true, 0.0),
            None,
            "typing in a field"
        );
        s.handle(Input::Key(Key::H), false, false, 0.0);
        assert!(s.show_help);
    }

    #[test]
    fn the_start_is_the_course_scene() {
        assert_eq!(ViewState::new(0, SIZE).scene(), Scene::course_default());
    }
}
