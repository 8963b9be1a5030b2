//! The egui side panel and the key help.
//!
//! Every widget that a script may `click` is recorded by its label, with its centre in window
//! pixels, as it was drawn this frame.

use std::collections::HashMap;

use glam::Vec2;

use crate::assets::ramps::{RampRole, DIFFUSE_RAMPS, SPECULAR_RAMPS};
use crate::gpu::render::{OutlineStyle, Style};
use crate::viewer::catalog::Catalog;
use crate::viewer::state::ViewState;

/// The panel's width in points.
pub const PANEL_WIDTH: f32 = 230.0;

/// The keys and mouse bindings, as the help window lists them.
pub const HELP: &[(&str, &str)] = &[
    (
        "Left drag",
        "rotate like a trackball about the centre; let go while moving to spin",
    ),
    ("Right drag", "pan"),
    ("Wheel", "dolly in and out"),
    ("R", "reset the view"),
    ("S", "save a screenshot of the 3D view (PNG)"),
    ("H", "show or hide these keys"),
    ("Drop a file", "open an .obj model"),
];

/// The ramp settings the panel edits: the spec in use (a built-in name or a path) and the text
/// of each path field.
#[derive(Clone, Debug)]
pub struct RampSettings {
    /// The diffuse ramp in use.
    pub diffuse: String,
    /// The specular ramp in use.
    pub specular: String,
    /// The diffuse path field.
    pub diffuse_path: String,
    /// The specular path field.
    pub specular_path: String,
}

impl RampSettings {
    /// Settings for the ramps given on the command line; a path goes into its field too.
    pub fn new(diffuse: &str, specular: &str) -> Self {
        let field = |spec: &str, names: &[&str]| {
            if names.contains(&spec) {
                String::new()
            } else {
                spec.to_string()
            }
        };
        RampSettings {
            diffuse: diffuse.to_string(),
            specular: specular.to_string(),
            diffuse_path: field(diffuse, DIFFUSE_RAMPS),
            specular_path: field(specular, SPECULAR_RAMPS),
        }
    }
}

/// What the panel shows besides the state it edits.
#[derive(Clone, Debug, Default)]
pub struct Info {
    /// The adapter, one line.
    pub adapter: String,
    /// Mean time between frames drawn back to back, in seconds.
    pub frame_time: f64,
    /// How long the last frame took to draw and present, in seconds.
    pub draw_time: f64,
    /// Whether frames are being drawn back to back (the view moves or egui animates).
    pub animating: bool,
    /// Errors to show (shader, ramp, model, GPU).
    pub errors: Vec<String>,
    /// The last notice (a screenshot saved, a file reloaded).
    pub notice: String,
}

/// What the user asked for in the panel this frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Show model `i` of the catalog.
    SelectModel(usize),
    /// Use this ramp (a built-in name or a path) for the role.
    Ramp(RampRole, String),
    /// Save a screenshot.
    Screenshot,
}

/// The panel's results of one frame.
#[derive(Debug, Default)]
pub struct Output {
    /// Requests to carry out.
    pub actions: Vec<Action>,
    /// Label → centre in pixels of each clickable widget drawn.
    pub labels: HashMap<String, Vec2>,
    /// The panel's rectangle in pixels (min, max).
    pub panel: (Vec2, Vec2),
}

struct Recorder<'o> {
    out: &'o mut Output,
    pixels_per_point: f32,
}

impl Recorder<'_> {
    fn note(&mut self, label: &str, response: &egui::Response) -> bool {
        let c = response.rect.center();
        self.out.labels.insert(
            label.to_string(),
            Vec2::new(c.x, c.y) * self.pixels_per_point,
        );
        response.clicked()
    }
}

/// Builds the panel and the help window for one frame.
pub fn show(
    ui: &mut egui::Ui,
    state: &mut ViewState,
    catalog: &Catalog,
    ramps: &mut RampSettings,
    info: &Info,
) -> Output {
    let mut out = Output::default();
    let pixels_per_point = ui.ctx().pixels_per_point();
    let panel = egui::Panel::left("art-render-panel")
        .resizable(false)
        .exact_size(PANEL_WIDTH)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                let mut rec = Recorder {
                    out: &mut out,
                    pixels_per_point,
                };
                panel_contents(ui, &mut rec, state, catalog, ramps, info);
            });
        });
    let r = panel.response.rect;
    out.panel = (
        Vec2::new(r.min.x, r.min.y) * pixels_per_point,
        Vec2::new(r.max.x, r.max.y) * pixels_per_point,
    );
    let mut open = state.show_help;
    egui::Window::new("Keys")
        .open(&mut open)
        .resizable(false)
        .collapsible(false)
        .default_pos(egui::pos2(PANEL_WIDTH + 20.0, 20.0))
        .show(ui.ctx(), |ui| {
            egui::Grid::new("keys").striped(true).show(ui, |ui| {
                for (key, what) in HELP {
                    ui.strong(*key);
                    ui.label(*what);
                    ui.end_row();
                }
            });
        });
    state.show_help = open;
    out
}

