//! The handout's five stages on every adapter: they render, the toon stage shows the course's
//! toon colours, the standard ramps reproduce Blinn-Phong, and the outline stage adds a black
//! rim.

use crate::gpu_test;

use artrender::assets::models::builtin;
use artrender::gpu::render::Renderer;
use artrender::gpu::shaders::ShaderSources;
use artrender::gpu::Gpu;
use artrender::reference::scene::{rgb, Scene};
use artrender::stages::{render_stage, STAGES};
use glam::Vec3;
use image::RgbaImage;

const W: u32 = 512;
const H: u32 = 384;

fn stages(gpu: &Gpu) -> Vec<RgbaImage> {
    let renderer = Renderer::new(gpu, &ShaderSources::builtin()).expect("pipelines");
    let model = renderer.upload_model(&builtin("sphere").unwrap());
    let scene = Scene::course_default();
    STAGES
        .iter()
        .map(|s| render_stage(&renderer, &model, &scene, s, W, H).expect("stage renders"))
        .collect()
}

/// Whether a pixel is the clear colour: 0.7 · 255 = 178.5 written to an 8-bit unorm target,
/// which may round either way (verification.md, "Output"). No shaded sphere pixel is grey.
fn is_background(p: &[u8]) -> bool {
    let c = Scene::course_default().clear_color;
    (0..3).all(|i| (p[i] as f32 - c[i] * 255.0).abs() <= 1.0)
}

fn object_pixels(img: &RgbaImage) -> Vec<[u8; 3]> {
    img.pixels()
        .filter(|p| !is_background(&p.0))
        .map(|p| [p.0[0], p.0[1], p.0[2]])
        .collect()
}

/// The toon colours: ka·Ia + kd·Id·d + ks·Is·s for the diffuse levels d and specular levels s
/// of the toon ramps, clamped and scaled to 8 bits (the renderer's unorm target).
fn toon_colour(d: f32, s: f32) -> [f32; 3] {
    let m = Scene::course_default().shading();
    let c = rgb(m.ka) * rgb(m.ia) + rgb(m.kd) * rgb(m.id) * d + rgb(m.ks) * rgb(m.is) * s;
    (c.min(Vec3::ONE) * 255.0).to_array()
}

fn near(p: [u8; 3], c: [f32; 3]) -> bool {
    // ±1: unorm rounding of the GPU's value, either way (verification.md, "Output").
    (0..3).all(|i| (p[i] as f32 - c[i]).abs() <= 1.0)
}

fn between(p: [u8; 3], a: [f32; 3], b: [f32; 3]) -> bool {
    (0..3).all(|i| {
        let (lo, hi) = (a[i].min(b[i]), a[i].max(b[i]));
        p[i] as f32 >= lo - 1.0 && p[i] as f32 <= hi + 1.0
    })
}

const DIFFUSE_LEVELS: [f32; 3] = [0.0, 152.0 / 255.0, 1.0];
const SPECULAR_LEVELS: [f32; 2] = [0.0, 1.0];

fn check_stages(gpu: &Gpu) {
    let imgs = stages(gpu);
    let sphere = object_pixels(&imgs[0]);
    // The sphere of radius 0.5 at distance 3 with a 30° field of view spans about 0.63 of the
    // half-height: at least 0.9 × π·(0.6 · 192)² pixels.
    assert!(
        sphere.len() > 37_000,
        "stage 1 shows the sphere: {} pixels",
        sphere.len()
    );
    assert!(sphere.iter().all(|p| *p == [0, 0, 0]), "stage 1 is black");

    // Stage 4: toon colours, or filtered band borders between two neighbouring colours.
    let toon: Vec<[f32; 3]> = DIFFUSE_LEVELS
        .iter()
        .flat_map(|d| SPECULAR_LEVELS.iter().map(move |s| toon_colour(*d, *s)))
        .collect();
    let pixels = object_pixels(&imgs[3]);
    let exact = pixels
        .iter()
        .filter(|p| toon.iter().any(|c| near(**p, *c)))
        .count();
    let share = exact as f64 / pixels.len() as f64;
    assert!(
        share >= 0.98,
        "stage 4: {:.2} % of the sphere in toon colours",
        share * 100.0
    );
    // Neighbours: adjacent diffuse bands with the same specular, or a band with and without
    // the specular disc.
    let mut neighbours = Vec::new();
    for s in SPECULAR_LEVELS {
        for w in DIFFUSE_LEVELS.windows(2) {
            neighbours.push((toon_colour(w[0], s), toon_colour(w[1], s)));
        }
    }
    for d in DIFFUSE_LEVELS {
        neighbours.push((toon_colour(d, 0.0), toon_colour(d, 1.0)));
    }
    for p in &pixels {
        assert!(
            toon.iter().any(|c| near(*p, *c))
                || neighbours.iter().any(|(a, b)| between(*p, *a, *b)),
            "stage 4 pixel {p:?} is neither a toon colour nor between two neighbouring ones"
        );
    }
    // The toon specular disc is there and so are all three bands.
    for (d, s) in [(0.0, 0.0), (152.0 / 255.0, 0.0), (1.0, 0.0), (1.0, 1.0)] {
        let c = toon_colour(d, s);
        assert!(
            pixels.iter().any(|p| near(*p, c)),
            "stage 4 lacks the colour {c:?}"
        );
    }

    // Stage 2 against stage 3: the standard ramps reproduce Blinn-Phong. 2/255: each standard
    // ramp holds its term within 1/255 (see tests/suite/ramp.rs), weighted by kd·Id ≤ 0.7 and
    // ks·Is ≤ 0.6, plus unorm rounding of each image, within ±1 either way.
    for (a, b) in imgs[1].pixels().zip(imgs[2].pixels()) {
        for i in 0..3 {
            let d = (a.0[i] as i32 - b.0[i] as i32).abs();
            assert!(
                d <= 2,
                "stage 2 {:?} and stage 3 {:?} differ by {d}",
                a.0,
                b.0
            );
        }
    }

    // Stage 5: black outline pixels that stage 4 lacks, all around the rim.
    let (cx, cy) = (W as f32 / 2.0, H as f32 / 2.0);
    let rim = 0.631 * H as f32 / 2.0; // tan(asin(0.5 / 3)) / tan(15°) of the half-height
    let mut angles = [false; 360];
    let mut black = 0;
    for (x, y, p) in imgs[4].enumerate_pixels() {
        if p.0[..3] == [0, 0, 0] {
            assert_ne!(
                imgs[3].get_pixel(x, y).0[..3],
                [0, 0, 0],
                "stage 4 has no black"
            );
            let (dx, dy) = (x as f32 + 0.5 - cx, y as f32 + 0.5 - cy);
            let r = (dx * dx + dy * dy).sqrt();
            assert!(
                (r - rim).abs() < 0.1 * rim,
                "black pixel ({x}, {y}) at radius {r}, rim at {rim}"
            );
            angles[(dy.atan2(dx).to_degrees().rem_euclid(360.0)) as usize % 360] = true;
            black += 1;
        }
    }
    let covered = angles.iter().filter(|a| **a).count();
    assert!(
        black > 500 && covered == 360,
        "stage 5 outline: {black} pixels, {covered}/360 degrees"
    );
}

gpu_test!(five_stages, super::check_stages);
