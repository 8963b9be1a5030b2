//! artrender's own normal mapping on every adapter: the vertex maths of `normal_map.wgsl`
//! (`k_tangent`) on normal.vert's 20,000 random vertices and the fragment's colour
//! (`k_normal_mapped`) on normal.frag's 100,000 random cases against the reference's bounds,
//! wrong variants that must fail and right ones written another way that must pass; and the
//! normal-mapped pipeline of a WebGL2 term's scene drawing a model with texture coordinates,
//! its normal map and texture read.

use crate::common;
use crate::gpu_test;

use common::mutant;

use artrender::assets::obj::parse_obj_str;
use artrender::gpu::render::{FrameRequest, OutlineStyle, Renderer, Style};
use artrender::gpu::shaders::{ShaderFile, ShaderSources};
use artrender::gpu::Gpu;
use artrender::harness::es_render::scene_named;
use artrender::harness::normal_map::{check_normal_mapped, check_tangents};
use artrender::reference::mesh::Mesh;
use artrender::reference::normal_map::TangentBy;
use image::RgbaImage;

/// Vertices a run.
const VERTICES: usize = 20_000;

fn right_vertex_maths_passes(gpu: &Gpu) {
    let v = check_tangents(gpu, &ShaderSources::builtin(), 7, VERTICES).expect("kernel runs");
    assert_eq!(v.by, Some(TangentBy::Model), "{:?}", v.failure);
    for (what, from, to, by) in [
        (
            "the tangent by the normal matrix",
            "return normalize((f.model * vec4f(tangent, 0.0)).xyz);",
            "return normalize((f.normal_matrix * vec4f(tangent, 0.0)).xyz);",
            TangentBy::NormalMatrix,
        ),
        (
            "a row-vector product",
            "return rows * x;",
            "return x * transpose(rows);",
            TangentBy::Model,
        ),
    ] {
        let sources = mutant(ShaderFile::NormalMap, from, to);
        let v = check_tangents(gpu, &sources, 8, VERTICES).expect("kernel runs");
        assert_eq!(v.by, Some(by), "{what}: {:?}", v.failure);
    }
}

fn wrong_vertex_maths_fails(gpu: &Gpu) {
    for (what, from, to) in [
        (
            "no Gram-Schmidt",
            "return normalize(t - dot(t, n) * n);",
            "return t;",
        ),
        (
            "the TBN matrix not transposed",
            "return transpose(mat3x3f(t, cross(n, t), n));",
            "return mat3x3f(t, cross(n, t), n);",
        ),
        ("the bitangent reversed", "cross(n, t)", "cross(t, n)"),
        (
            "the normal by the model matrix",
            "(f.normal_matrix * vec4f(normal, 0.0))",
            "(f.model * vec4f(normal, 0.0))",
        ),
    ] {
        let sources = mutant(ShaderFile::NormalMap, from, to);
        let v = check_tangents(gpu, &sources, 9, VERTICES).expect("kernel runs");
        eprintln!("{what}: {} of {VERTICES} vertices fail", v.failing);
        assert_eq!(v.by, None, "{what} passed");
        assert!(v.failing > 100, "{what}: {}", v.failing);
    }
}

/// A sphere of radius 0.5 with texture coordinates (u around, v down), as an OBJ file gives
/// them: its seam's vertices apart.
fn uv_sphere() -> Mesh {
    parse_obj_str(&uv_sphere_obj(), std::path::Path::new("uv-sphere.obj")).expect("a valid OBJ")
}

/// [`uv_sphere`]'s OBJ text.
pub(crate) fn uv_sphere_obj() -> String {
    let (slices, stacks) = (32, 16);
    let mut text = String::new();
    for i in 0..=stacks {
        let theta = std::f32::consts::PI * i as f32 / stacks as f32;
        for j in 0..=slices {
            let phi = std::f32::consts::TAU * j as f32 / slices as f32;
            let n = [
                theta.sin() * phi.cos(),
                theta.cos(),
                -theta.sin() * phi.sin(),
            ];
            text += &format!("v {} {} {}\n", n[0] / 2.0, n[1] / 2.0, n[2] / 2.0);
            text += &format!("vn {} {} {}\n", n[0], n[1], n[2]);
            text += &format!(
                "vt {} {}\n",
                j as f32 / slices as f32,
                i as f32 / stacks as f32
            );
        }
    }
    let at = |i: u32, j: u32| i * (slices + 1) + j + 1;
    for i in 0..stacks {
        for j in 0..slices {
            let [a, b, c, d] = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
            text += &format!("f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}\n");
            text += &format!("f {a}/{a}/{a} {c}/{c}/{c} {d}/{d}/{d}\n");
        }
    }
    text
}

/// A normal map of bumps: normals tilted up to 37° in x and y.
pub(crate) fn bumps() -> RgbaImage {
    RgbaImage::from_fn(64, 64, |x, y| {
        let tilt = |k: u32| 0.6 * (std::f32::consts::TAU * k as f32 / 16.0).sin();
        let (nx, ny) = (tilt(x), tilt(y));
        let nz = (1.0 - nx * nx - ny * ny).sqrt();
        let byte = |c: f32| ((c * 0.5 + 0.5) * 255.0).round() as u8;
        image::Rgba([byte(nx), byte(ny), byte(nz), 255])
    })
}

