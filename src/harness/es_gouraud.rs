//! A student's Gouraud vertex shader (`mygouraud.vert`) per vertex: the lit colour a vertex
//! carries to the fragment shader, held to the reference's bounds.
//!
//! The file, compiled as per-vertex kernels ([`crate::glsl::es::compile_vertex_kernels`]),
//! runs one random vertex per pixel of a full-screen draw: its object-space position, normal
//! and colour, a model matrix that moves, turns and stretches it (non-uniformly, so that the
//! normal matrix is not the model matrix), a view and a projection of their own, and the
//! lights, material and eye of [`crate::harness::lights`]'s cases. The colour it writes is held
//! to [`crate::reference::lights_bounds::gouraud_vertex_colour`] under either specular model,
//! as the Phong shaders are ([`crate::harness::es_shading`]).

use glam::{DMat4, DQuat, DVec3};

use crate::error::Result;
use crate::glsl::terms::Term;
use crate::gpu::Gpu;
use crate::harness::es_shading::{
    draw_in_halves, judge_by, judge_on_two_cores, EsKernel, EsVerdict, Judged, Tally, WIDTH,
};
use crate::harness::lights::{case_stream, LightsCase, CASE_WORDS};
use crate::harness::shading::Rng;
use crate::reference::interval::Interval;
use crate::reference::lights::{world_fragment, SpecularModel, Vertex};
use crate::reference::lights_bounds;
use crate::reference::ramp::Ramp;

/// One vertex: the lights, material and eye of `case` (whose fragment is the vertex in world
/// space, for the words of a failure), the vertex, and the view and projection the shader also
/// reads.
#[derive(Clone, Debug, PartialEq)]
pub struct GouraudCase {
    /// The lights, material and eye; its fragment is [`world_fragment`] of the vertex.
    pub case: LightsCase,
    /// The vertex and its model's matrices.
    pub vertex: Vertex,
    /// The view matrix, column-major.
    pub view: [[f32; 4]; 4],
    /// The projection matrix, column-major.
    pub projection: [[f32; 4]; 4],
}

impl GouraudCase {
    /// Writes the case's words in [`crate::glsl::es::translate::VERTEX_CASE_VEC4S`]'s layout:
    /// the lights case, the model, view, projection and normal matrices, then the position and
    /// normal attributes.
    pub fn write(&self, slot: &mut [u32]) {
        slot[..CASE_WORDS].copy_from_slice(&self.case.words());
        let mut at = CASE_WORDS;
        let v = &self.vertex;
        for m in [&v.model, &self.view, &self.projection, &v.normal_matrix] {
            for column in m {
                for x in column {
                    slot[at] = x.to_bits();
                    at += 1;
                }
            }
        }
        for attribute in [v.position, v.normal] {
            for (k, x) in attribute.iter().enumerate() {
                slot[at + k] = x.to_bits();
            }
            slot[at + 3] = 0;
            at += 4;
        }
    }

    /// The bounds of the colour the vertex carries, with the specular term by `model`.
    pub fn bounds(&self, model: SpecularModel) -> [Interval; 4] {
        let case = LightsCase {
            specular_model: model,
            ..self.case.clone()
        };
        lights_bounds::gouraud_vertex_colour(&case.lighting(), &self.vertex)
    }

    /// The case in words: the lights, material and eye, the vertex's attributes in object
    /// space, its model matrix, and where that puts it in world space.
    pub fn describe(&self) -> String {
        let v = |a: [f32; 3]| format!("({:.4}, {:.4}, {:.4})", a[0], a[1], a[2]);
        let (m, c) = (&self.vertex.model, self.vertex.colour);
        let rows: Vec<String> = (0..3)
            .map(|r| {
                format!(
                    "({:.4}, {:.4}, {:.4}, {:.4})",
                    m[0][r], m[1][r], m[2][r], m[3][r]
                )
            })
            .collect();
        format!(
            "{}; the vertex at {} with normal {} and colour ({:.4}, {:.4}, {:.4}, {:.4}) in object space, the model matrix's rows {} (the normal matrix its inverse transpose), which put it at {} with normal {} in world space",
            self.case.describe_lighting(),
            v(self.vertex.position),
            v(self.vertex.normal),
            c[0],
            c[1],
            c[2],
            c[3],
            rows.join(", "),
            v(self.case.fragment.position),
            v(self.case.fragment.normal),
        )
    }
}

