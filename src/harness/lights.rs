//! The WebGL2 course's lighting on the GPU against the reference: `k_lights`
//! (`shaders/lights_kernel.wgsl`) runs `shaders/lights.wgsl` on a buffer of random cases, and
//! each case's Phong and toon colours are held against the bounds of
//! `reference/src/lights_bounds.rs`.
//!
//! The cases vary every input the lighting reads: 1 to 8 lights of an array of 8 (the rest
//! must be ignored), point and directional, some hidden (zero intensities), their positions
//! and RGB intensities (diffuse and specular apart in half of them), the material, the
//! camera's position, the specular model (reflection or half vector), the fragment's
//! position, normal (not unit) and vertex colour, and a texture colour on or off. Inputs the lighting leaves undefined are kept out, as the
//! reference's preconditions say: no zero normal, no light or eye at the point, no l + e = 0.

use glam::Vec3;

use crate::error::Result;
use crate::gpu::program::compile;
use crate::gpu::readback::read_buffer;
use crate::gpu::shaders::{Module, ShaderSources};
use crate::gpu::Gpu;
use crate::harness::shading::Rng;
use crate::reference::interval::Interval;
use crate::reference::lights::{
    Fragment, Light, LightKind, Lighting, Material, SpecularModel, LIGHTING_WORDS, MAX_LIGHTS,
};
use crate::reference::lights_bounds;
use crate::reference::ramp::Ramp;
use crate::reference::scene::WorldLighting;
use crate::reference::slips::holds;

/// One case: the uniforms, the fragment's interpolated inputs and the texture's colour there.
#[derive(Clone, Debug, PartialEq)]
pub struct LightsCase {
    /// The light arrays (of [`MAX_LIGHTS`]).
    pub lights: [Light; MAX_LIGHTS],
    /// `numLights`.
    pub count: usize,
    /// The material.
    pub material: Material,
    /// The camera's world-space position.
    pub eye_position: [f32; 3],
    /// The specular model.
    pub specular_model: SpecularModel,
    /// The fragment.
    pub fragment: Fragment,
    /// The texture's colour, where a texture is on.
    pub texture: Option<[f32; 4]>,
}

/// The size of one case in `shaders/lights_kernel.wgsl`'s layout, in 32-bit words.
pub const CASE_WORDS: usize = 164;

