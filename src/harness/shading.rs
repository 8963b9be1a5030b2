//! Shading samples: how random cases are made, and how a GPU result is judged against the
//! reference's bounds.
//!
//! A case is made from uniform numbers in [0, 1) by [`make_case`], so the proptest strategies
//! (which shrink those numbers toward 0) and the fast generator of the benchmark and `verify`
//! draw from the same distribution. Inputs the WGSL spec leaves undefined are kept out by
//! construction: normals are never zero, the light never sits on the point, and l + v is kept
//! away from zero.

use bytemuck::Zeroable;
use glam::Vec3;

use crate::reference::blinn_phong as bp;
use crate::reference::bounds;
use crate::reference::cases::{ShadingCase, ShadingColumns, ShadingResult};
use crate::reference::counter::{self, Key};
use crate::reference::filter;
use crate::reference::interval::{ulps_outside, Interval};
use crate::reference::ramp::{self, Ramp};
use crate::reference::scene::Shading;

/// How many uniform numbers one case is made of.
pub const UNIFORMS_PER_CASE: usize = 30;

fn direction(a: f32, b: f32) -> Vec3 {
    let z = 2.0 * a - 1.0;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = std::f32::consts::TAU * b;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// log₂ 1000: `1000^u` is made as `exp2(u · LOG2_1000)`, cheaper than `powf`.
const LOG2_1000: f32 = 9.965_784;

fn rgb(u: &[f32]) -> [f32; 4] {
    [u[0], u[1], u[2], 1.0]
}

/// A shading case from uniform numbers in [0, 1).
///
/// Half the normals are random, a quarter grazing the light (|n·l| ≤ 0.01) and a quarter near
/// the highlight (h·n near 1); their length is 0.25 to 4 (interpolated normals are not unit).
/// Lights are 0.05 to 50 units from the point, shininess 1 to 1000.
pub fn make_case(u: &[f32; UNIFORMS_PER_CASE]) -> ShadingCase {
    let position = Vec3::new(
        (u[0] * 2.0 - 1.0) * 1.5,
        (u[1] * 2.0 - 1.0) * 1.5,
        -(1.5 + u[2] * 18.5),
    );
    let v = (-position).normalize();
    let mut l = direction(u[3], u[4]);
    // l + v near zero would make h = normalize(l + v) undefined: turn the light around.
    if (l + v).length() < 0.05 {
        l = -l;
    }
    let light = position + l * (0.05 * (u[5] * LOG2_1000).exp2());
    let d = direction(u[7], u[8]);
    let n = if u[6] < 0.5 {
        d
    } else if u[6] < 0.75 {
        let t = l
            .cross(d)
            .try_normalize()
            .unwrap_or_else(|| l.any_orthonormal_vector());
        (t + (u[9] * 2.0 - 1.0) * 0.01 * l).normalize()
    } else {
        let h = (l + v).normalize();
        (h + u[9] * 0.05 * d).normalize()
    };
    let normal = n * (0.25 * (4.0 * u[10]).exp2());
    ShadingCase {
        position_eye: position.extend(1.0).to_array(),
        normal_eye: normal.extend(0.0).to_array(),
        shading: Shading {
            light_in_eye_space: light.extend(1.0).to_array(),
            ka: rgb(&u[11..14]),
            kd: rgb(&u[14..17]),
            ks: rgb(&u[17..20]),
            ia: rgb(&u[20..23]),
            id: rgb(&u[23..26]),
            is: rgb(&u[26..29]),
            shininess: (u[29] * LOG2_1000).exp2().min(1000.0),
            _pad: [0.0; 3],
        },
    }
}

/// [`counter::shading_cases_at`], compiled for AVX2 where the CPU has it (eight lanes of 32-bit
/// multiplies in one instruction; baseline x86-64 has none).
pub fn make_counter_cases(key: Key, first: u32, out: &mut [ShadingCase]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, checked just above; that is the only requirement of a
        // function whose target features are AVX2.
        return unsafe { counter_cases_avx2(key, first, out) };
    }
    counter::shading_cases_at(key, first, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn counter_cases_avx2(key: Key, first: u32, out: &mut [ShadingCase]) {
    counter::shading_cases_at(key, first, out)
}

/// A small, fast, seeded generator (SplitMix64) for bulk cases.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in [0, 1).
    pub fn unit(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// `count` cases from a seed.
///
/// SplitMix64 is counter-based, so case i is drawn from the stream's steps 10·i onward (three
/// uniforms a step) and the cases are the same however many threads make them.
pub fn random_cases(seed: u64, count: usize) -> Vec<ShadingCase> {
    let mut cases = vec![ShadingCase::zeroed(); count];
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let per = count.div_ceil(threads).max(16_384);
    std::thread::scope(|scope| {
        for (k, chunk) in cases.chunks_mut(per).enumerate() {
            scope.spawn(move || fill_random_cases(seed, k * per, chunk));
        }
    });
    cases
}

/// Cases `first .. first + out.len()` of [`random_cases`]`(seed, ..)` into `out`, on the
/// calling thread.
pub fn fill_random_cases(seed: u64, first: usize, out: &mut [ShadingCase]) {
    let step = (first * DRAWS_PER_CASE) as u64;
    let mut rng = Rng::new(seed.wrapping_add(step.wrapping_mul(0x9E37_79B9_7F4A_7C15)));
    for c in out {
        let mut u = [0.0; UNIFORMS_PER_CASE];
        for draw in u.chunks_exact_mut(3) {
            let bits = rng.next_u64();
            for (k, x) in draw.iter_mut().enumerate() {
                *x = uniform21(bits >> (21 * k));
            }
        }
        *c = make_case(&u);
    }
}

/// Draws of [`Rng`] per case: three uniforms from each.
const DRAWS_PER_CASE: usize = UNIFORMS_PER_CASE / 3;
const _: () = assert!(UNIFORMS_PER_CASE.is_multiple_of(3));

/// A uniform number in [0, 1) on a grid of 2⁻²¹ from the low 21 bits of `bits`: those bits
/// as the top of an f32 mantissa in [1, 2), less 1 (exact).
#[inline(always)]
fn uniform21(bits: u64) -> f32 {
    f32::from_bits(0x3F80_0000 | (((bits & 0x1F_FFFF) as u32) << 2)) - 1.0
}

/// A random smooth-ish colour ramp: random texel values, so any coordinate mistake changes the
/// colour looked up.
pub fn random_ramp(seed: u64, width: usize) -> Ramp {
    let mut rng = Rng::new(seed);
    Ramp::new(
        (0..width)
            .map(|_| {
                let b = rng.next_u64().to_le_bytes();
                [b[0], b[1], b[2], 255]
            })
            .collect(),
    )
}

/// What the reference's own f32 functions give for a case: the result a correct GPU is near.
pub fn reference_result(case: &ShadingCase, diffuse: &Ramp, specular: &Ramp) -> ShadingResult {
    let m = &case.shading;
    let v = |a: [f32; 4]| Vec3::new(a[0], a[1], a[2]);
    let t = bp::lighting_terms(
        v(case.position_eye),
        v(case.normal_eye),
        v(m.light_in_eye_space),
    );
    ShadingResult {
        n_dot_l: t.n_dot_l,
        h_dot_n: t.h_dot_n,
        specular: bp::specular_intensity(t.h_dot_n, m.shininess),
        diffuse_coord: ramp::diffuse_ramp_coord(t.n_dot_l),
        specular_coord: ramp::specular_ramp_coord(t.h_dot_n, m.shininess),
        _pad: [0.0; 3],
        phong: bp::blinn_phong(t, m).extend(1.0).to_array(),
        artsy: ramp::artsy(t, m, diffuse, specular).extend(1.0).to_array(),
    }
}

/// One output of a shading sample that lies outside its interval.
#[derive(Clone, Debug, PartialEq)]
pub struct ShadingMismatch {
    /// The output: `n_dot_l`, `h_dot_n`, `specular`, `diffuse_coord`, `specular_coord`,
    /// `phong.r` .. `phong.a`, `artsy.r` .. `artsy.a`.
    pub field: String,
    /// What the GPU wrote.
    pub gpu: f32,
    /// The reference's own f32 value; for a colour channel, as the framebuffer keeps it
    /// ([`bounds::stored`]).
    pub reference: f32,
    /// Where the GPU value may lie; for a colour channel, where its stored value may lie.
    pub interval: Interval,
    /// How far outside, in ULP of the nearer bound (infinite for NaN).
    pub ulps: f64,
    /// Whether the GPU never wrote the result (the sentinel is still there).
    pub unwritten: bool,
}

impl ShadingMismatch {
    /// How far the GPU's value lies outside its interval, in the output's own units (for a
    /// colour channel, its stored value's distance); infinite for a NaN.
    pub fn distance(&self) -> f64 {
        let x = if self.field.contains('.') {
            bounds::stored(self.gpu)
        } else {
            self.gpu
        };
        if x.is_nan() {
            return f64::INFINITY;
        }
        let x = f64::from(x);
        (self.interval.lo - x).max(x - self.interval.hi).max(0.0)
    }
}

/// A number for people: four decimals, in scientific notation (four significant digits)
/// where large or tiny.
pub fn number(x: f64) -> String {
    number_with(x, 0)
}

/// Numbers for people that are compared with each other (a GPU's value, the reference's, the
/// ends of an interval): each as [`number`] writes it, unless two that differ would read the
/// same; then all of them with as few more digits as tell every such pair apart (up to eight
/// more, past what tells two f32s apart).
pub fn numbers_apart<const N: usize>(values: [f64; N]) -> [String; N] {
    const MOST: usize = 8;
    let mut extra = 0;
    loop {
        let texts = values.map(|x| number_with(x, extra));
        let clash =
            (0..N).any(|i| (i + 1..N).any(|j| values[i] != values[j] && texts[i] == texts[j]));
        if !clash || extra == MOST {
            return texts;
        }
        extra += 1;
    }
}

/// [`number`] with `extra` more digits.
fn number_with(x: f64, extra: usize) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "infinity" } else { "-infinity" }.into();
    }
    let a = x.abs();
    if x == 0.0 || (1e-4..1e6).contains(&a) {
        let text = format!("{x:.*}", 4 + extra);
        let text = text.trim_end_matches('0').trim_end_matches('.');
        if text == "-0" {
            "0".into()
        } else {
            text.into()
        }
    } else {
        format!("{x:.*e}", 3 + extra)
    }
}