fn panel_contents(
    ui: &mut egui::Ui,
    rec: &mut Recorder,
    state: &mut ViewState,
    catalog: &Catalog,
    ramps: &mut RampSettings,
    info: &Info,
) {
    ui.heading("Rendering Style");
    for (style, label) in [
        (Style::Phong, "Phong Shading"),
        (Style::Artsy, "Artsy Shading"),
    ] {
        let r = ui.add(egui::Button::selectable(state.style == style, label));
        if rec.note(label, &r) {
            state.style = style;
        }
    }
    let r = ui.checkbox(&mut state.outline, "Outline");
    rec.note("Outline", &r);
    ui.horizontal(|ui| {
        for (style, label) in [
            (OutlineStyle::Edges, "Edge Mesh"),
            (OutlineStyle::Inflated, "Inflated"),
        ] {
            let r = ui.add(egui::Button::selectable(
                state.outline_style == style,
                label,
            ));
            if rec.note(label, &r) {
                state.outline_style = style;
            }
        }
    });
    // The label goes above the slider: beside it, it would not fit the panel.
    ui.label("Thickness");
    ui.add(egui::Slider::new(&mut state.thickness, 0.0..=0.05).fixed_decimals(3));
    ui.separator();

    ui.heading("Model");
    for (i, entry) in catalog.entries().iter().enumerate() {
        let r = ui.add(egui::Button::selectable(state.selected == i, &entry.name));
        if rec.note(&entry.name, &r) && state.selected != i {
            rec.out.actions.push(Action::SelectModel(i));
        }
    }
    ui.separator();

    ui.heading("Ramps");
    for (role, title, names) in [
        (RampRole::Diffuse, "Diffuse ramp", DIFFUSE_RAMPS),
        (RampRole::Specular, "Specular ramp", SPECULAR_RAMPS),
    ] {
        let (current, path) = match role {
            RampRole::Diffuse => (&ramps.diffuse, &mut ramps.diffuse_path),
            RampRole::Specular => (&ramps.specular, &mut ramps.specular_path),
        };
        let shown = if names.contains(&current.as_str()) {
            current.clone()
        } else {
            "file".to_string()
        };
        let combo = egui::ComboBox::from_label(title)
            .selected_text(shown)
            .show_ui(ui, |ui| {
                for name in names {
                    let r = ui.add(egui::Button::selectable(current == name, *name));
                    if rec.note(name, &r) && current != name {
                        rec.out.actions.push(Action::Ramp(role, name.to_string()));
                    }
                }
            });
        rec.note(title, &combo.response);
        ui.horizontal(|ui| {
            ui.add(
                egui::TextEdit::singleline(path)
                    .hint_text("image path")
                    .desired_width(PANEL_WIDTH - 70.0),
            );
            let label = match role {
                RampRole::Diffuse => "Load diffuse",
                RampRole::Specular => "Load specular",
            };
            let r = ui.button("Load");
            if rec.note(label, &r) && !path.trim().is_empty() {
                rec.out
                    .actions
                    .push(Action::Ramp(role, path.trim().to_string()));
            }
        });
    }
    ui.separator();

    ui.heading("Light");
    ui.horizontal(|ui| {
        for (axis, v) in [
            ("x", &mut state.light.x),
            ("y", &mut state.light.y),
            ("z", &mut state.light.z),
        ] {
            ui.label(axis);
            ui.add(egui::DragValue::new(v).speed(0.05).range(-20.0..=20.0));
        }
    });
    ui.separator();

    ui.horizontal(|ui| {
        let r = ui.button("Reset View");
        if rec.note("Reset View", &r) {
            state.reset_view();
        }
        let r = ui.button("Screenshot");
        if rec.note("Screenshot", &r) {
            rec.out.actions.push(Action::Screenshot);
        }
        let r = ui.button("Keys");
        if rec.note("Keys", &r) {
            state.show_help = !state.show_help;
        }
    });
    ui.separator();

    let draw = format!("{:.1} ms to draw", info.draw_time * 1e3);
    if info.animating && info.frame_time > 0.0 {
        let fps = 1.0 / info.frame_time;
        ui.label(format!("{fps:.1} fps, {draw}"));
    } else {
        // An idle window draws only when something changes.
        ui.label(format!("idle, {draw}"));
    }
    ui.small(&info.adapter);
    for e in &info.errors {
        ui.colored_label(egui::Color32::from_rgb(255, 110, 110), e);
    }
    if !info.notice.is_empty() {
        ui.small(&info.notice);
    }
}