impl LightsCase {
    /// The case as the reference reads it.
    pub fn lighting(&self) -> Lighting<'_> {
        Lighting {
            lights: &self.lights,
            count: self.count,
            material: self.material,
            eye_position: self.eye_position,
            specular_model: self.specular_model,
        }
    }

    /// The case in the kernel's layout (`LightsCase` of `shaders/lights_kernel.wgsl`: each
    /// `vec3f` padded to 16 bytes, with the `u32` or `f32` that follows it in the padding).
    pub fn words(&self) -> [u32; CASE_WORDS] {
        let mut w = [0u32; CASE_WORDS];
        w[..LIGHTING_WORDS].copy_from_slice(&self.lighting().words());
        let mut put = |at: usize, v: &[f32]| {
            for (k, x) in v.iter().enumerate() {
                w[at + k] = x.to_bits();
            }
        };
        put(148, &self.fragment.position);
        put(152, &self.fragment.normal);
        put(156, &self.fragment.colour);
        put(160, &self.texture.unwrap_or([1.0; 4]));
        w[144] = u32::from(self.texture.is_some());
        w
    }

    /// The texture's colour as the bounds take it.
    fn texture_bounds(&self) -> Option<[Interval; 4]> {
        self.texture.map(|t| t.map(Interval::point))
    }

    /// The reference's bounds of the Phong colour, per channel (RGBA).
    pub fn bounds(&self) -> [Interval; 4] {
        lights_bounds::phong(&self.lighting(), &self.fragment, self.texture_bounds())
    }

    /// The reference's bounds of the toon colour, per channel (RGBA), on a sampler with
    /// `sub_texel_bits`.
    pub fn toon_bounds(&self, ramps: (&Ramp, &Ramp), sub_texel_bits: u32) -> [Interval; 4] {
        lights_bounds::toon(
            &self.lighting(),
            &self.fragment,
            ramps.0,
            ramps.1,
            sub_texel_bits,
            self.texture_bounds(),
        )
    }

    /// The case in words, for a failure.
    pub fn describe(&self) -> String {
        self.describe_with(true)
    }

    /// The case in words; `model` says whether to name the specular model (an input of
    /// `k_lights`, not of a student's file, which chooses its own).
    pub fn describe_with(&self, model: bool) -> String {
        let v = |a: [f32; 3]| format!("({:.4}, {:.4}, {:.4})", a[0], a[1], a[2]);
        format!(
            "{}; {}the fragment at {}, normal {}, colour ({:.4}, {:.4}, {:.4}, {:.4}); {}",
            self.describe_lighting(),
            match (model, self.specular_model) {
                (false, _) => "",
                (true, SpecularModel::Reflection) => "specular by the reflection vector; ",
                (true, SpecularModel::HalfVector) => "specular by the half vector; ",
            },
            v(self.fragment.position),
            v(self.fragment.normal),
            self.fragment.colour[0],
            self.fragment.colour[1],
            self.fragment.colour[2],
            self.fragment.colour[3],
            match self.texture {
                Some(t) => format!(
                    "texture ({:.4}, {:.4}, {:.4}, {:.4})",
                    t[0], t[1], t[2], t[3]
                ),
                None => "no texture".into(),
            },
        )
    }

    /// The lights, the material and the eye in words.
    pub fn describe_lighting(&self) -> String {
        let v = |a: [f32; 3]| format!("({:.4}, {:.4}, {:.4})", a[0], a[1], a[2]);
        let lights: Vec<String> = self.lights[..self.count]
            .iter()
            .map(|l| {
                format!(
                    "{} {} with ambient {}, diffuse {}, specular {}",
                    match l.kind {
                        LightKind::Point => "point light at",
                        LightKind::Directional => "directional light towards",
                    },
                    v(l.position),
                    v(l.ambient),
                    v(l.diffuse),
                    v(l.specular)
                )
            })
            .collect();
        format!(
            "{}: {}; ka {}, kd {}, ks {}, shininess {:.3}; eye at {}",
            if self.count == 1 {
                "1 light".to_string()
            } else {
                format!("{} lights", self.count)
            },
            lights.join("; "),
            v(self.material.ambient),
            v(self.material.diffuse),
            v(self.material.specular),
            self.material.shininess,
            v(self.eye_position),
        )
    }
}

/// `n` random cases from `seed` (see the module's comment for what varies).
pub fn random_cases(seed: u64, n: usize) -> Vec<LightsCase> {
    let mut out = Vec::with_capacity(n);
    out.extend(case_stream(seed).take(n));
    out
}