/// A vector for people: `(x, y, z)`.
pub fn vector(v: &[f32]) -> String {
    let parts: Vec<String> = v.iter().map(|c| number(f64::from(*c))).collect();
    format!("({})", parts.join(", "))
}

/// The quantity an output of `k_shading` is, in words: `phong.r` is "the Phong colour's red
/// channel".
pub fn quantity(field: &str) -> String {
    let channel = |c: &str| {
        match c {
            "r" => "red",
            "g" => "green",
            "b" => "blue",
            "a" => "alpha",
            other => other,
        }
        .to_string()
    };
    match field.split_once('.') {
        Some(("phong", c)) => format!("the Phong colour's {} channel", channel(c)),
        Some(("artsy", c)) => format!("the artsy colour's {} channel", channel(c)),
        _ => match field {
            "n_dot_l" => "n·l",
            "h_dot_n" => "h·n",
            "specular" => "the specular intensity max(h·n, 0)^s",
            "diffuse_coord" => "the diffuse ramp coordinate 0.5·(n·l) + 0.5",
            "specular_coord" => "the specular ramp coordinate",
            other => other,
        }
        .to_string(),
    }
}

/// The WGSL function (and its file) that computes an output of `k_shading`.
pub fn wgsl_function(field: &str) -> &'static str {
    match field.split_once('.').map_or(field, |(f, _)| f) {
        "n_dot_l" | "h_dot_n" => "lighting_terms (blinn_phong.wgsl)",
        "specular" => "specular_intensity (blinn_phong.wgsl)",
        "diffuse_coord" => "diffuse_ramp_coord (ramp.wgsl)",
        "specular_coord" => "specular_ramp_coord (ramp.wgsl)",
        "phong" => "blinn_phong (blinn_phong.wgsl)",
        _ => "artsy (ramp.wgsl)",
    }
}

impl std::fmt::Display for ShadingMismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let what = quantity(&self.field);
        if self.unwritten {
            return write!(f, "{what} was never written");
        }
        let outside = if self.ulps.is_finite() {
            format!("{} ULP outside", number(self.ulps))
        } else {
            "NaN is never allowed".to_string()
        };
        let colour = self.field.contains('.');
        let stored = bounds::stored(self.gpu);
        let [gpu, reference, lo, hi, as_stored] = numbers_apart([
            f64::from(self.gpu),
            f64::from(self.reference),
            self.interval.lo,
            self.interval.hi,
            f64::from(stored),
        ]);
        // A channel the framebuffer saturates is shown as the student's shader made it and as
        // it was compared.
        let gpu = if colour && stored.to_bits() != self.gpu.to_bits() && !self.gpu.is_nan() {
            format!("{gpu} (stored as {as_stored})")
        } else {
            gpu
        };
        write!(
            f,
            "{what}: the GPU gave {gpu}, the reference {reference}; allowed {lo} to {hi} ({outside})",
        )
    }
}

/// A shading case's inputs in words: the point, normal and light in eye space, n·l and h·n,
/// the ramp coordinates and the material.
pub fn describe_case(case: &ShadingCase) -> String {
    let m = &case.shading;
    let r = reference_result(case, &Ramp::grey([0]), &Ramp::grey([0]));
    let n = &case.normal_eye[..3];
    let length = n.iter().map(|c| c * c).sum::<f32>().sqrt();
    format!(
        "position in eye space {}, normal in eye space {} (length {}), light in eye space {}; n·l = {}, h·n = {}; ramp coordinates {} (diffuse) and {} (specular); ka {}, kd {}, ks {}, Ia {}, Id {}, Is {}, s = {}",
        vector(&case.position_eye[..3]),
        vector(n),
        number(f64::from(length)),
        vector(&m.light_in_eye_space[..3]),
        number(f64::from(r.n_dot_l)),
        number(f64::from(r.h_dot_n)),
        number(f64::from(r.diffuse_coord)),
        number(f64::from(r.specular_coord)),
        vector(&m.ka[..3]),
        vector(&m.kd[..3]),
        vector(&m.ks[..3]),
        vector(&m.ia[..3]),
        vector(&m.id[..3]),
        vector(&m.is[..3]),
        number(f64::from(m.shininess)),
    )
}

/// A shading case as JSON with named fields.
pub fn case_json(case: &ShadingCase) -> serde_json::Value {
    let m = &case.shading;
    let v3 = |v: &[f32; 4]| serde_json::json!([v[0], v[1], v[2]]);
    serde_json::json!({
        "position_in_eye_space": v3(&case.position_eye),
        "normal_in_eye_space": v3(&case.normal_eye),
        "light_in_eye_space": v3(&m.light_in_eye_space),
        "Ia": v3(&m.ia), "Id": v3(&m.id), "Is": v3(&m.is),
        "ka": v3(&m.ka), "kd": v3(&m.kd), "ks": v3(&m.ks),
        "s": m.shininess,
    })
}

/// Which outputs of a [`ShadingResult`] the GPU wrote.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Observed {
    /// Every intermediate and both colours (artrender's `k_shading` kernel).
    All,
    /// The Phong and artsy colours only (a student's fragment shaders, which return nothing
    /// else; see [`crate::glsl::kernel`]).
    Colours,
    /// The Phong colour only (a captured Phong fragment stage).
    Phong,
    /// The artsy colour only (a captured artsy fragment stage).
    Artsy,
}

