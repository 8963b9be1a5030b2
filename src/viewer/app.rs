//! The event loop: the window, its GPU resources, and each frame (script step, reloads, egui,
//! the 3D view, present, captures).

mod files;

use std::collections::HashMap;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use glam::Vec2;
use winit::application::ApplicationHandler;
use winit::event::StartCause;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, OwnedDisplayHandle};
use winit::window::WindowId;

use crate::assets::ramps::{builtin_ramp, RampRole};
use crate::error::{Error, Result};
use crate::files::save_png;
use crate::gpu::render::{FrameRequest, Style, NO_TEXTURE_COORDINATES};
use crate::viewer::gfx::{open, without_source_location, Gfx};
use crate::viewer::runner::{Probe, Runner};
use crate::viewer::setup::Setup;
use crate::viewer::state::{Button, Effect, Input, Key, ViewState};
use crate::viewer::ui::{self, Action, Info, RampSettings};
use crate::viewer::watch::{Target, Watch};

/// An idle window wakes this often to look at the watched files.
const IDLE_WAKE: Duration = Duration::from_millis(250);

/// Problems the window shows, by where they came from; each is replaced by the next attempt.
#[derive(Debug, Default)]
struct Errors {
    shader: Option<String>,
    diffuse: Option<String>,
    specular: Option<String>,
    model: Option<String>,
    outline: Option<String>,
    maps: Option<String>,
    gpu: Option<String>,
}

impl Errors {
    fn list(&self) -> Vec<String> {
        [
            &self.shader,
            &self.diffuse,
            &self.specular,
            &self.model,
            &self.outline,
            &self.maps,
            &self.gpu,
        ]
        .into_iter()
        .flatten()
        .cloned()
        .collect()
    }

    fn ramp(&mut self, role: RampRole) -> &mut Option<String> {
        match role {
            RampRole::Diffuse => &mut self.diffuse,
            RampRole::Specular => &mut self.specular,
        }
    }
}

fn ramp_watch(spec: &str, role: RampRole) -> Option<Watch> {
    builtin_ramp(role, spec)
        .is_none()
        .then(|| Watch::new(Target::File(PathBuf::from(spec))))
}

pub(crate) struct App {
    setup: Setup,
    display_handle: OwnedDisplayHandle,
    gfx: Option<Gfx>,
    ctx: egui::Context,
    state: ViewState,
    ramps: RampSettings,
    diffuse_watch: Option<Watch>,
    specular_watch: Option<Watch>,
    shader_watch: Option<Watch>,
    errors: Errors,
    notice: String,
    runner: Option<Runner>,
    labels: HashMap<String, Vec2>,
    panel: (Vec2, Vec2),
    egui_events: Vec<egui::Event>,
    screenshot: bool,
    start: Instant,
    last_frame: Option<Instant>,
    /// Mean time between frames drawn back to back, in seconds.
    frame_time: f64,
    /// How long the last frame took to draw and present, in seconds.
    draw_time: f64,
    /// What the panel shows of the two.
    readout: Readout,
    /// When an idle window next wakes to poll files (`None`: it redraws continuously).
    wake_at: Option<Instant>,
    /// Frames drawn and the time between their starts, for `-v`'s closing line.
    frames: (u64, f64),
    outcome: Option<Result<bool>>,
}

/// The frame time and draw time the panel shows, refreshed twice a second: between refreshes
/// the panel's output stays the same while the view turns, so egui need not paint it again
/// (see [`crate::viewer::display`]), and the figures stay readable.
#[derive(Debug, Default)]
struct Readout {
    shown: (f64, f64),
    at: Option<Instant>,
}

impl Readout {
    /// How often the figures are refreshed.
    const PERIOD: Duration = Duration::from_millis(500);

    /// The figures to show at `now`, given the current ones.
    fn show(&mut self, now: Instant, frame_time: f64, draw_time: f64) -> (f64, f64) {
        if self
            .at
            .is_none_or(|at| now.duration_since(at) >= Self::PERIOD)
        {
            self.shown = (frame_time, draw_time);
            self.at = Some(now);
        }
        self.shown
    }
}