/// The random cases of `seed`, one after another: [`random_cases`]`(seed, n)` is its first `n`.
pub fn case_stream(seed: u64) -> impl Iterator<Item = LightsCase> {
    let mut rng = Rng::new(seed ^ 0x11_6475);
    std::iter::from_fn(move || loop {
        let mut u = || rng.unit();
        let mut r = |lo: f32, hi: f32| lo + (hi - lo) * u();
        let position = [r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)];
        let mut lights = [Light::ambient([0.0; 3]); MAX_LIGHTS];
        for light in &mut lights {
            let at = [r(-4.0, 4.0), r(-4.0, 4.0), r(-4.0, 4.0)];
            let mut l = if r(0.0, 1.0) < 0.5 {
                Light::point(at, [r(0.0, 1.0), r(0.0, 1.0), r(0.0, 1.0)])
            } else {
                Light::directional(at, [r(0.0, 1.0), r(0.0, 1.0), r(0.0, 1.0)])
            };
            l.ambient = [r(0.0, 0.3), r(0.0, 0.3), r(0.0, 0.3)];
            // GopherGfx's lights have equal diffuse and specular intensities, but the two are
            // uniforms of their own: half the lights hold them apart.
            if r(0.0, 1.0) < 0.5 {
                l.specular = [r(0.0, 1.0), r(0.0, 1.0), r(0.0, 1.0)];
            }
            if r(0.0, 1.0) < 0.15 {
                l = l.hidden();
            }
            *light = l;
        }
        let count = 1 + (r(0.0, 1.0) * MAX_LIGHTS as f32) as usize % MAX_LIGHTS;
        let case = LightsCase {
            lights,
            count,
            material: Material {
                ambient: [r(0.0, 1.0), r(0.0, 1.0), r(0.0, 1.0)],
                diffuse: [r(0.0, 1.0), r(0.0, 1.0), r(0.0, 1.0)],
                specular: [r(0.0, 1.0), r(0.0, 1.0), r(0.0, 1.0)],
                shininess: r(1.0, 100.0),
            },
            eye_position: [r(-5.0, 5.0), r(-5.0, 5.0), r(2.0, 6.0)],
            specular_model: if r(0.0, 1.0) < 0.5 {
                SpecularModel::Reflection
            } else {
                SpecularModel::HalfVector
            },
            fragment: Fragment {
                position,
                normal: [r(-1.5, 1.5), r(-1.5, 1.5), r(-1.5, 1.5)],
                colour: [r(0.0, 1.0), r(0.0, 1.0), r(0.0, 1.0), r(0.5, 1.0)],
            },
            texture: (r(0.0, 1.0) < 0.5)
                .then(|| [r(0.0, 1.0), r(0.0, 1.0), r(0.0, 1.0), r(0.5, 1.0)]),
        };
        if well_defined(&case) {
            return Some(case);
        }
    })
}

/// Random WebGL2 lighting for whole frames: the lights, material and specular model of the
/// cases of `seed`, the lights moved out to 3–5 from the origin (point lights beyond the
/// models, however they are scaled and moved; directional lights unchanged in direction).
pub fn random_world_lighting(seed: u64, n: usize) -> Vec<WorldLighting> {
    random_cases(seed, n)
        .into_iter()
        .map(|case| {
            let mut lights = case.lights;
            for (k, l) in lights.iter_mut().enumerate() {
                let p = Vec3::from(l.position);
                let out = 3.0 + (k % 3) as f32;
                l.position = (p.try_normalize().unwrap_or(Vec3::Y) * out).to_array();
            }
            WorldLighting {
                lights,
                count: case.count,
                material: case.material,
                specular_model: case.specular_model,
            }
        })
        .collect()
}

/// The reference's preconditions, with room: the normal, each light vector, the eye vector and
/// each l + e far from zero.
fn well_defined(c: &LightsCase) -> bool {
    let p = Vec3::from(c.fragment.position);
    let e = Vec3::from(c.eye_position) - p;
    if Vec3::from(c.fragment.normal).length() < 0.1 || e.length() < 0.1 {
        return false;
    }
    c.lights[..c.count].iter().all(|l| {
        let to = match l.kind {
            LightKind::Point => Vec3::from(l.position) - p,
            LightKind::Directional => Vec3::from(l.position),
        };
        to.length() > 0.1 && (to.normalize() + e.normalize()).length() > 0.01
    })
}

/// Runs `k_lights` of `sources` on `cases` with the ramps `(diffuse, specular)`: each case's
/// Phong and toon colours (RGBA).
pub fn run_lights(
    gpu: &Gpu,
    sources: &ShaderSources,
    ramps: (&Ramp, &Ramp),
    cases: &[LightsCase],
) -> Result<Vec<([f32; 4], [f32; 4])>> {
    let module = compile(gpu, sources, Module::LightsKernel)?;
    let words: Vec<u32> = cases.iter().flat_map(|c| c.words()).collect();
    let bytes = dispatch(
        gpu,
        (&module, "k_lights"),
        (&words, cases.len()),
        (cases.len() * 32) as u64,
        Some(ramps),
    )?;
    Ok(bytemuck::cast_slice::<u8, f32>(&bytes)
        .chunks_exact(8)
        .map(|c| ([c[0], c[1], c[2], c[3]], [c[4], c[5], c[6], c[7]]))
        .collect())
}