impl Observed {
    /// The outputs observed, as a range of the eleven in computation order (n·l, h·n, the
    /// specular intensity, both ramp coordinates, the Phong colour, the artsy colour).
    fn outputs(self) -> std::ops::Range<usize> {
        match self {
            Observed::All => 0..11,
            Observed::Colours => 5..11,
            Observed::Phong => 5..8,
            Observed::Artsy => 8..11,
        }
    }

    /// Whether the Phong and the artsy colour's alpha are observed (the colours' fourth
    /// channel: the course's framebuffer stores it, and a fragment shader writes 1).
    fn alphas(self) -> [bool; 2] {
        match self {
            Observed::All | Observed::Colours => [true, true],
            Observed::Phong => [true, false],
            Observed::Artsy => [false, true],
        }
    }
}

/// The alpha every colour has: the course's fragment shaders write `vec4(c, 1.0)`.
const ALPHA: f32 = 1.0;

/// Whether the observed alphas of `gpu` are [`ALPHA`] as the framebuffer keeps them.
#[inline(always)]
fn alphas_hold(observed: [bool; 2], gpu: &ShadingResult) -> bool {
    let holds = |a: f32| bounds::stored(a) == ALPHA;
    (!observed[0] | holds(gpu.phong[3])) & (!observed[1] | holds(gpu.artsy[3]))
}

/// Judges shading samples against one pair of ramps: the ramps prepared for the bounds once,
/// then any number of [`ShadingJudge::check`]s.
#[derive(Clone, Debug)]
pub struct ShadingJudge<'a> {
    diffuse: &'a Ramp,
    specular: &'a Ramp,
    diffuse_bounds: bounds::RampBounds,
    specular_bounds: bounds::RampBounds,
    /// The ramps as the inner test reads them.
    diffuse_table: filter::RampTable,
    specular_table: filter::RampTable,
    observed: Observed,
    /// Whether the cheap inner test ([`crate::reference::filter`]) runs first.
    filtered: bool,
    /// How many samples the judging loops have sent to the full analysis.
    sent: SentCount,
}

/// A count shared by the threads that judge with one judge; a clone counts from zero.
#[derive(Debug, Default)]
struct SentCount(std::sync::atomic::AtomicU64);

impl Clone for SentCount {
    fn clone(&self) -> Self {
        SentCount::default()
    }
}

impl<'a> ShadingJudge<'a> {
    /// A judge for these ramps on a sampler with `sub_texel_bits` of sub-texel precision.
    pub fn new(diffuse: &'a Ramp, specular: &'a Ramp, sub_texel_bits: u32) -> Self {
        ShadingJudge {
            diffuse,
            specular,
            diffuse_bounds: bounds::RampBounds::new(diffuse, sub_texel_bits),
            specular_bounds: bounds::RampBounds::new(specular, sub_texel_bits),
            diffuse_table: filter::RampTable::new(diffuse),
            specular_table: filter::RampTable::new(specular),
            observed: Observed::All,
            filtered: true,
            sent: SentCount::default(),
        }
    }