/// The event loop, or one line that says why there is none. winit panics, rather than
/// returning an error, where the X server's keyboard description (XKB) cannot be loaded; that
/// panic is caught here, its message kept quiet and reported instead.
fn event_loop() -> Result<EventLoop<()>> {
    let set = |name| std::env::var_os(name).is_some_and(|v| !v.is_empty());
    if !set("DISPLAY") {
        let wayland = if set("WAYLAND_DISPLAY") {
            "only WAYLAND_DISPLAY is set, and this build of the viewer speaks X11"
        } else {
            "neither DISPLAY nor WAYLAND_DISPLAY is set"
        };
        return Err(Error::Usage(format!(
            "cannot open a window: no X display ({wayland}); run the viewer on a desktop, or \
             under a virtual X server (xvfb-run artrender view); render and stages need no window"
        )));
    }
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let made = std::panic::catch_unwind(EventLoop::new);
    std::panic::set_hook(hook);
    match made {
        Ok(Ok(event_loop)) => Ok(event_loop),
        Ok(Err(e)) => Err(Error::Usage(format!(
            "cannot open a window: {}",
            without_source_location(&e.to_string())
        ))),
        Err(panic) => {
            let why = panic
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| panic.downcast_ref::<&str>().copied())
                .unwrap_or("no reason given");
            let hint = if why.contains("XKB") {
                ": the X keyboard description was not found (install xkb-data, or set \
                 XKB_CONFIG_ROOT to its folder)"
            } else {
                ""
            };
            Err(Error::Usage(format!(
                "cannot open a window{hint}; winit said: {why}"
            )))
        }
    }
}

/// Runs the viewer until its window closes or its script ends it.
pub fn run(setup: Setup) -> Result<bool> {
    let event_loop = event_loop()?;
    let mut app = App {
        display_handle: event_loop.owned_display_handle(),
        gfx: None,
        ctx: egui::Context::default(),
        state: ViewState::new(setup.catalog.initial(), Vec2::new(1024.0, 768.0))
            .in_scene(setup.scene),
        ramps: RampSettings::new(&setup.args.diffuse_ramp, &setup.args.specular_ramp),
        diffuse_watch: ramp_watch(&setup.args.diffuse_ramp, RampRole::Diffuse),
        specular_watch: ramp_watch(&setup.args.specular_ramp, RampRole::Specular),
        shader_watch: crate::viewer::setup::shader_dir(&setup.args)
            .map(|d| Watch::new(Target::ShaderDir(d.to_path_buf()))),
        errors: Errors::default(),
        notice: String::new(),
        runner: setup.script.clone().map(Runner::new),
        labels: HashMap::new(),
        panel: (Vec2::ZERO, Vec2::ZERO),
        egui_events: Vec::new(),
        screenshot: false,
        start: Instant::now(),
        last_frame: None,
        frame_time: 0.0,
        draw_time: 0.0,
        readout: Readout::default(),
        wake_at: None,
        frames: (0, 0.0),
        outcome: None,
        setup,
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| Error::Usage(format!("the window's event loop failed: {e}")))?;
    let (frames, seconds) = app.frames;
    if app.setup.verbose && frames > 0 {
        eprintln!(
            "frames: {frames}, {:.1} ms a frame on average ({:.1} frames/s)",
            1e3 * seconds / frames as f64,
            frames as f64 / seconds
        );
    }
    app.outcome.unwrap_or(Ok(true))
}

impl App {
    fn finish(&mut self, event_loop: &ActiveEventLoop, outcome: Result<bool>) {
        self.outcome.get_or_insert(outcome);
        event_loop.exit();
    }