/// Runs the compute kernel `entry` of `module` once for each of `invocations` records of
/// `input` (group 0, binding 0), with `output_bytes` of results (binding 1) and, where given,
/// the ramps in group 1 (diffuse, specular, sampler); returns the results' bytes.
pub(crate) fn dispatch(
    gpu: &Gpu,
    (module, entry): (&wgpu::ShaderModule, &str),
    (input, invocations): (&[u32], usize),
    output_bytes: u64,
    ramps: Option<(&Ramp, &Ramp)>,
) -> Result<Vec<u8>> {
    use crate::gpu::resources::{ramp_bind_group, ramp_sampler, ramp_texture};
    use wgpu::util::DeviceExt;
    let device = &gpu.device;
    let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(entry),
        contents: bytemuck::cast_slice(input),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("kernel results"),
        size: output_bytes,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: None,
        module,
        entry_point: Some(entry),
        compilation_options: Default::default(),
        cache: None,
    });
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(entry),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: input.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: output.as_entire_binding(),
            },
        ],
    });
    let ramps = ramps.map(|(d, s)| {
        let (diffuse, specular) = (ramp_texture(gpu, d), ramp_texture(gpu, s));
        ramp_bind_group(
            device,
            &pipeline.get_bind_group_layout(1),
            &diffuse,
            &specular,
            &ramp_sampler(device),
        )
    });
    let read = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("kernel readback"),
        size: output_bytes,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind, &[]);
        if let Some(ramps) = &ramps {
            pass.set_bind_group(1, ramps, &[]);
        }
        pass.dispatch_workgroups(invocations.div_ceil(64) as u32, 1, 1);
    }
    encoder.copy_buffer_to_buffer(&output, 0, &read, 0, output_bytes);
    gpu.submit([encoder.finish()]);
    read_buffer(gpu, &read)
}

/// What one run of the check found.
#[derive(Clone, Debug, PartialEq)]
pub struct LightsOutcome {
    /// Cases judged.
    pub checked: usize,
    /// The failing cases, each in words (channel, GPU value, bounds, the case).
    pub failures: Vec<String>,
}

/// Runs `n` random cases of `seed` through `k_lights` with the ramps `(diffuse, specular)`
/// and judges each channel of both colours against the reference's bounds.
pub fn check_lights(
    gpu: &Gpu,
    sources: &ShaderSources,
    ramps: (&Ramp, &Ramp),
    seed: u64,
    n: usize,
) -> Result<LightsOutcome> {
    let bits = crate::harness::sub_texel_bits(&gpu.info);
    let cases = random_cases(seed, n);
    let results = run_lights(gpu, sources, ramps, &cases)?;
    let mut failures = Vec::new();
    for (case, (phong, toon)) in cases.iter().zip(&results) {
        for (colour, gpu_colour, bounds) in [
            ("Phong", phong, case.bounds()),
            ("toon", toon, case.toon_bounds(ramps, bits)),
        ] {
            if let Some(k) = (0..4).find(|&k| !holds(bounds[k], gpu_colour[k])) {
                failures.push(format!(
                    "the {colour} colour's {} channel: the GPU gave {}, allowed {} to {}; at {}",
                    ["red", "green", "blue", "alpha"][k],
                    gpu_colour[k],
                    bounds[k].lo,
                    bounds[k].hi,
                    case.describe()
                ));
            }
        }
    }
    Ok(LightsOutcome {
        checked: cases.len(),
        failures,
    })
}