    /// How many samples this judge's [`ShadingJudge::first_failure`] and
    /// [`ShadingJudge::first_failure_counter`] have sent to the full analysis so far: those
    /// the inner test did not accept (every sample, unfiltered), over all calls and threads.
    pub fn sent_to_full_analysis(&self) -> u64 {
        self.sent.0.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// This judge without the inner test first: every sample gets the full analysis (to
    /// measure the filter against, and to test that it changes no verdict).
    pub fn unfiltered(mut self) -> Self {
        self.filtered = false;
        self
    }

    /// Whether every observed output of the sample lies within its inner radius
    /// ([`crate::reference::filter`]): then the full analysis accepts it too.
    #[inline(always)]
    pub fn inner_accepts(&self, case: &ShadingCase, gpu: &ShadingResult) -> bool {
        self.inner_accepts_lanes(&ShadingColumns::of_cases([case]), [gpu])[0]
    }

    /// [`ShadingJudge::inner_accepts`] of `N` samples at once, lane by lane
    /// ([`filter::shading_inner_each`]): each output compared as soon as it is made.
    #[inline(always)]
    fn inner_accepts_lanes<const N: usize>(
        &self,
        cases: &ShadingColumns<N>,
        gpu: [&ShadingResult; N],
    ) -> [bool; N] {
        let value = |g: &ShadingResult, k: usize| match k {
            0 => g.n_dot_l,
            1 => g.h_dot_n,
            2 => g.specular,
            3 => g.diffuse_coord,
            4 => g.specular_coord,
            5..=7 => g.phong[k - 5],
            _ => g.artsy[k - 8],
        };
        // Every output compared, an unobserved one then passed: a branch on `observed` here
        // would split the lanes' straight-line code and spill its registers at each output.
        let observed = self.observed.outputs();
        let unobserved: [bool; filter::OUTPUTS] = std::array::from_fn(|k| !observed.contains(&k));
        let alphas = self.observed.alphas();
        let mut all = gpu.map(|g| alphas_hold(alphas, g));
        filter::shading_inner_each(
            cases,
            &self.diffuse_table,
            &self.specular_table,
            |k, point, radius| {
                // A colour channel is compared as computed, not as stored: an accepted
                // value lies inside the full interval, so inside it as stored too.
                for i in 0..N {
                    let d = (f64::from(value(gpu[i], k)) - point[i]).abs();
                    all[i] &= (d <= radius[i]) | unobserved[k];
                }
            },
        );
        all
    }

    /// The judge's verdict on one sample as `first_failure` gives it: the inner test first,
    /// the full analysis where it does not accept (`None`: passed).
    pub fn check_filtered(
        &self,
        case: &ShadingCase,
        gpu: &ShadingResult,
    ) -> Option<ShadingMismatch> {
        if self.filtered && self.inner_accepts(case, gpu) {
            return None;
        }
        self.check(case, gpu).err()
    }

    /// This judge, checking only the outputs `observed`.
    pub fn observing(mut self, observed: Observed) -> Self {
        self.observed = observed;
        self
    }

    /// Checks every observed output of one sample, in the order they are computed, and returns
    /// the first outside its interval: the earliest wrong value is the one nearest the cause.
    /// Colour channels are compared as the framebuffer keeps them ([`bounds::stored`]): a
    /// shader that clamps its colour draws the same picture as one that does not. The colours'
    /// alpha must be 1.
    pub fn check(&self, case: &ShadingCase, gpu: &ShadingResult) -> Result<(), ShadingMismatch> {
        let m = &case.shading;
        let xyz = |v: [f32; 4]| [v[0], v[1], v[2]];
        let b = bounds::shading_sample(
            xyz(case.position_eye),
            xyz(case.normal_eye),
            xyz(m.light_in_eye_space),
            m,
            &self.diffuse_bounds,
            &self.specular_bounds,
        );
        let alpha = Interval::point(ALPHA);
        // (name, the GPU's value, its interval, whether it is a colour channel), in
        // computation order; the alphas after their colour's channels.
        let checks: [(&'static str, f32, Interval, bool); 13] = [
            ("n_dot_l", gpu.n_dot_l, b.n_dot_l, false),
            ("h_dot_n", gpu.h_dot_n, b.h_dot_n, false),
            ("specular", gpu.specular, b.specular, false),
            ("diffuse_coord", gpu.diffuse_coord, b.diffuse_coord, false),
            ("specular_coord", gpu.specular_coord, b.specular, false),
            ("phong.r", gpu.phong[0], b.phong[0], true),
            ("phong.g", gpu.phong[1], b.phong[1], true),
            ("phong.b", gpu.phong[2], b.phong[2], true),
            ("phong.a", gpu.phong[3], alpha, true),
            ("artsy.r", gpu.artsy[0], b.artsy[0], true),
            ("artsy.g", gpu.artsy[1], b.artsy[1], true),
            ("artsy.b", gpu.artsy[2], b.artsy[2], true),
            ("artsy.a", gpu.artsy[3], alpha, true),
        ];
        let outputs = self.observed.outputs();
        let alphas = self.observed.alphas();
        // The eleven outputs of `outputs` are the entries of `checks` without the alphas.
        let observed = |k: usize| match k {
            8 => alphas[0],
            12 => alphas[1],
            _ => outputs.contains(&(k - usize::from(k > 8))),
        };
        let holds = |(_, g, i, colour): &(&str, f32, Interval, bool)| {
            if *colour {
                bounds::stored_holds(*i, *g)
            } else {
                i.contains(*g)
            }
        };
        let Some(k) = (0..checks.len()).find(|&k| observed(k) && !holds(&checks[k])) else {
            return Ok(());
        };
        // Only a failure needs the reference's own f32 values, for the record.
        let r = reference_result(case, self.diffuse, self.specular);
        let nominal = [
            r.n_dot_l,
            r.h_dot_n,
            r.specular,
            r.diffuse_coord,
            r.specular_coord,
            r.phong[0],
            r.phong[1],
            r.phong[2],
            r.phong[3],
            r.artsy[0],
            r.artsy[1],
            r.artsy[2],
            r.artsy[3],
        ];
        let (field, g, i, colour) = checks[k];
        // A colour channel is recorded as stored: the reference and the interval that the
        // GPU's stored value was compared with.
        let (reference, interval) = if colour {
            (bounds::stored(nominal[k]), bounds::stored_bound(i))
        } else {
            (nominal[k], i)
        };
        let compared = if colour { bounds::stored(g) } else { g };
        Err(ShadingMismatch {
            field: field.to_string(),
            gpu: g,
            reference,
            interval,
            ulps: ulps_outside(interval, compared),
            unwritten: g.to_bits() == crate::reference::cases::SENTINEL_WORD,
        })
    }
}

impl ShadingJudge<'_> {
    /// The index of the first case of `cases` whose result in `results` lies outside its
    /// interval, with its mismatch. Four cases at a time share the lighting terms' arithmetic
    /// ([`crate::reference::ball4`]); a failure is reported by [`ShadingJudge::check`].
    ///
    /// On an x86-64 CPU with AVX2 the same code runs compiled for it, found at run time: the
    /// four lanes fill one vector register where baseline x86-64 (SSE2) takes two. The
    /// arithmetic is the same IEEE operations in the same order (Rust never fuses or
    /// reorders them), so the bounds are bit for bit the same; a test checks that.
    pub fn first_failure(
        &self,
        cases: &[ShadingCase],
        results: &[ShadingResult],
    ) -> Option<(usize, ShadingMismatch)> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2, checked just above; that is the only requirement of a
            // function whose target features are AVX2.
            return unsafe { self.first_failure_avx2(cases, results) };
        }
        self.first_failure_baseline(cases, results)
    }

    /// [`ShadingJudge::first_failure`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn first_failure_avx2(
        &self,
        cases: &[ShadingCase],
        results: &[ShadingResult],
    ) -> Option<(usize, ShadingMismatch)> {
        self.first_failure_in(cases, results)
    }

    /// [`ShadingJudge::first_failure`] for any CPU.
    #[inline(never)]
    pub fn first_failure_baseline(
        &self,
        cases: &[ShadingCase],
        results: &[ShadingResult],
    ) -> Option<(usize, ShadingMismatch)> {
        self.first_failure_in(cases, results)
    }

    #[inline(always)]
    fn first_failure_in(
        &self,
        cases: &[ShadingCase],
        results: &[ShadingResult],
    ) -> Option<(usize, ShadingMismatch)> {
        use crate::reference::ball4::LANES;
        let len = cases.len().min(results.len());
        // The inner test four samples at a time; the samples it does not accept, four at a
        // time for the full analysis. They are taken in order and each group is judged before
        // any later sample, so the first failure found is the lowest.
        let mut pending = Pending::new();
        for first in (0..len).step_by(LANES) {
            let n = (len - first).min(LANES);
            // A short last group repeats its last sample in the lanes past the end.
            let at: [usize; LANES] = std::array::from_fn(|k| first + k.min(n - 1));
            let accepted = if self.filtered {
                self.inner_accepts_lanes(
                    &ShadingColumns::of_cases(at.map(|i| &cases[i])),
                    at.map(|i| &results[i]),
                )
            } else {
                [false; LANES]
            };
            for (&i, _) in at[..n].iter().zip(accepted).filter(|(_, a)| !a) {
                if let Some(f) = pending.push(self, i, cases[i], results) {
                    return Some(f);
                }
            }
        }
        pending.finish(self, results)
    }

    /// [`ShadingJudge::first_failure`] of the cases `first ..` of the counter stream `key`,
    /// `results[i]` being case `first + i`'s: the judge makes the cases itself, eight at a
    /// time side by side ([`counter::shading_columns_at`]), and the inner test reads them
    /// there, so that a case is laid out only where the full analysis needs it. Returns the
    /// lowest failing index with its case and mismatch.
    ///
    /// On an x86-64 CPU with AVX2 it runs compiled for it, as [`ShadingJudge::first_failure`]
    /// does, the cases' making included.
    pub fn first_failure_counter(
        &self,
        key: Key,
        first: u32,
        results: &[ShadingResult],
    ) -> Option<(usize, ShadingCase, ShadingMismatch)> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2, checked just above; that is the only requirement of a
            // function whose target features are AVX2.
            return unsafe { self.counter_failure_avx2(key, first, results) };
        }
        self.counter_failure_in(key, first, results)
    }

    /// [`ShadingJudge::first_failure_counter`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn counter_failure_avx2(
        &self,
        key: Key,
        first: u32,
        results: &[ShadingResult],
    ) -> Option<(usize, ShadingCase, ShadingMismatch)> {
        self.counter_failure_in(key, first, results)
    }

    #[inline(always)]
    fn counter_failure_in(
        &self,
        key: Key,
        first: u32,
        results: &[ShadingResult],
    ) -> Option<(usize, ShadingCase, ShadingMismatch)> {
        use crate::reference::ball4::LANES;
        let case_at = |i: usize| counter::shading_case_at(key, first.wrapping_add(i as u32));
        let found = |(i, m): (usize, ShadingMismatch)| (i, case_at(i), m);
        let mut pending = Pending::new();
        let whole = results.len() - results.len() % counter::LANES;
        for group in (0..whole).step_by(counter::LANES) {
            let made = counter::shading_columns_at(key, first.wrapping_add(group as u32));
            for part in (0..counter::LANES).step_by(LANES) {
                let at = group + part;
                let cases = made.lanes::<LANES>(part);
                let gpu: [&ShadingResult; LANES] = std::array::from_fn(|k| &results[at + k]);
                let accepted = if self.filtered {
                    self.inner_accepts_lanes(&cases, gpu)
                } else {
                    [false; LANES]
                };
                for (k, _) in accepted.iter().enumerate().filter(|(_, a)| !**a) {
                    if let Some(f) = pending.push(self, at + k, cases.case(k), results) {
                        return Some(found(f));
                    }
                }
            }
        }
        // The last few, made one by one.
        for (i, gpu) in results.iter().enumerate().skip(whole) {
            let case = case_at(i);
            if !(self.filtered && self.inner_accepts(&case, gpu)) {
                if let Some(f) = pending.push(self, i, case, results) {
                    return Some(found(f));
                }
            }
        }
        pending.finish(self, results).map(found)
    }

    /// The full analysis of four samples (indices `at` ascending), sharing the lighting
    /// terms' arithmetic ([`crate::reference::ball4`]): the lowest failing one with its
    /// mismatch.
    #[inline(always)]
    fn quad_failure(
        &self,
        c: &[ShadingCase; crate::reference::ball4::LANES],
        results: &[ShadingResult],
        at: [usize; crate::reference::ball4::LANES],
    ) -> Option<(usize, ShadingMismatch)> {
        use crate::reference::ball4::{self, LANES};
        let lanes = |v: [[f32; 4]; LANES]| [0, 1, 2].map(|i| [v[0][i], v[1][i], v[2][i], v[3][i]]);
        let (n_dot_l, h_dot_n, ok) = ball4::lighting_terms(
            lanes(c.map(|c| c.position_eye)),
            lanes(c.map(|c| c.normal_eye)),
            lanes(c.map(|c| c.shading.light_in_eye_space)),
        );
        for k in 0..LANES {
            let (case, gpu) = (&c[k], &results[at[k]]);
            let passed = ok[k]
                && self.passes(
                    gpu,
                    &bounds::sample_from_terms(
                        n_dot_l.lane(k),
                        h_dot_n.lane(k),
                        &case.shading,
                        &self.diffuse_bounds,
                        &self.specular_bounds,
                    ),
                );
            // A lane on a path the four cannot share, or a failure, gets the one-sample
            // check, which also makes the mismatch record.
            if !passed {
                if let Err(m) = self.check(case, gpu) {
                    return Some((at[k], m));
                }
            }
        }
        None
    }

    /// Whether every observed output lies inside its interval.
    #[inline]
    fn passes(&self, gpu: &ShadingResult, b: &bounds::SampleBounds) -> bool {
        // Every comparison made, without branches between them (nearly every sample passes).
        let intermediates = (self.observed != Observed::All)
            | (b.n_dot_l.contains(gpu.n_dot_l)
                & b.h_dot_n.contains(gpu.h_dot_n)
                & b.specular.contains(gpu.specular)
                & b.diffuse_coord.contains(gpu.diffuse_coord)
                & b.specular.contains(gpu.specular_coord));
        // Colours as the framebuffer keeps them (see `check`).
        let holds = |i: [Interval; 3], c: [f32; 4]| {
            bounds::stored_holds(i[0], c[0])
                & bounds::stored_holds(i[1], c[1])
                & bounds::stored_holds(i[2], c[2])
        };
        let phong = (self.observed == Observed::Artsy) | holds(b.phong, gpu.phong);
        let artsy = (self.observed == Observed::Phong) | holds(b.artsy, gpu.artsy);
        intermediates & phong & artsy & alphas_hold(self.observed.alphas(), gpu)
    }
}