/// `n` random vertices from `seed`: [`crate::harness::lights::random_cases`]'s lights, materials, eyes and world
/// fragments, each reached from object space through a model matrix of its own (a turn about a
/// random axis, a scale of 0.5 to 2 on each axis, a move of up to 1 on each), seen through a
/// random view and projection.
pub fn random_gouraud_cases(seed: u64, n: usize) -> Vec<GouraudCase> {
    let mut rng = Rng::new(seed ^ 0x6f75_7261_7564);
    let mut out = Vec::with_capacity(n);
    out.extend(case_stream(seed).take(n).map(|case| {
        let mut r = |lo: f64, hi: f64| lo + (hi - lo) * f64::from(rng.unit());
        let axis = DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0) + 1.5).normalize();
        let turn = DQuat::from_axis_angle(axis, r(-3.1, 3.1));
        let scale = DVec3::new(r(0.5, 2.0), r(0.5, 2.0), r(0.5, 2.0));
        let shift = DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0));
        let model = DMat4::from_scale_rotation_translation(scale, turn, shift);
        let inverse = model.inverse();
        let normal_matrix = inverse.transpose();
        // The object-space vertex whose world position and normal are the case's.
        let world = DVec3::from(case.fragment.position.map(f64::from));
        let normal = DVec3::from(case.fragment.normal.map(f64::from));
        let position = inverse.transform_point3(world);
        let object_normal = model.transpose().transform_vector3(normal);
        let eye = DVec3::new(r(-3.0, 3.0), r(-3.0, 3.0), r(2.0, 5.0));
        let view = DMat4::look_at_rh(eye, DVec3::ZERO, DVec3::Y);
        let projection = DMat4::perspective_rh_gl(r(0.5, 1.5), r(0.5, 2.0), 0.1, 100.0);
        let f32s = |m: DMat4| m.as_mat4().to_cols_array_2d();
        let vertex = Vertex {
            position: position.as_vec3().into(),
            normal: object_normal.as_vec3().into(),
            colour: case.fragment.colour,
            model: f32s(model),
            normal_matrix: f32s(normal_matrix),
        };
        GouraudCase {
            case: LightsCase {
                fragment: world_fragment(&vertex),
                ..case
            },
            vertex,
            view: f32s(view),
            projection: f32s(projection),
        }
    }));
    out
}

/// The term's Gouraud vertex shader `file` (`source`, read from `origin`) compiled as per-vertex
/// kernels ([`crate::glsl::es::compile_vertex_kernels`]) and their pipelines.
pub fn gouraud_kernel(
    gpu: &Gpu,
    term: &Term,
    file: &str,
    origin: &str,
    source: &str,
) -> Result<EsKernel> {
    let kernels = crate::glsl::es::compile_vertex_kernels(
        term,
        (file, origin, source),
        WIDTH,
        crate::glsl::es::VertexOutput::Colour,
    )?;
    EsKernel::new(gpu, &kernels)
}

/// Judges the Gouraud vertex shader `file`, compiled as `kernel` ([`gouraud_kernel`]), on `n`
/// random vertices of `seed` under both specular models, on both cores.
pub fn check_gouraud_vertex(
    kernel: &EsKernel,
    file: &str,
    seed: u64,
    n: usize,
) -> Result<EsVerdict> {
    // Drawn, and judged, in two halves on two cores, each kept where it was drawn.
    let halves: Vec<Vec<GouraudCase>> = draw_in_halves(seed, n, random_gouraud_cases);
    let first = halves[0].len();
    let case = |i: usize| {
        if i < first {
            &halves[0][i]
        } else {
            &halves[1][i - first]
        }
    };
    // No lookup in a vertex shader: the ramps are bound only because the layout has them.
    let ramp = Ramp::grey([0, 255]);
    let fill = |i: usize, slot: &mut [u32]| case(i).write(slot);
    let colours = kernel.run_with(n, &fill, (&ramp, &ramp))?;
    let pass = |full: bool| -> Tally {
        let mut tally = Tally::default();
        let mut from = 0;
        for half in &halves {
            let colours: Vec<Vec<[f32; 4]>> = colours
                .iter()
                .map(|c| c[from..from + half.len()].to_vec())
                .collect();
            from += half.len();
            tally.add(judge_on_two_cores(half, &colours, &|chunk, colours| {
                let judged = Judged {
                    bounds: &|c: &GouraudCase, m| c.bounds(m),
                    lights: &|c: &GouraudCase| c.case.count,
                    describe: &|c: &GouraudCase| c.describe(),
                };
                judge_by(chunk, colours, judged, full)
            }));
        }
        tally
    };
    Ok(Tally::of(pass).verdict(file))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scalar reference's colour of every random vertex lies in its bounds, and the object
    /// vertex reaches the world one through the model matrix.
    #[test]
    fn random_vertices_are_in_their_own_bounds() {
        for c in random_gouraud_cases(7, 2000) {
            for model in [SpecularModel::Reflection, SpecularModel::HalfVector] {
                let case = LightsCase {
                    specular_model: model,
                    ..c.case.clone()
                };
                let colour =
                    crate::reference::lights::gouraud_vertex_colour(&case.lighting(), &c.vertex);
                let b = c.bounds(model);
                for k in 0..4 {
                    assert!(
                        b[k].contains(colour[k]),
                        "{k}: {} not in {:?}",
                        colour[k],
                        b[k]
                    );
                }
            }
        }
    }
}
