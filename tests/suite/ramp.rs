//! Reference properties of the built-in ramps: the standard ramps reproduce plain Blinn-Phong,
//! the toon ramp has exactly three diffuse levels away from its band borders.

use artrender::assets::ramps::{builtin_ramp, RampRole};
use artrender::reference::blinn_phong::{blinn_phong, lighting_terms, specular_intensity};
use artrender::reference::ramp::{
    artsy, diffuse_ramp_coord, sample_ramp, specular_ramp_coord, Ramp,
};
use artrender::reference::scene::{rgb, Scene};
use glam::Vec3;
use proptest::prelude::*;

fn ramp(role: RampRole, name: &str) -> Ramp {
    builtin_ramp(role, name).unwrap()
}

/// 1/255: each standard ramp's texels hold their term rounded to 8 bits (≤ 0.5/255), linear
/// interpolation of a linear function adds nothing, and where the lookup clamps at the last
/// texel centre the term moves by at most 1/256 more; 0.5/255 + 1/256 < 1/255 + f32 rounding.
const RAMP_TERM_BOUND: f32 = 1.0 / 255.0 + 1e-6;

fn unit() -> impl Strategy<Value = Vec3> {
    (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0)
        .prop_filter("non-zero", |(x, y, z)| x * x + y * y + z * z > 1e-3)
        .prop_map(|(x, y, z)| Vec3::new(x, y, z).normalize())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    #[test]
    fn standard_diffuse_ramp_reproduces_max_n_dot_l(n_dot_l in -1.0f32..=1.0) {
        let d = sample_ramp(&ramp(RampRole::Diffuse, "standard"), diffuse_ramp_coord(n_dot_l));
        prop_assert!((d.x - n_dot_l.max(0.0)).abs() <= RAMP_TERM_BOUND, "{} vs {}", d.x, n_dot_l);
    }

    #[test]
    fn standard_specular_ramp_reproduces_the_specular_term(h_dot_n in -1.0f32..=1.0, s in 1.0f32..1000.0) {
        let v = sample_ramp(&ramp(RampRole::Specular, "standard"), specular_ramp_coord(h_dot_n, s));
        prop_assert!((v.x - specular_intensity(h_dot_n, s)).abs() <= RAMP_TERM_BOUND);
    }

    #[test]
    fn standard_ramps_reproduce_blinn_phong(n in unit(), l in unit(), p in (-0.5f32..0.5, -0.5f32..0.5, -3.5f32..-2.5)) {
        let scene = Scene::course_default();
        let m = scene.shading();
        let position = Vec3::new(p.0, p.1, p.2);
        let t = lighting_terms(position, n, position + 4.0 * l);
        let reference = blinn_phong(t, &m);
        let ramped = artsy(t, &m, &ramp(RampRole::Diffuse, "standard"), &ramp(RampRole::Specular, "standard"));
        // Each term's ramp error is weighted by its coefficient: kd·Id + ks·Is.
        let bound = (rgb(m.kd) * rgb(m.id) + rgb(m.ks) * rgb(m.is)) * RAMP_TERM_BOUND;
        prop_assert!(((ramped - reference).abs() - bound).max_element() <= 0.0, "{ramped} vs {reference}");
    }

    #[test]
    fn toon_diffuse_has_three_levels_away_from_borders(n_dot_l in -1.0f32..=1.0) {
        let r = ramp(RampRole::Diffuse, "toon");
        let v = sample_ramp(&r, diffuse_ramp_coord(n_dot_l)).x;
        // Band borders between texels 127|128 (n·l = 0) and 191|192 (n·l = 0.5); linear
        // filtering blends over one texel, ±1/256 in n·l.
        let border = [0.0f32, 0.5].into_iter().find(|b| (n_dot_l - b).abs() <= 1.0 / 256.0);
        let levels = [0.0, 152.0 / 255.0, 1.0];
        match border {
            // Both filter taps hold the same level; c·(1 − w) + c·w rounds within 1e-6 of c.
            None => prop_assert!(levels.iter().any(|l| (v - l).abs() <= 1e-6), "{v} at n·l = {n_dot_l}"),
            Some(b) => {
                let (lo, hi) = if b == 0.0 { (levels[0], levels[1]) } else { (levels[1], levels[2]) };
                prop_assert!(v >= lo && v <= hi, "{v} at n·l = {n_dot_l}");
            }
        }
    }
}