/// Samples the inner test did not accept, gathered four at a time for the full analysis
/// ([`ShadingJudge::quad_failure`]), each with its index into the results.
struct Pending {
    at: [usize; crate::reference::ball4::LANES],
    cases: [ShadingCase; crate::reference::ball4::LANES],
    len: usize,
}

impl Pending {
    fn new() -> Self {
        Pending {
            at: [0; crate::reference::ball4::LANES],
            cases: [ShadingCase::zeroed(); crate::reference::ball4::LANES],
            len: 0,
        }
    }

    /// Adds sample `i`; with four gathered, their full analysis: the lowest failing index
    /// with its mismatch.
    #[inline(always)]
    fn push(
        &mut self,
        judge: &ShadingJudge<'_>,
        i: usize,
        case: ShadingCase,
        results: &[ShadingResult],
    ) -> Option<(usize, ShadingMismatch)> {
        judge
            .sent
            .0
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        (self.at[self.len], self.cases[self.len]) = (i, case);
        self.len += 1;
        if self.len < self.at.len() {
            return None;
        }
        self.len = 0;
        judge.quad_failure(&self.cases, results, self.at)
    }

    /// The full analysis of the samples still gathered, one by one.
    fn finish(
        &self,
        judge: &ShadingJudge<'_>,
        results: &[ShadingResult],
    ) -> Option<(usize, ShadingMismatch)> {
        (0..self.len).find_map(|k| {
            let i = self.at[k];
            judge
                .check(&self.cases[k], &results[i])
                .err()
                .map(|m| (i, m))
        })
    }
}

/// Checks every output of one sample, in the order they are computed, and returns the first
/// outside its interval (a [`ShadingJudge`] for one sample; make one judge for many).
pub fn check_shading(
    case: &ShadingCase,
    gpu: &ShadingResult,
    diffuse: &Ramp,
    specular: &Ramp,
    sub_texel_bits: u32,
) -> Result<(), ShadingMismatch> {
    check_observed(case, gpu, diffuse, specular, sub_texel_bits, Observed::All)
}

/// [`check_shading`] of the outputs the GPU wrote.
pub fn check_observed(
    case: &ShadingCase,
    gpu: &ShadingResult,
    diffuse: &Ramp,
    specular: &Ramp,
    sub_texel_bits: u32,
    observed: Observed,
) -> Result<(), ShadingMismatch> {
    ShadingJudge::new(diffuse, specular, sub_texel_bits)
        .observing(observed)
        .check(case, gpu)
}