fn normal_mapped_frames(gpu: &Gpu) {
    let renderer = Renderer::new(gpu, &ShaderSources::builtin()).expect("pipelines");
    let mesh = uv_sphere();
    let model = renderer.upload_model(&mesh);
    let ramps = renderer.upload_ramps(
        &artrender::assets::ramps::builtin_ramp(
            artrender::assets::ramps::RampRole::Diffuse,
            "toon",
        )
        .unwrap(),
        &artrender::assets::ramps::builtin_ramp(
            artrender::assets::ramps::RampRole::Specular,
            "toon",
        )
        .unwrap(),
    );
    let scene = scene_named("fall-2022").expect("the term's scene").scene;
    let draw = |normal_map: Option<&RgbaImage>, texture: Option<&RgbaImage>| {
        let maps = renderer.upload_maps(normal_map, texture);
        let req = FrameRequest {
            style: Style::Phong,
            outline: Some(OutlineStyle::Inflated),
            width: 320,
            height: 240,
            scene: &scene,
            maps: Some(&maps),
        };
        renderer.render(&model, &ramps, &req).expect("frame")
    };
    let plain = draw(None, None);
    let background = *plain.get_pixel(0, 0);
    let covered = plain.pixels().filter(|p| **p != background).count();
    assert!(covered > 5000, "{covered} pixels drawn");
    // A white texture multiplies every colour by 1, exactly.
    let white = RgbaImage::from_pixel(4, 4, image::Rgba([255; 4]));
    assert!(
        draw(None, Some(&white)) == plain,
        "a white texture changed the frame"
    );
    // A grey one darkens every lit pixel; the normal map moves most of them.
    let grey = RgbaImage::from_pixel(4, 4, image::Rgba([128, 128, 128, 255]));
    let darker = draw(None, Some(&grey));
    let (bumped, both) = (draw(Some(&bumps()), None), (&darker, &plain));
    let changed =
        |a: &RgbaImage, b: &RgbaImage| a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    assert!(
        changed(both.0, both.1) > covered / 2,
        "the texture is not read"
    );
    assert!(
        changed(&bumped, &plain) > covered / 2,
        "the normal map is not read"
    );
    // Without texture coordinates, no normal mapping: said, not drawn.
    let unmapped = renderer.upload_model(&artrender::assets::models::builtin("sphere").unwrap());
    let maps = renderer.upload_maps(None, None);
    let req = FrameRequest {
        style: Style::Phong,
        outline: None,
        width: 32,
        height: 32,
        scene: &scene,
        maps: Some(&maps),
    };
    let e = renderer.render(&unmapped, &ramps, &req).unwrap_err();
    assert!(e.to_string().contains("no texture coordinates"), "{e}");
}

fn fragment_colour_holds(gpu: &Gpu) {
    let o = check_normal_mapped(gpu, &ShaderSources::builtin(), 3, 100_000).expect("kernel runs");
    assert_eq!(o.failing, 0, "{:?}", o.first);
    // Written another way: the remapping as (t − 0.5)·2.
    let sources = mutant(
        ShaderFile::NormalMap,
        "return texel * 2.0 - 1.0;",
        "return (texel - 0.5) * 2.0;",
    );
    let o = check_normal_mapped(gpu, &sources, 4, 100_000).expect("kernel runs");
    assert_eq!(o.failing, 0, "(t − 0.5)·2: {:?}", o.first);
    let choice = "let n = select(vec3f(0.0, 0.0, 1.0), mapped_normal(texel.rgb), use_normal_map);";
    let lit = "return fragment_colour(illumination(lighting, position, n), colour, use_texture, texture);";
    for (what, from, to) in [
        ("not remapped", "return texel * 2.0 - 1.0;", "return texel;"),
        ("the map ignored", choice, "let n = vec3f(0.0, 0.0, 1.0);"),
        (
            "the map always on",
            choice,
            "let n = mapped_normal(texel.rgb);",
        ),
        (
            "the texture dropped",
            lit,
            "return fragment_colour(illumination(lighting, position, n), colour, false, texture);",
        ),
    ] {
        let sources = mutant(ShaderFile::NormalMap, from, to);
        let o = check_normal_mapped(gpu, &sources, 5, 20_000).expect("kernel runs");
        eprintln!("{what}: {} of 20000 cases fail", o.failing);
        assert!(o.failing > 100, "{what}: {}", o.failing);
    }
}

gpu_test!(normal_mapped_colour_holds, super::fragment_colour_holds);
gpu_test!(
    normal_map_vertex_maths_passes,
    super::right_vertex_maths_passes
);
gpu_test!(
    normal_map_wrong_vertex_maths_fails,
    super::wrong_vertex_maths_fails
);
gpu_test!(
    normal_mapped_frames_read_their_maps,
    super::normal_mapped_frames
);
