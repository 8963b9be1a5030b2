// The lighting of the course since 2022 (WebGL2, GopherGfx): per-pixel Phong in world space
// with several point and directional lights, the specular term by the reflection vector or by
// the half vector. Mirrored by reference/src/lights.rs, function by function.
// illumination = sum over the first `count` lights of ka·Ia + max(n·l, 0)·kd·Id + spec·ks·Is

const MAX_LIGHTS: u32 = 8u;
const POINT_LIGHT: u32 = 0u;
const DIRECTIONAL_LIGHT: u32 = 1u;
const REFLECTION: u32 = 0u;
const HALF_VECTOR: u32 = 1u;

// One light: world-space position (for a directional light, the direction towards it), its
// kind, and its RGB intensities.
struct Light {
    position: vec3f,
    kind: u32,
    ambient: vec3f,
    diffuse: vec3f,
    specular: vec3f,
}

// The uniforms the lighting reads: the light arrays and how many are lights, the material, the
// camera's world-space position and the specular model.
struct Lighting {
    lights: array<Light, MAX_LIGHTS>,
    ka: vec3f,
    count: u32,
    kd: vec3f,
    shininess: f32,
    ks: vec3f,
    specular_model: u32,
    eye_position: vec3f,
}

// The direction towards the light.
fn light_vector(light: Light, position: vec3f) -> vec3f {
    if light.kind == DIRECTIONAL_LIGHT {
        return normalize(light.position);
    }
    return normalize(light.position - position);
}

// The direction towards the eye.
fn eye_vector(eye_position: vec3f, position: vec3f) -> vec3f {
    return normalize(eye_position - position);
}

// e·reflect(−l, n), or n·normalize(l + e).
fn specular_base(model: u32, n: vec3f, l: vec3f, e: vec3f) -> f32 {
    if model == HALF_VECTOR {
        return dot(n, normalize(l + e));
    }
    return dot(e, reflect(-l, n));
}

fn diffuse_intensity(n_dot_l: f32) -> f32 {
    return max(n_dot_l, 0.0);
}

// One light's share of the illumination, its diffuse and specular factors given.
fn light_share(lighting: Lighting, light: Light, diffuse: vec3f, specular: vec3f) -> vec3f {
    return lighting.ka * light.ambient + diffuse * lighting.kd * light.diffuse + specular * lighting.ks * light.specular;
}

// The Phong illumination of the first `count` lights at a world-space point with an
// interpolated normal (normalised again); specular_intensity is blinn_phong.wgsl's.
fn illumination(lighting: Lighting, position: vec3f, normal: vec3f) -> vec3f {
    let n = normalize(normal);
    let e = eye_vector(lighting.eye_position, position);
    var sum = vec3f(0.0);
    for (var i = 0u; i < min(lighting.count, MAX_LIGHTS); i++) {
        let light = lighting.lights[i];
        let l = light_vector(light, position);
        let diffuse = diffuse_intensity(dot(n, l));
        let specular = specular_intensity(specular_base(lighting.specular_model, n, l, e), lighting.shininess);
        sum += light_share(lighting, light, vec3f(diffuse), vec3f(specular));
    }
    return sum;
}

// The toon illumination: the diffuse ramp's colour at 0.5·(n·l) + 0.5 and the specular ramp's
// at the specular intensity in place of the two intensities (ramp.wgsl's lookups).
fn toon_illumination(lighting: Lighting, position: vec3f, normal: vec3f, diffuse_ramp: texture_2d<f32>, specular_ramp: texture_2d<f32>, ramp_sampler: sampler) -> vec3f {
    let n = normalize(normal);
    let e = eye_vector(lighting.eye_position, position);
    var sum = vec3f(0.0);
    for (var i = 0u; i < min(lighting.count, MAX_LIGHTS); i++) {
        let light = lighting.lights[i];
        let l = light_vector(light, position);
        let diffuse = sample_ramp(diffuse_ramp, ramp_sampler, diffuse_ramp_coord(dot(n, l)));
        let base = specular_base(lighting.specular_model, n, l, e);
        let specular = sample_ramp(specular_ramp, ramp_sampler, specular_ramp_coord(base, lighting.shininess));
        sum += light_share(lighting, light, diffuse, specular);
    }
    return sum;
}

// The vertex colour with its rgb times the illumination, times the texture where one is on.
fn fragment_colour(illumination: vec3f, vertex_colour: vec4f, use_texture: bool, texture: vec4f) -> vec4f {
    let c = vec4f(vertex_colour.rgb * illumination, vertex_colour.a);
    if use_texture {
        return c * texture;
    }
    return c;
}