/// Checks a batch on every core and returns the first failing case (lowest index) with its
/// mismatch, or `None` when every case passed.
pub fn check_batch(
    cases: &[ShadingCase],
    results: &[ShadingResult],
    diffuse: &Ramp,
    specular: &Ramp,
    sub_texel_bits: u32,
    observed: Observed,
) -> Option<(usize, ShadingMismatch)> {
    if results.len() < cases.len() {
        let missing = ShadingMismatch {
            field: "result".into(),
            gpu: f32::NAN,
            reference: f32::NAN,
            interval: Interval::point(0.0),
            ulps: f64::INFINITY,
            unwritten: true,
        };
        return Some((results.len(), missing));
    }
    let judge = ShadingJudge::new(diffuse, specular, sub_texel_bits).observing(observed);
    super::par_chunks(cases, 4, 4096, |offset, cs| {
        judge
            .first_failure(cs, &results[offset..offset + cs.len()])
            .map(|(i, m)| (offset + i, m))
    })
    .into_iter()
    .flatten()
    .next()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Numbers compared in a message keep [`number`]'s four decimals while those tell them
    /// apart, and get as few more digits as do where two that differ would read the same.
    #[test]
    fn compared_numbers_read_apart() {
        assert_eq!(numbers_apart([0.25, 0.5, 0.5]), ["0.25", "0.5", "0.5"]);
        // The reference and both ends of a narrow interval: 0.7132 three times at four decimals.
        let reference = f64::from(0.713_234_6f32);
        let (lo, hi) = (reference - 3e-8, reference + 3e-8);
        let [gpu, r, l, h] = numbers_apart([0.4264, reference, lo, hi]);
        assert_eq!((gpu.as_str(), r.as_str()), ("0.4264", "0.7132346"));
        assert_eq!((l.as_str(), h.as_str()), ("0.71323457", "0.71323463"));
        // Two neighbouring f32s in scientific notation.
        let (a, b) = (1e-7f32, f32::from_bits(1e-7f32.to_bits() + 1));
        let [a, b] = numbers_apart([f64::from(a), f64::from(b)]);
        assert_ne!(a, b);
        assert_eq!(a, "1.0000000e-7");
        // Equal values never ask for more digits, and NaN always reads "NaN".
        assert_eq!(numbers_apart([1.0, 1.0]), ["1", "1"]);
        assert_eq!(numbers_apart([f64::NAN, 2.0]), ["NaN", "2"]);
    }

    #[test]
    fn cases_are_defined_by_construction() {
        for c in random_cases(7, 20_000) {
            let p = Vec3::from_slice(&c.position_eye[..3]);
            let n = Vec3::from_slice(&c.normal_eye[..3]);
            let l = Vec3::from_slice(&c.shading.light_in_eye_space[..3]);
            assert!(n.length() >= 0.24 && n.length() <= 4.1);
            assert!((l - p).length() >= 0.04);
            assert!(((l - p).normalize() + (-p).normalize()).length() >= 0.04);
            assert!((1.0..=1000.0).contains(&c.shading.shininess));
        }
    }

    /// The ball bounds of `check` hold every interval of the interval-arithmetic bounds
    /// functions (to within f64 rounding of the ends), and are at most 1 % wider.
    #[test]
    fn sample_bounds_hold_the_interval_bounds() {
        use crate::assets::ramps::{builtin_ramp, RampRole};
        // Random texels, and the toon ramps' flat bands (the run table's lookups).
        let random = (random_ramp(4, 256), random_ramp(5, 7));
        let toon = (
            builtin_ramp(RampRole::Diffuse, "toon").unwrap(),
            builtin_ramp(RampRole::Specular, "toon").unwrap(),
        );
        let (mut widest, mut narrowest) = (0f64, f64::INFINITY);
        for (seed, (d, s)) in [(6, &random), (7, &toon)] {
            let (db, sb) = (bounds::RampBounds::new(d, 8), bounds::RampBounds::new(s, 8));
            for c in random_cases(seed, 100_000) {
                let m = &c.shading;
                let xyz = |v: [f32; 4]| [v[0], v[1], v[2]];
                let (p, n, l) = (
                    xyz(c.position_eye),
                    xyz(c.normal_eye),
                    xyz(m.light_in_eye_space),
                );
                let t = bounds::lighting_terms(p, n, l);
                let spec = bounds::specular_intensity(t.h_dot_n, m.shininess);
                let coord = bounds::diffuse_ramp_coord(t.n_dot_l);
                let phong = bounds::blinn_phong(t, m, spec);
                let artsy = bounds::artsy(
                    m,
                    bounds::sample_ramp(d, coord, 8),
                    bounds::sample_ramp(s, spec, 8),
                );
                let b = bounds::shading_sample(p, n, l, m, &db, &sb);
                let pairs = [
                    (b.n_dot_l, t.n_dot_l),
                    (b.h_dot_n, t.h_dot_n),
                    (b.specular, spec),
                    (b.diffuse_coord, coord),
                    (b.phong[0], phong[0]),
                    (b.phong[1], phong[1]),
                    (b.phong[2], phong[2]),
                    (b.artsy[0], artsy[0]),
                    (b.artsy[1], artsy[1]),
                    (b.artsy[2], artsy[2]),
                ];
                for (new, old) in pairs {
                    let fuzz = old.mag() * 1e-14;
                    assert!(
                        new.lo <= old.lo + fuzz && new.hi >= old.hi - fuzz,
                        "{new:?} does not hold {old:?} for {c:?}"
                    );
                    if old.width() > 0.0 {
                        let ratio = new.width() / old.width();
                        widest = widest.max(ratio);
                        narrowest = narrowest.min(ratio);
                    }
                }
            }
        }
        assert!(narrowest >= 0.999, "{narrowest}");
        // Measured: 1 to 1.0007.
        assert!(widest <= 1.01, "{widest}");
    }

    /// Prepared ramps give `sample_ramp`'s intervals: exactly where a lookup reaches different
    /// texels, and where it stays in a run of equal texels (the run table) an interval holding
    /// `sample_ramp`'s and wider by no more than 2⁻⁴⁸.
    #[test]
    fn prepared_ramps_sample_as_sample_ramp() {
        use crate::assets::ramps::{builtin_ramp, RampRole, DIFFUSE_RAMPS, SPECULAR_RAMPS};
        let mut ramps: Vec<(u64, Ramp)> = [(1, 1), (2, 2), (3, 7), (4, 256), (5, 300)]
            .map(|(seed, width)| (seed, random_ramp(seed, width)))
            .into();
        for name in DIFFUSE_RAMPS {
            ramps.push((6, builtin_ramp(RampRole::Diffuse, name).unwrap()));
        }
        for name in SPECULAR_RAMPS {
            ramps.push((7, builtin_ramp(RampRole::Specular, name).unwrap()));
        }
        ramps.push((
            8,
            Ramp::grey((0..64).map(|i| if i < 30 { 10 } else { 200 })),
        ));
        ramps.push((9, Ramp::grey([40; 5])));
        let (mut exact, mut in_runs) = (0, 0);
        for (seed, r) in &ramps {
            for bits in [4, 8] {
                let prepared = bounds::RampBounds::new(r, bits);
                let mut rng = Rng::new(*seed);
                for _ in 0..20_000 {
                    let a = rng.unit() * 1.4 - 0.2;
                    let w = match rng.unit() {
                        x if x < 0.4 => 0.0,
                        x if x < 0.7 => rng.unit() * 1e-3,
                        _ => rng.unit() * 0.3,
                    };
                    let u = Interval::new(a as f64, a as f64 + w as f64);
                    let (new, old) = (prepared.sample(u), bounds::sample_ramp(r, u, bits));
                    let balls = new.map(crate::reference::ball::Ball::from_interval);
                    assert_eq!(prepared.sample_balls(u), balls, "{u:?}");
                    if new == old {
                        exact += 1;
                        continue;
                    }
                    in_runs += 1;
                    for c in 0..3 {
                        let (n, o) = (new[c], old[c]);
                        assert!(n.lo <= o.lo && n.hi >= o.hi, "{n:?} {o:?} at {u:?}");
                        let slack = o.mag() / (1u64 << 48) as f64;
                        assert!(o.lo - n.lo <= slack && n.hi - o.hi <= slack, "{n:?} {o:?}");
                    }
                }
            }
        }
        assert!(exact > 100_000 && in_runs > 100_000, "{exact} {in_runs}");
    }

    #[test]
    fn filled_cases_are_the_random_cases() {
        let all = random_cases(9, 100_000);
        let mut part = vec![ShadingCase::zeroed(); 40_000];
        fill_random_cases(9, 51_234, &mut part);
        assert_eq!(part[..], all[51_234..91_234]);
    }

    /// The block maker, as the stream's judge calls it (its AVX2 copy where the CPU has one),
    /// makes each case as `shading_case_at` does: blocks of lengths that are and are not
    /// multiples of its eight lanes, with indices that wrap past 2³² − 1.
    #[test]
    fn block_maker_makes_the_single_cases() {
        let key = counter::key_of(3, 4);
        for (first, len) in [(0u32, 4096usize), (17, 255), (u32::MAX - 300, 1003), (5, 7)] {
            let mut out = vec![ShadingCase::zeroed(); len];
            make_counter_cases(key, first, &mut out);
            for (i, c) in out.iter().enumerate() {
                let index = first.wrapping_add(i as u32);
                assert!(
                    *c == counter::shading_case_at(key, index),
                    "case {index} of a block of {len} from {first} differs"
                );
            }
        }
    }

    /// The word of each output in a `ShadingResult`, in the order `check` reports them.
    const WORDS: [usize; 11] = [0, 1, 2, 3, 4, 8, 9, 10, 12, 13, 14];

    /// `r` with word `word` set to `x`.
    fn set(r: &ShadingResult, word: usize, x: f32) -> ShadingResult {
        let mut words: [f32; 16] = bytemuck::cast(*r);
        words[word] = x;
        bytemuck::cast(words)
    }

    /// The ramp pairs the filter's soundness tests use: smooth, toon (flat bands with sharp
    /// edges), a colour ramp, random texels, and a one-texel ramp.
    fn filter_ramps() -> Vec<(Ramp, Ramp)> {
        use crate::assets::ramps::{builtin_ramp, RampRole};
        let b = |role, name| builtin_ramp(role, name).unwrap();
        vec![
            (
                b(RampRole::Diffuse, "standard"),
                b(RampRole::Specular, "standard"),
            ),
            (b(RampRole::Diffuse, "toon"), b(RampRole::Specular, "toon")),
            (
                b(RampRole::Diffuse, "coolwarm"),
                b(RampRole::Specular, "none"),
            ),
            (random_ramp(21, 256), random_ramp(22, 7)),
            (random_ramp(23, 1), random_ramp(24, 300)),
        ]
    }

    /// The filter's inner ball of every output lies inside the full analysis's interval, on
    /// 10,000,000 samples of the counter generator (grazing lights and highlights a quarter
    /// each) over five ramp pairs, and on the near-degenerate cases of [`random_cases`]; the
    /// share it holds is printed.
    #[test]
    fn inner_bounds_lie_inside_the_full_intervals() {
        use crate::reference::counter::{key_of, shading_case_at};
        let ramps = filter_ramps();
        const PER_PAIR: u32 = 2_000_000;
        let results = crate::harness::par_chunks(&ramps, 1, 1, |first, pairs| {
            let mut with_radius = [0u64; 11];
            for (k, (d, s)) in pairs.iter().enumerate().map(|(j, p)| (first + j, p)) {
                let (db, sb) = (bounds::RampBounds::new(d, 8), bounds::RampBounds::new(s, 8));
                let (dt, st) = (filter::RampTable::new(d), filter::RampTable::new(s));
                for i in 0..PER_PAIR {
                    let c = shading_case_at(key_of(77, k as u64), i);
                    let m = &c.shading;
                    let xyz = |v: [f32; 4]| [v[0], v[1], v[2]];
                    let (p, n, l) = (
                        xyz(c.position_eye),
                        xyz(c.normal_eye),
                        xyz(m.light_in_eye_space),
                    );
                    let full = bounds::shading_sample(p, n, l, m, &db, &sb);
                    let inner = filter::shading_inner(p, n, l, m, &dt, &st);
                    let intervals = [
                        full.n_dot_l,
                        full.h_dot_n,
                        full.specular,
                        full.diffuse_coord,
                        full.specular,
                        full.phong[0],
                        full.phong[1],
                        full.phong[2],
                        full.artsy[0],
                        full.artsy[1],
                        full.artsy[2],
                    ];
                    for (j, iv) in intervals.iter().enumerate() {
                        let (x, r) = (inner.point[j], inner.radius[j]);
                        if r < 0.0 {
                            continue;
                        }
                        with_radius[j] += 1;
                        assert!(
                        iv.lo <= x - r && x + r <= iv.hi,
                        "case {i} of ramp pair {k}, output {j}: inner {x} ± {r} leaves [{}, {}]",
                        iv.lo,
                        iv.hi
                    );
                    }
                }
            }
            with_radius
        });
        let total = PER_PAIR as f64 * ramps.len() as f64;
        for j in 0..11 {
            let n: u64 = results.iter().map(|r| r[j]).sum();
            eprintln!(
                "output {j}: an inner bound in {:.2} % of samples",
                100.0 * n as f64 / total
            );
        }
    }

    /// With the filter on, the judge's verdict is the full analysis's for GPU values set at,
    /// and one f32 beside, each end of every output's inner ball and full interval, and at
    /// random values about them: 1,000,000 samples, 8 results each.
    #[test]
    fn the_filter_changes_no_verdict() {
        use crate::reference::counter::{key_of, shading_case_at};
        let ramps = filter_ramps();
        let (mut accepted, mut judged) = (0u64, 0u64);
        for (k, (d, s)) in ramps.iter().enumerate() {
            let judge = ShadingJudge::new(d, s, 8);
            let full = judge.clone().unfiltered();
            let (dt, st) = (filter::RampTable::new(d), filter::RampTable::new(s));
            let mut rng = Rng::new(k as u64);
            for i in 0..200_000u32 {
                let c = shading_case_at(key_of(78, k as u64), i);
                let base = reference_result(&c, d, s);
                let m = &c.shading;
                let xyz = |v: [f32; 4]| [v[0], v[1], v[2]];
                let inner = filter::shading_inner(
                    xyz(c.position_eye),
                    xyz(c.normal_eye),
                    xyz(m.light_in_eye_space),
                    m,
                    &dt,
                    &st,
                );
                let j = (i as usize) % 11;
                // The full interval of output j, from the one-sample check of a NaN there.
                let Err(miss) = full.check(&c, &set(&base, WORDS[j], f32::NAN)) else {
                    panic!("NaN passed");
                };
                let (lo, hi) = (miss.interval.lo, miss.interval.hi);
                let (x, rad) = (inner.point[j], inner.radius[j].max(0.0));
                let near = |v: f64| v as f32;
                let mut values = vec![
                    near(x - rad),
                    near(x + rad),
                    near(x + rad).next_up(),
                    near(x - rad).next_down(),
                    near(lo),
                    near(lo).next_down(),
                    near(hi).next_up(),
                ];
                let u = f64::from(rng.unit());
                values.push(near(lo + (hi - lo) * (3.0 * u - 1.0)));
                for v in values {
                    let r = set(&base, WORDS[j], v);
                    let filtered = judge.check_filtered(&c, &r).map(|m| m.field);
                    let unfiltered = full.check(&c, &r).map_err(|m| m.field);
                    assert_eq!(
                        filtered,
                        unfiltered.err(),
                        "case {i} of ramp pair {k}, output {j} = {v} (inner {x} ± {rad}, full [{lo}, {hi}])"
                    );
                    accepted += judge.inner_accepts(&c, &r) as u64;
                    judged += 1;
                }
            }
        }
        eprintln!("{judged} results judged, {accepted} accepted by the inner test");
    }

    /// The judging loops (four lanes, the AVX2 and baseline copies, and the counter stream's
    /// eight) send to the full analysis exactly the samples the one-sample inner test does not
    /// accept, no more: a loop whose inner test rejected everything would give the same
    /// verdicts, only four times slower, and no verdict test would notice. A third of the
    /// samples have one output moved to the upper end of its interval (allowed, and mostly
    /// beyond the inner radius); 4,103 samples, not a multiple of four or eight.
    #[test]
    fn the_loops_send_only_what_the_inner_test_does_not_accept() {
        let (d, s) = (random_ramp(7, 64), random_ramp(8, 16));
        let key = counter::key_of(21, 0);
        let len = 4_103;
        let mut cases = vec![ShadingCase::zeroed(); len];
        make_counter_cases(key, 0, &mut cases);
        let full = ShadingJudge::new(&d, &s, 8).unfiltered();
        let mut results: Vec<ShadingResult> =
            cases.iter().map(|c| reference_result(c, &d, &s)).collect();
        for i in (0..len).step_by(3) {
            let word = WORDS[(i / 3) % WORDS.len()];
            let Err(m) = full.check(&cases[i], &set(&results[i], word, f32::NAN)) else {
                panic!("NaN passed");
            };
            let mut hi = m.interval.hi as f32;
            if f64::from(hi) > m.interval.hi {
                hi = hi.next_down();
            }
            results[i] = set(&results[i], word, hi);
        }
        let one = ShadingJudge::new(&d, &s, 8);
        let expected = cases
            .iter()
            .zip(&results)
            .filter(|(c, r)| !one.inner_accepts(c, r))
            .count() as u64;
        assert!(
            expected > len as u64 / 6,
            "only {expected} of {len} beyond the inner radius"
        );
        // Whether loop k finds every sample allowed.
        let passes = |judge: &ShadingJudge, k: usize| match k {
            0 => judge.first_failure(&cases, &results).is_none(),
            1 => judge.first_failure_baseline(&cases, &results).is_none(),
            _ => judge.first_failure_counter(key, 0, &results).is_none(),
        };
        let names = ["uploaded cases", "the baseline copy", "counter cases"];
        for (k, name) in names.into_iter().enumerate() {
            let judge = ShadingJudge::new(&d, &s, 8);
            assert!(passes(&judge, k), "{name}: every sample is allowed");
            assert_eq!(judge.sent_to_full_analysis(), expected, "{name}");
            let unfiltered = judge.clone().unfiltered();
            assert!(passes(&unfiltered, k), "{name}, unfiltered");
            assert_eq!(unfiltered.sent_to_full_analysis(), len as u64, "{name}");
        }
    }

    /// The judge of a counter stream, which makes its cases itself eight at a time, gives the
    /// verdict the judge of the same cases made and laid out gives, filter on and off: failures
    /// planted (a NaN, or the f32 just above an interval) in either half of a group of eight,
    /// among the last few cases of a block, and in a group the full analysis takes four at a
    /// time; blocks of lengths that are and are not multiples of eight, with indices that
    /// wrap past 2³² − 1.
    #[test]
    fn counter_judge_is_the_judge_of_the_made_cases() {
        let (d, s) = (random_ramp(5, 64), random_ramp(6, 16));
        let key = counter::key_of(12, 3);
        let mut planted = 0;
        for (first, len) in [(0u32, 4096usize), (17, 255), (u32::MAX - 300, 1003), (5, 7)] {
            let mut cases = vec![ShadingCase::zeroed(); len];
            make_counter_cases(key, first, &mut cases);
            let clean: Vec<ShadingResult> =
                cases.iter().map(|c| reference_result(c, &d, &s)).collect();
            let judge = ShadingJudge::new(&d, &s, 8);
            let full = judge.clone().unfiltered();
            let plants = [None, Some(0), Some(5), Some(len / 2 + 3), Some(len - 1)];
            for (t, at) in plants.into_iter().enumerate() {
                let mut results = clean.clone();
                if let Some(i) = at {
                    let word = WORDS[(t + i) % WORDS.len()];
                    let Err(m) = full.check(&cases[i], &set(&results[i], word, f32::NAN)) else {
                        panic!("NaN passed");
                    };
                    let above = (m.interval.hi as f32).next_up();
                    let x = if t % 2 == 0 { f32::NAN } else { above };
                    results[i] = set(&results[i], word, x);
                    // A second failure after the first must not be the one reported.
                    let later = (i + 9).min(len - 1);
                    results[later] = set(&results[later], 0, f32::NAN);
                    planted += 1;
                }
                for j in [&judge, &full] {
                    let made = j
                        .first_failure(&cases, &results)
                        .map(|(i, m)| (i, cases[i], m.field));
                    let counted = j
                        .first_failure_counter(key, first, &results)
                        .map(|(i, c, m)| (i, c, m.field));
                    assert_eq!(
                        counted, made,
                        "block of {len} from {first}, plant at {at:?}"
                    );
                    if at.is_some() {
                        assert_eq!(made.map(|(i, _, _)| i), at, "the planted failure is found");
                    }
                }
            }
        }
        assert_eq!(planted, 16);
    }

    /// The judge's AVX2 variant and its baseline one give the same verdicts at every bound:
    /// each output in turn set to the f32 just outside its interval, and just inside, in one
    /// lane of a quad.
    #[test]
    fn judge_variants_agree_at_the_bounds() {
        #[cfg(target_arch = "x86_64")]
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("note: no AVX2 here; the judge runs its baseline variant only");
        }
        let d = random_ramp(3, 256);
        let s = random_ramp(4, 8);
        let judge = ShadingJudge::new(&d, &s, 8);
        let cases = random_cases(11, 8_000);
        let reference: Vec<ShadingResult> =
            cases.iter().map(|c| reference_result(c, &d, &s)).collect();
        let mut outside = 0;
        for (q, quad) in cases.chunks_exact(4).enumerate() {
            let (k, j) = (q % 4, q % WORDS.len());
            let base = &reference[q * 4..q * 4 + 4];
            // The interval of output j, from the one-sample check of a NaN there.
            let Err(m) = judge.check(&quad[k], &set(&base[k], WORDS[j], f32::NAN)) else {
                panic!("NaN passed");
            };
            // A colour channel is compared as stored, and nothing above 1 is stored: where its
            // interval reaches 1, the end with values outside it is the lower one.
            let (lo, hi) = (m.interval.lo, m.interval.hi);
            let upper = j < 5 || hi < 1.0;
            if !upper && lo <= 0.0 {
                continue;
            }
            let mut inside = if upper { hi } else { lo } as f32;
            if upper && f64::from(inside) > hi {
                inside = inside.next_down();
            }
            if !upper && f64::from(inside) < lo {
                inside = inside.next_up();
            }
            let beyond = if upper {
                inside.next_up()
            } else {
                inside.next_down()
            };
            for (x, fails) in [(inside, false), (beyond, true)] {
                let mut results = base.to_vec();
                results[k] = set(&base[k], WORDS[j], x);
                let fast = judge
                    .first_failure(quad, &results)
                    .map(|(i, m)| (i, m.field));
                let baseline = judge
                    .first_failure_baseline(quad, &results)
                    .map(|(i, m)| (i, m.field));
                assert_eq!(fast, baseline, "case {}, {} = {x}", q * 4 + k, m.field);
                if fails && !m.interval.contains(x) {
                    assert_eq!(baseline, Some((k, m.field.clone())));
                    outside += 1;
                }
            }
        }
        assert!(outside > 1_900, "{outside}");
    }

    /// Colours are judged as the RGBA8 framebuffer keeps them: a result with every channel
    /// clamped to [0, 1] (as `clamp(c, 0.0, 1.0)` writes it) passes wherever the unclamped one
    /// does, in the one-sample check and the judging loops alike; a channel inside [0, 1] but
    /// outside its interval still fails, and so does a NaN or an alpha other than 1.
    #[test]
    fn colours_are_judged_as_the_framebuffer_keeps_them() {
        let d = random_ramp(5, 256);
        let s = random_ramp(6, 16);
        let judge = ShadingJudge::new(&d, &s, 8);
        let cases = random_cases(12, 4_000);
        let clamp = |c: [f32; 4]| c.map(|x| x.clamp(0.0, 1.0));
        let clamped: Vec<ShadingResult> = cases
            .iter()
            .map(|c| {
                let r = reference_result(c, &d, &s);
                ShadingResult {
                    phong: clamp(r.phong),
                    artsy: clamp(r.artsy),
                    ..r
                }
            })
            .collect();
        let saturated = clamped
            .iter()
            .zip(&cases)
            .filter(|(r, c)| reference_result(c, &d, &s).phong != r.phong)
            .count();
        assert!(saturated > 400, "only {saturated} cases saturate a channel");
        assert!(judge.first_failure(&cases, &clamped).is_none());
        assert!(judge.first_failure_baseline(&cases, &clamped).is_none());
        for (c, r) in cases.iter().zip(&clamped) {
            judge.check(c, r).unwrap();
        }
        // Moved a ten-thousandth beyond its interval (as stored) and still inside [0, 1], a
        // channel fails: the comparison inside [0, 1] is as precise as before.
        let mut moved = 0;
        for (c, r) in cases.iter().zip(&clamped) {
            let stored = judge.check(c, &set(r, 13, f32::NAN)).unwrap_err().interval;
            let y = if stored.lo > 1e-4 {
                stored.lo - 1e-4
            } else if stored.hi < 1.0 - 1e-4 {
                stored.hi + 1e-4
            } else {
                continue;
            };
            let Err(m) = judge.check(c, &set(r, 13, y as f32)) else {
                panic!("{y} passed outside [{}, {}]", stored.lo, stored.hi);
            };
            assert_eq!(m.field, "artsy.g");
            moved += 1;
        }
        assert!(moved > 3_900, "{moved}");
        let (c, r) = (&cases[0], &clamped[0]);
        for (word, field) in [(11, "phong.a"), (15, "artsy.a")] {
            let m = judge.check(c, &set(r, word, 0.0)).unwrap_err();
            assert_eq!(m.field, field);
            assert!(m.to_string().contains("alpha"), "{m}");
            assert!(judge
                .first_failure(&cases[..1], &[set(r, word, 0.0)])
                .is_some());
        }
        assert!(judge.check(c, &set(r, 8, f32::NAN)).is_err());
        // Above 1 is stored as 1: said so where a channel fails that way.
        let dark = cases
            .iter()
            .zip(&clamped)
            .find(|(_, r)| r.phong[0] < 0.9)
            .unwrap();
        let m = judge.check(dark.0, &set(dark.1, 8, 1.5)).unwrap_err();
        assert!(m.to_string().contains("1.5 (stored as 1)"), "{m}");
    }

    #[test]
    fn reference_results_pass_their_own_check() {
        let d = random_ramp(1, 256);
        let s = random_ramp(2, 256);
        for c in random_cases(3, 20_000) {
            let r = reference_result(&c, &d, &s);
            check_shading(&c, &r, &d, &s, 8).unwrap_or_else(|e| panic!("{e:?} for {c:?}"));
        }
    }
}