    fn now(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    /// Whether a press at `p` (pixels) belongs to egui: on the panel, on a window or popup
    /// above the 3D view, or while egui holds the pointer.
    fn over_ui(&self, p: Vec2) -> bool {
        let (lo, hi) = self.panel;
        let on_panel = p.x >= lo.x && p.y >= lo.y && p.x <= hi.x && p.y <= hi.y;
        let ppp = self.ctx.pixels_per_point();
        let above = self
            .ctx
            .layer_id_at(egui::pos2(p.x / ppp, p.y / ppp))
            .is_some_and(|l| l.order != egui::Order::Background);
        on_panel || above || self.ctx.egui_is_using_pointer()
    }

    /// Applies one input; a scripted one is also handed to egui, as the window's own reach
    /// egui through egui-winit.
    fn input(&mut self, gfx: &mut Gfx, input: Input, scripted: bool) {
        let ppp = self.ctx.pixels_per_point();
        let pointer = match &input {
            Input::PointerMoved(p) => *p,
            _ => self.state.pointer(),
        };
        if scripted {
            let pos = egui::pos2(pointer.x / ppp, pointer.y / ppp);
            match &input {
                Input::PointerMoved(_) => self.egui_events.push(egui::Event::PointerMoved(pos)),
                Input::Button { button, pressed } => {
                    self.egui_events.push(egui::Event::PointerButton {
                        pos,
                        button: match button {
                            Button::Left => egui::PointerButton::Primary,
                            Button::Right => egui::PointerButton::Secondary,
                            Button::Middle => egui::PointerButton::Middle,
                        },
                        pressed: *pressed,
                        modifiers: Default::default(),
                    })
                }
                _ => {}
            }
        }
        let over_ui = self.over_ui(pointer);
        let keys_taken = self.ctx.egui_wants_keyboard_input();
        let now = self.now();
        match self.state.handle(input, over_ui, keys_taken, now) {
            Some(Effect::Screenshot) => self.screenshot = true,
            Some(Effect::OpenModel(path)) => self.open_file(gfx, &path),
            None => {}
        }
    }

    fn redraw(&mut self, gfx: &mut Gfx, event_loop: &ActiveEventLoop) {
        let started = Instant::now();
        // Only frames drawn back to back tell the frame rate; an idle window draws on events.
        let follows = self.wake_at.is_none();
        if let Some(last) = self.last_frame.filter(|_| follows) {
            let dt = started.duration_since(last).as_secs_f64();
            self.frames.0 += 1;
            self.frames.1 += dt;
            self.frame_time = if self.frame_time == 0.0 {
                dt
            } else {
                0.9 * self.frame_time + 0.1 * dt
            };
        }
        self.last_frame = Some(started);
        self.poll_files(gfx);

        let mut captures = Vec::new();
        let mut quit = false;
        let step = self.runner.as_mut().map(|runner| {
            let probe = Probe {
                labels: &self.labels,
                moving: self.state.is_moving(),
                size: gfx.display.size(),
                errors: self.errors.list(),
            };
            (runner.frame(&probe), runner.finished())
        });
        if let Some((step, finished)) = step {
            if let Some(message) = step.failed {
                eprintln!("artrender: {message}");
                self.finish(event_loop, Ok(false));
                return;
            }
            if let Some((w, h)) = step.resize {
                let _ = gfx
                    .display
                    .window
                    .request_inner_size(winit::dpi::PhysicalSize::new(w, h));
            }
            captures = step.captures;
            quit = step.quit;
            if finished && !quit {
                eprintln!("artrender: the script ended; the window is yours");
                self.runner = None;
            }
            for input in step.inputs {
                self.input(gfx, input, true);
            }
        }

        let (width, height) = gfx.display.size();
        self.state.size = Vec2::new(width as f32, height as f32);
        self.state.tick(self.now());
        let mut raw = gfx.egui_state.take_egui_input(&gfx.display.window);
        raw.events.append(&mut self.egui_events);
        let (frame_time, draw_time) =
            self.readout
                .show(Instant::now(), self.frame_time, self.draw_time);
        let info = Info {
            adapter: gfx.gpu.describe(),
            frame_time,
            draw_time,
            animating: follows,
            errors: self.errors.list(),
            notice: self.notice.clone(),
        };
        let mut panel = ui::Output::default();
        let ctx = self.ctx.clone();
        let mut output = ctx.run_ui(raw, |ui| {
            panel = ui::show(
                ui,
                &mut self.state,
                &self.setup.catalog,
                &mut self.ramps,
                &info,
            );
        });
        gfx.egui_state.handle_platform_output(
            &gfx.display.window,
            std::mem::take(&mut output.platform_output),
        );
        self.labels = std::mem::take(&mut panel.labels);
        self.panel = panel.panel;
        for action in panel.actions {
            match action {
                Action::SelectModel(i) => self.select_model(gfx, i),
                Action::Ramp(role, spec) => self.set_ramp(gfx, role, &spec),
                Action::Screenshot => self.screenshot = true,
            }
        }

        let scene = self.state.scene();
        let req = FrameRequest {
            maps: None,
            style: self.state.style,
            outline: self.state.outline.then_some(self.state.outline_style),
            width,
            height,
            scene: &scene,
        };
        let repaint = output
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map_or(IDLE_WAKE, |v| v.repaint_delay);
        let mut encoder = gfx.gpu.device.create_command_encoder(&Default::default());
        if let Some(model) = gfx.models.get(&self.state.selected) {
            // An outline the shaders or the adapter cannot draw, or maps the model has no
            // texture coordinates for, are said, and the rest drawn; the course normal-maps
            // Phong shading only.
            self.errors.outline = req.outline.and_then(|o| gfx.renderer.cannot_draw(o));
            let maps = gfx
                .maps
                .as_ref()
                .filter(|_| self.state.style == Style::Phong);
            self.errors.maps = (maps.is_some() && !model.has_texture_coordinates())
                .then(|| NO_TEXTURE_COORDINATES.to_string());
            let req = FrameRequest {
                outline: req.outline.filter(|_| self.errors.outline.is_none()),
                maps: maps.filter(|_| self.errors.maps.is_none()),
                ..req
            };
            let drawn = gfx.display.draw_3d(
                &gfx.gpu,
                &mut encoder,
                &gfx.renderer,
                model,
                &gfx.ramps,
                &req,
            );
            if let Err(e) = drawn {
                self.errors.outline = Some(e.to_string());
            }
        }
        self.errors.gpu = gfx
            .display
            .present(&gfx.gpu, encoder, &ctx, output)
            .err()
            .map(|e| e.to_string());

        if std::mem::take(&mut self.screenshot) {
            let path = self.screenshot_path();
            match gfx
                .display
                .read_frame(&gfx.gpu)
                .and_then(|img| save_png(&img, &path))
            {
                Ok(()) => {
                    self.notice = format!("saved {}", path.display());
                    println!("screenshot: {}", path.display());
                }
                Err(e) => self.errors.gpu = Some(e.to_string()),
            }
        }
        for path in captures {
            if let Err(e) = gfx
                .display
                .read_frame(&gfx.gpu)
                .and_then(|img| save_png(&img, &path))
            {
                eprintln!("artrender: capture: {e}");
                self.finish(event_loop, Ok(false));
                return;
            }
        }
        if quit {
            self.finish(event_loop, Ok(true));
            return;
        }
        // Redraw continuously while anything moves (or a script runs, or egui animates);
        // otherwise wait for input, or for the next look at the watched files.
        self.draw_time = started.elapsed().as_secs_f64();
        let busy = self.runner.is_some() || self.state.is_moving() || repaint.is_zero();
        if busy {
            self.wake_at = None;
            gfx.display.window.request_redraw();
        } else {
            self.wake_at = Some(Instant::now() + repaint.min(IDLE_WAKE));
        }
    }
}

/// The viewer key of a winit key, by the character it types (so layouts are respected).
fn viewer_key(key: &winit::keyboard::Key) -> Option<Key> {
    let winit::keyboard::Key::Character(c) = key else {
        return None;
    };
    match c.to_ascii_lowercase().as_str() {
        "r" => Some(Key::R),
        "s" => Some(Key::S),
        "h" => Some(Key::H),
        _ => None,
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() || self.outcome.is_some() {
            return;
        }
        match open(&self.setup, &self.display_handle, event_loop, &self.ctx) {
            Ok(gfx) => {
                gfx.display.window.request_redraw();
                self.gfx = Some(gfx);
            }
            Err(e) => self.finish(event_loop, Err(e)),
        }
    }

    fn new_events(&mut self, _event_loop: &ActiveEventLoop, cause: StartCause) {
        if let (StartCause::ResumeTimeReached { .. }, Some(gfx)) = (cause, &self.gfx) {
            gfx.display.window.request_redraw();
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        event_loop.set_control_flow(match self.wake_at {
            Some(t) => ControlFlow::WaitUntil(t),
            None => ControlFlow::Wait,
        });
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(mut gfx) = self.gfx.take() else {
            return;
        };
        if !matches!(event, WindowEvent::RedrawRequested) {
            // Whatever happened (input, resize, focus) is shown in the next frame.
            gfx.display.window.request_redraw();
        }
        let scripted = self.runner.is_some();
        // While a script runs, the real mouse and keyboard could only disturb it.
        let user_input = matches!(
            event,
            WindowEvent::CursorMoved { .. }
                | WindowEvent::CursorEntered { .. }
                | WindowEvent::CursorLeft { .. }
                | WindowEvent::MouseInput { .. }
                | WindowEvent::MouseWheel { .. }
                | WindowEvent::KeyboardInput { .. }
                | WindowEvent::Touch(_)
                | WindowEvent::DroppedFile(_)
        );
        if !(scripted && user_input) {
            let _ = gfx.egui_state.on_window_event(&gfx.display.window, &event);
        }
        match event {
            WindowEvent::CloseRequested => self.finish(event_loop, Ok(true)),
            WindowEvent::Resized(size) => gfx.display.resize(&gfx.gpu, size.width, size.height),
            WindowEvent::RedrawRequested => self.redraw(&mut gfx, event_loop),
            _ if scripted => {}
            WindowEvent::CursorMoved { position, .. } => {
                let p = Vec2::new(position.x as f32, position.y as f32);
                self.input(&mut gfx, Input::PointerMoved(p), false);
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let button = match button {
                    MouseButton::Left => Button::Left,
                    MouseButton::Right => Button::Right,
                    MouseButton::Middle => Button::Middle,
                    _ => {
                        self.gfx = Some(gfx);
                        return;
                    }
                };
                let pressed = state == ElementState::Pressed;
                self.input(&mut gfx, Input::Button { button, pressed }, false);
            }
            WindowEvent::MouseWheel { delta, .. } => {
                // Pixel deltas (touchpads) are counted in lines of about 40 pixels.
                let lines = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                self.input(&mut gfx, Input::Wheel(lines), false);
            }
            WindowEvent::KeyboardInput { event, .. }
                if event.state.is_pressed() && !event.repeat =>
            {
                if let Some(key) = viewer_key(&event.logical_key) {
                    self.input(&mut gfx, Input::Key(key), false);
                }
            }
            WindowEvent::DroppedFile(path) => self.input(&mut gfx, Input::Dropped(path), false),
            _ => {}
        }
        self.gfx = Some(gfx);
    }
}

#[cfg(test)]
mod tests {
    use super::without_source_location;

    #[test]
    fn winit_errors_lose_their_source_location() {
        assert_eq!(
            without_source_location(
                "os error at /home/x/.cargo/registry/src/index/winit-0.30.13/src/platform_impl/linux/mod.rs:765: neither WAYLAND_DISPLAY nor DISPLAY is set"
            ),
            "neither WAYLAND_DISPLAY nor DISPLAY is set"
        );
        assert_eq!(
            without_source_location("the event loop was already created"),
            "the event loop was already created"
        );
    }
}
