//! The catalogue of known slips: the mistakes students of this assignment make, each a named
//! variant of the reference with exactly that one mistake, so that a failing shader can be told
//! which mistake explains what it computes.
//!
//! [`CATALOGUE`] is the one table of slips that the diagnosis, its tests, `docs/diagnosis.md` and
//! the report read: its name, the course file it is made in, the reference function it perturbs
//! and one sentence in the course's words. [`shade`] and [`outline_clip`] evaluate the reference
//! with any set of slips in the interval arithmetic of [`crate::bounds`] (the same WGSL accuracy
//! rules), so a variant's bounds are as sound as the correct reference's: a GPU value outside the
//! correct bounds but inside a variant's, on every case, is evidence for that variant.
//!
//! Where a variant computes something the specification leaves undefined (`pow` of a negative
//! base), its bound is [`ANY`]: every value, NaN too, is consistent with it there.

use crate::bounds::{self, sum_of_products};
use crate::cases::ShadingCase;
use crate::edge_mesh::EdgeVertex;
use crate::interval::{self as iv, Interval};
use crate::ramp::Ramp;
use crate::scene::Frame;

/// One known mistake.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Slip {
    /// n = normal_in_eye_space, not normalised after interpolation.
    NormalNotNormalised,
    /// l = normalize(light_in_eye_space): the light taken as a direction, not from the point.
    LightNotFromPoint,
    /// v = normalize(position): pointing away from the eye.
    ViewVectorReversed,
    /// h = normalize(1 + v): the digit 1 typed for the letter l.
    HalfVectorFromOne,
    /// h = l + v, not normalised.
    HalfVectorNotNormalised,
    /// The specular base is r·v with r the reflection of the light (Phong, not Blinn-Phong).
    ReflectionInsteadOfHalfVector,
    /// pow(h·n, s) without clamping h·n to 0 first.
    SpecularBaseUnclamped,
    /// The specular intensity max(h·n, 0), without the exponent s.
    ExponentMissing,
    /// h·n rescaled to 0.5·(h·n) + 0.5 before the exponent.
    SpecularBaseRescaled,
    /// kd·Id·(n·l) without max(·, 0).
    DiffuseUnclamped,
    /// The diffuse ramp read at n·l, not 0.5·(n·l) + 0.5.
    DiffuseCoordNotRescaled,
    /// The diffuse ramp read at 0.5·max(n·l, 0) + 0.5.
    DiffuseCoordClampedFirst,
    /// The specular ramp read at 0.5·x + 0.5 of the intensity x.
    SpecularCoordRescaled,
    /// The diffuse and specular ramps exchanged.
    RampsExchanged,
    /// The specular term without ks·Is.
    SpecularWithoutKsIs,
    /// The diffuse term without kd·Id.
    DiffuseWithoutKdId,
    /// ka where kd belongs in the diffuse term (the ambient term unchanged).
    DiffuseWithKa,
    /// No ambient term.
    AmbientMissing,
    /// ka where kd belongs and kd where ka belongs.
    KaKdExchanged,
    /// Ia where Id belongs and Id where Ia belongs.
    IaIdExchanged,
    /// The silhouette test on object-space normals and e = −vertex.
    SilhouetteInObjectSpace,
    /// The silhouette test with the fixed view direction (0, 0, 1) as e.
    FixedViewDirection,
    /// The face normals through the model-view matrix instead of the normal matrix.
    ModelViewAsNormalMatrix,
    /// The silhouette test inverted: vertices off the silhouette are displaced.
    SilhouetteTestInverted,
    /// thickness·normal added after the model-view matrix (in eye space).
    DisplacedInEyeSpace,
    /// thickness·(normal matrix · normal) added in eye space.
    DisplacedInEyeSpaceByEyeNormal,
    /// thickness·normal added after the projection (in clip space).
    DisplacedInClipSpace,
    /// The eye-space normal (normal matrix · normal) added to the object-space vertex.
    EyeNormalOnObjectVertex,
    /// The displacement by normal alone, not scaled by thickness.
    ThicknessMissing,
    /// Every vertex displaced, on the silhouette or not.
    EveryVertexDisplaced,
    /// No vertex displaced: the starter's outline shader.
    NoVertexDisplaced,
    /// The surface's normals through the model-view matrix instead of the normal matrix.
    SurfaceNormalsThroughModelView,
}

/// One row of the catalogue.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SlipInfo {
    /// The slip.
    pub slip: Slip,
    /// Its name in reports and JSON (`normal-not-normalised`).
    pub name: &'static str,
    /// The course files the mistake is made in.
    pub files: &'static [&'static str],
    /// The reference function it perturbs.
    pub perturbs: &'static str,
    /// What is wrong, in the course's words: one sentence.
    pub sentence: &'static str,
}

const FRAGMENT: &[&str] = &["phong.frag", "artsy.frag"];
const PHONG: &[&str] = &["phong.frag"];
const ARTSY: &[&str] = &["artsy.frag"];
const OUTLINE: &[&str] = &["outline.vert"];
const SURFACE: &[&str] = &["phong.vert", "artsy.vert"];

macro_rules! row {
    ($slip:ident, $name:literal, $files:expr, $perturbs:literal, $sentence:literal) => {
        SlipInfo {
            slip: Slip::$slip,
            name: $name,
            files: $files,
            perturbs: $perturbs,
            sentence: $sentence,
        }
    };
}

/// Every slip, with its name, files, the function it perturbs and its sentence.
pub const CATALOGUE: &[SlipInfo] = &[
    row!(NormalNotNormalised, "normal-not-normalised", FRAGMENT, "lighting_terms",
        "the interpolated normal is not normalised again: interpolation shortens it, so n·l and h·n come out too small between vertices (the handout's \"incorrect\" picture)"),
    row!(LightNotFromPoint, "light-not-from-point", FRAGMENT, "lighting_terms",
        "the light vector is not taken from the point: l should be normalize(light_in_eye_space - position_in_eye_space), not normalize(light_in_eye_space)"),
    row!(ViewVectorReversed, "view-vector-reversed", FRAGMENT, "lighting_terms",
        "the view vector points away from the eye: the eye is at the origin of eye space, so v = normalize(-position_in_eye_space)"),
    row!(HalfVectorFromOne, "half-vector-from-one", FRAGMENT, "lighting_terms",
        "the half vector adds 1 where it should add l: h = normalize(l + v), not normalize(1 + v)"),
    row!(HalfVectorNotNormalised, "half-vector-not-normalised", FRAGMENT, "lighting_terms",
        "the half vector is not normalised: h = normalize(l + v), not l + v"),
    row!(ReflectionInsteadOfHalfVector, "reflection-instead-of-half-vector", FRAGMENT, "lighting_terms",
        "the specular term uses the reflected light vector (Phong's r·v) where the assignment asks for the half vector (Blinn-Phong's h·n)"),
    row!(SpecularBaseUnclamped, "specular-base-unclamped", FRAGMENT, "specular_intensity",
        "h·n is not clamped to 0 before the exponent: pow of a negative number is undefined, so the specular term is wrong wherever h·n < 0"),
    row!(ExponentMissing, "exponent-missing", FRAGMENT, "specular_intensity",
        "the specular intensity is not raised to the power s: it should be max(h·n, 0)^s"),
    row!(SpecularBaseRescaled, "specular-base-rescaled", FRAGMENT, "specular_intensity",
        "h·n is rescaled to 0.5·(h·n) + 0.5 before the exponent: the specular intensity is max(h·n, 0)^s, with h·n as it is"),
    row!(DiffuseUnclamped, "diffuse-unclamped", PHONG, "blinn_phong",
        "the diffuse term is not clamped: kd·Id·max(n·l, 0), or the light behind the surface darkens it below the ambient term"),
    row!(DiffuseCoordNotRescaled, "diffuse-coord-not-rescaled", ARTSY, "diffuse_ramp_coord",
        "the diffuse ramp is read at n·l, which runs from -1 to 1: rescale it to 0.5·(n·l) + 0.5 so that -1 reads the left edge and 1 the right"),
    row!(DiffuseCoordClampedFirst, "diffuse-coord-clamped-first", ARTSY, "diffuse_ramp_coord",
        "n·l is clamped to 0 before it is rescaled, so the left half of the diffuse ramp (the light behind the surface) is never read: use 0.5·(n·l) + 0.5 unclamped"),
    row!(SpecularCoordRescaled, "specular-coord-rescaled", ARTSY, "specular_ramp_coord",
        "the specular ramp coordinate is rescaled; the handout says to use max(h·n, 0)^s directly, without rescaling"),
    row!(RampsExchanged, "ramps-exchanged", ARTSY, "artsy",
        "the diffuse and specular ramps are exchanged: diffuse_ramp is read with the diffuse coordinate, specular_ramp with the specular one"),
    row!(SpecularWithoutKsIs, "specular-without-ks-is", FRAGMENT, "blinn_phong",
        "the specular term lacks ks·Is: it should be ks·Is times the specular intensity (or the specular ramp's colour)"),
    row!(DiffuseWithoutKdId, "diffuse-without-kd-id", FRAGMENT, "blinn_phong",
        "the diffuse term lacks kd·Id: it should be kd·Id times the diffuse intensity (or the diffuse ramp's colour)"),
    row!(DiffuseWithKa, "diffuse-with-ka", FRAGMENT, "blinn_phong",
        "the diffuse term uses ka where it needs kd: the diffuse term is kd·Id·... (ka belongs to the ambient term only)"),
    row!(AmbientMissing, "ambient-missing", FRAGMENT, "blinn_phong",
        "the ambient term ka·Ia is missing"),
    row!(KaKdExchanged, "ka-kd-exchanged", FRAGMENT, "blinn_phong",
        "ka and kd are exchanged: the ambient term is ka·Ia and the diffuse term kd·Id·..."),
    row!(IaIdExchanged, "ia-id-exchanged", FRAGMENT, "blinn_phong",
        "Ia and Id are exchanged: the ambient term is ka·Ia and the diffuse term kd·Id·..."),
    row!(SilhouetteInObjectSpace, "silhouette-in-object-space", OUTLINE, "is_silhouette",
        "the silhouette test is made in object space: move the face normals into eye space with the normal matrix and take e = -(model_view_matrix · vertex)"),
    row!(FixedViewDirection, "fixed-view-direction", OUTLINE, "is_silhouette",
        "the silhouette test uses a fixed view direction: e must be the vector from the vertex to the eye, -position_in_eye_space, which changes from vertex to vertex"),
    row!(ModelViewAsNormalMatrix, "model-view-as-normal-matrix", OUTLINE, "eye_normal",
        "the face normals go through the model-view matrix: normals move into eye space with the normal matrix (the inverse transpose), which differs once the model is scaled unevenly"),
    row!(SilhouetteTestInverted, "silhouette-test-inverted", OUTLINE, "is_silhouette",
        "the silhouette test is inverted: an edge is on the silhouette when its two faces point to different sides of the eye (the signs of left_normal·e and right_normal·e differ)"),
    row!(DisplacedInEyeSpace, "displaced-in-eye-space", OUTLINE, "outline_displace",
        "the displacement is added in eye space; add thickness·normal to the vertex in object space, before the model-view matrix"),
    row!(DisplacedInEyeSpaceByEyeNormal, "displaced-in-eye-space-by-eye-normal", OUTLINE, "outline_displace",
        "the displacement is added in eye space along the eye-space normal; add thickness·normal to the vertex in object space, before the model-view matrix"),
    row!(DisplacedInClipSpace, "displaced-in-clip-space", OUTLINE, "outline_displace",
        "the displacement is added in clip space, after the projection; add thickness·normal to the vertex in object space"),
    row!(EyeNormalOnObjectVertex, "eye-normal-on-object-vertex", OUTLINE, "outline_displace",
        "the eye-space normal is added to the object-space vertex: displace by thickness·normal, the object-space normal, before any transform"),
    row!(ThicknessMissing, "thickness-missing", OUTLINE, "outline_displace",
        "the displacement is not scaled by thickness: the vertex moves by thickness·normal"),
    row!(EveryVertexDisplaced, "every-vertex-displaced", OUTLINE, "outline_vertex",
        "every edge is displaced, not only the silhouette edges (the handout's cow covered in black)"),
    row!(NoVertexDisplaced, "no-vertex-displaced", OUTLINE, "outline_vertex",
        "no vertex is displaced, so no outline is drawn: this is what the starter's outline.vert does"),
    row!(SurfaceNormalsThroughModelView, "surface-normals-through-model-view", SURFACE, "vs_surface",
        "the normal goes through the model-view matrix: normals move into eye space with the normal matrix (the inverse transpose), which differs once the model is scaled unevenly"),
];

impl Slip {
    /// The slip's row of [`CATALOGUE`].
    pub fn info(self) -> &'static SlipInfo {
        CATALOGUE
            .iter()
            .find(|row| row.slip == self)
            .expect("every slip has a row")
    }

    /// Its name (`normal-not-normalised`).
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// Whether it is made in the outline vertex stage.
    pub fn is_outline(self) -> bool {
        self.info().files == OUTLINE
    }

    /// The slip of that name.
    pub fn from_name(name: &str) -> Option<Slip> {
        CATALOGUE
            .iter()
            .find(|row| row.name == name)
            .map(|r| r.slip)
    }
}

/// The slips that can be made in `file` (a course file name, such as `phong.frag`).
pub fn slips_of(file: &str) -> Vec<Slip> {
    CATALOGUE
        .iter()
        .filter(|row| row.files.contains(&file))
        .map(|row| row.slip)
        .collect()
}

/// The matrices the reference rasterizer draws the surface with when `slips` are made in its
/// vertex stage: `frame` itself, or with the model-view matrix as its normal matrix.
pub fn surface_frame(frame: &Frame, slips: &[Slip]) -> Frame {
    let mut f = *frame;
    if slips.contains(&Slip::SurfaceNormalsThroughModelView) {
        f.normal_matrix = f.model_view;
    }
    f
}

/// Every value, NaN too: the bound where the computation is undefined.
pub const ANY: Interval = Interval {
    lo: f64::NEG_INFINITY,
    hi: f64::INFINITY,
};

/// Whether `x` is consistent with the bound `i` ([`ANY`] holds every value, NaN too).
pub fn holds(i: Interval, x: f32) -> bool {
    (i.lo == f64::NEG_INFINITY && i.hi == f64::INFINITY) || i.contains(x)
}

/// [`holds`] for a colour channel, both sides as the course's framebuffer keeps them
/// ([`bounds::stored_holds`]): a shader that clamps its colour is judged as one that does not.
pub fn colour_holds(i: Interval, x: f32) -> bool {
    is_any(i) || bounds::stored_holds(i, x)
}

/// The bounds of both colours of one shading sample, and of each colour's three terms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Colours {
    /// `blinn_phong`, per channel.
    pub phong: [Interval; 3],
    /// `artsy`, per channel.
    pub artsy: [Interval; 3],
    /// The Phong colour's ambient, diffuse and specular terms, per channel.
    pub phong_terms: [[Interval; 3]; 3],
    /// The artsy colour's ambient, diffuse and specular terms, per channel.
    pub artsy_terms: [[Interval; 3]; 3],
}

impl Colours {
    const UNDEFINED: Colours = Colours {
        phong: [ANY; 3],
        artsy: [ANY; 3],
        phong_terms: [[ANY; 3]; 3],
        artsy_terms: [[ANY; 3]; 3],
    };
}

/// The names of a colour's terms, in the order of [`Colours::phong_terms`].
pub const TERMS: [&str; 3] = ["ambient", "diffuse", "specular"];

/// `normalize(v)`, or `None` where v may be zero (undefined).
fn normalized(v: [Interval; 3]) -> Option<[Interval; 3]> {
    (iv::dot(v, v).lo > 0.0).then(|| iv::normalize(v))
}

fn point3(v: [f32; 4]) -> [Interval; 3] {
    iv::vec([v[0], v[1], v[2]])
}

fn is_any(i: Interval) -> bool {
    !(i.lo.is_finite() && i.hi.is_finite())
}

/// 0.5·x + 0.5 (a product and a sum, which may be fused).
fn rescale(x: Interval) -> Interval {
    bounds::diffuse_ramp_coord(x)
}

/// Bounds of both colours of `case` as the reference computes them with `slips` made (none:
/// the correct reference), on a sampler with `sub_texel_bits` of sub-texel precision.
pub fn shade(
    case: &ShadingCase,
    diffuse_ramp: &Ramp,
    specular_ramp: &Ramp,
    sub_texel_bits: u32,
    slips: &[Slip],
) -> Colours {
    shade_with(case, diffuse_ramp, specular_ramp, sub_texel_bits, slips)
        .unwrap_or(Colours::UNDEFINED)
}

fn shade_with(
    case: &ShadingCase,
    diffuse_ramp: &Ramp,
    specular_ramp: &Ramp,
    bits: u32,
    slips: &[Slip],
) -> Option<Colours> {
    use Slip::*;
    let has = |s: Slip| slips.contains(&s);
    let m = &case.shading;
    let p = point3(case.position_eye);
    let normal = point3(case.normal_eye);
    let light = point3(m.light_in_eye_space);
    // lighting_terms
    let n = if has(NormalNotNormalised) {
        normal
    } else {
        normalized(normal)?
    };
    let l = normalized(if has(LightNotFromPoint) {
        light
    } else {
        iv::sub(light, p)
    })?;
    let v = normalized(if has(ViewVectorReversed) {
        p
    } else {
        p.map(Interval::neg)
    })?;
    let sum = if has(HalfVectorFromOne) {
        iv::add([Interval::point(1.0); 3], v)
    } else {
        iv::add(l, v)
    };
    let h = if has(HalfVectorNotNormalised) {
        sum
    } else {
        normalized(sum)?
    };
    let n_dot_l = iv::dot(n, l);
    let base = if has(ReflectionInsteadOfHalfVector) {
        // r = reflect(-l, n) = 2(n·l)n - l.
        let two_ndl = n_dot_l.mul(Interval::point(2.0));
        let r: [Interval; 3] = std::array::from_fn(|c| two_ndl.mul(n[c]).sub(l[c]));
        iv::dot(r, v)
    } else {
        iv::dot(h, n)
    };
    // specular_intensity
    let base = if has(SpecularBaseRescaled) {
        rescale(base)
    } else {
        base
    };
    let specular = if has(ExponentMissing) {
        base.max(Interval::point(0.0))
    } else if has(SpecularBaseUnclamped) && base.lo < 0.0 {
        ANY
    } else {
        bounds::specular_intensity(base, m.shininess)
    };
    // An intensity beyond f32's range (pow of a base above 1, where the normal or the half
    // vector is not unit) overflows: the specification gives it no value.
    let specular = if specular.hi > f32::MAX as f64 || specular.lo.is_nan() || specular.hi.is_nan()
    {
        ANY
    } else {
        specular
    };
    let diffuse_term = if has(DiffuseUnclamped) {
        n_dot_l
    } else {
        n_dot_l.max(Interval::point(0.0))
    };
    // The ramp coordinates and lookups.
    let diffuse_coord = if has(DiffuseCoordNotRescaled) {
        n_dot_l
    } else if has(DiffuseCoordClampedFirst) {
        rescale(n_dot_l.max(Interval::point(0.0)))
    } else {
        rescale(n_dot_l)
    };
    let specular_coord = if has(SpecularCoordRescaled) {
        rescale(specular)
    } else {
        specular
    };
    let (dr, sr) = if has(RampsExchanged) {
        (specular_ramp, diffuse_ramp)
    } else {
        (diffuse_ramp, specular_ramp)
    };
    let lookup = |ramp: &Ramp, u: Interval| {
        if is_any(u) {
            [ANY; 3]
        } else {
            bounds::sample_ramp(ramp, u, bits)
        }
    };
    let d = lookup(dr, diffuse_coord);
    let s = lookup(sr, specular_coord);
    // The colour sums.
    let factor = |v: [f32; 4], c: usize| Interval::point(v[c]);
    // The three products of one channel: (ambient, diffuse, specular), each a list of
    // factors, or none where the term is missing.
    let factors = |c: usize, diffuse: Interval, specular: Interval| -> [Vec<Interval>; 3] {
        let (ka, kd) = if has(KaKdExchanged) {
            (factor(m.kd, c), factor(m.ka, c))
        } else {
            (factor(m.ka, c), factor(m.kd, c))
        };
        let (ia, id) = if has(IaIdExchanged) {
            (factor(m.id, c), factor(m.ia, c))
        } else {
            (factor(m.ia, c), factor(m.id, c))
        };
        let (ks, is) = (factor(m.ks, c), factor(m.is, c));
        let kd = if has(DiffuseWithKa) { ka } else { kd };
        [
            if has(AmbientMissing) {
                Vec::new()
            } else {
                vec![ka, ia]
            },
            if has(DiffuseWithoutKdId) {
                vec![diffuse]
            } else {
                vec![kd, id, diffuse]
            },
            if has(SpecularWithoutKsIs) {
                vec![specular]
            } else {
                vec![ks, is, specular]
            },
        ]
    };
    let undefined = |f: &[Vec<Interval>; 3]| f.iter().flatten().any(|i| is_any(*i));
    let colour = |c: usize, diffuse: Interval, specular: Interval| {
        let f = factors(c, diffuse, specular);
        if undefined(&f) {
            return ANY;
        }
        let terms: Vec<&[Interval]> = f
            .iter()
            .filter(|t| !t.is_empty())
            .map(Vec::as_slice)
            .collect();
        sum_of_products(&terms)
    };
    let terms = |c: usize, diffuse: Interval, specular: Interval| -> [Interval; 3] {
        let f = factors(c, diffuse, specular);
        std::array::from_fn(|k| {
            if f[k].is_empty() {
                Interval::point(0.0)
            } else if f[k].iter().any(|i| is_any(*i)) {
                ANY
            } else {
                sum_of_products(&[&f[k]])
            }
        })
    };
    let by_term = |per_channel: [[Interval; 3]; 3]| -> [[Interval; 3]; 3] {
        std::array::from_fn(|k| std::array::from_fn(|c| per_channel[c][k]))
    };
    Some(Colours {
        phong: std::array::from_fn(|c| colour(c, diffuse_term, specular)),
        artsy: std::array::from_fn(|c| colour(c, d[c], s[c])),
        phong_terms: by_term(std::array::from_fn(|c| terms(c, diffuse_term, specular))),
        artsy_terms: by_term(std::array::from_fn(|c| terms(c, d[c], s[c]))),
    })
}

/// `m · v` for a column-major matrix of f32 and a vector of intervals, in both associations a
/// shader may write for `proj · (model_view · p)`: returns the hull of `proj · (mv · p)` and
/// `(proj · mv) · p`.
fn clip_either_order(frame: &Frame, p: [Interval; 4]) -> [Interval; 4] {
    let eye = iv::mat4_mul_vec4(&frame.model_view, p);
    let nested = iv::mat4_mul_vec4(&frame.proj, eye);
    // (proj · mv) column by column: proj · (column j of mv).
    let columns: [[Interval; 4]; 4] =
        std::array::from_fn(|j| iv::mat4_mul_vec4(&frame.proj, iv::vec(frame.model_view[j])));
    let product: [Interval; 4] =
        std::array::from_fn(|row| iv::dot(std::array::from_fn(|j| columns[j][row]), p));
    std::array::from_fn(|c| nested[c].hull(product[c]))
}

/// Bounds of the clip position the outline vertex stage writes for `v` with `slips` made (none:
/// the correct reference), or `None` where its silhouette decision may go either way.
pub fn outline_clip(frame: &Frame, v: &EdgeVertex, slips: &[Slip]) -> Option<[Interval; 4]> {
    use Slip::*;
    let has = |s: Slip| slips.contains(&s);
    let one = Interval::point(1.0);
    let zero = Interval::point(0.0);
    let [px, py, pz] = iv::vec(v.position);
    let position = [px, py, pz, one];
    let eye_position = iv::mat4_mul_vec4(&frame.model_view, position);
    let e = if has(FixedViewDirection) {
        [zero, zero, one]
    } else if has(SilhouetteInObjectSpace) {
        [px.neg(), py.neg(), pz.neg()]
    } else {
        [
            eye_position[0].neg(),
            eye_position[1].neg(),
            eye_position[2].neg(),
        ]
    };
    let face = |n: [f32; 3]| -> [Interval; 3] {
        let [x, y, z] = iv::vec(n);
        if has(SilhouetteInObjectSpace) {
            return [x, y, z];
        }
        let matrix = if has(ModelViewAsNormalMatrix) {
            &frame.model_view
        } else {
            &frame.normal_matrix
        };
        let r = iv::mat4_mul_vec4(matrix, [x, y, z, zero]);
        [r[0], r[1], r[2]]
    };
    let left = iv::dot(face(v.left_normal), e);
    let right = iv::dot(face(v.right_normal), e);
    if left.contains_zero() || right.contains_zero() {
        return None;
    }
    let silhouette = (left.lo > 0.0) != (right.lo > 0.0);
    let displaced = if has(EveryVertexDisplaced) {
        true
    } else if has(NoVertexDisplaced) {
        false
    } else {
        silhouette != has(SilhouetteTestInverted)
    };
    if !displaced {
        return Some(clip_either_order(frame, position));
    }
    let t = if has(ThicknessMissing) {
        one
    } else {
        Interval::point(frame.thickness)
    };
    let offset = |n: [Interval; 3]| -> [Interval; 3] { std::array::from_fn(|c| t.mul(n[c])) };
    let normal = iv::vec(v.normal);
    Some(
        if has(DisplacedInEyeSpace) || has(DisplacedInEyeSpaceByEyeNormal) {
            let d = if has(DisplacedInEyeSpaceByEyeNormal) {
                let r = iv::mat4_mul_vec4(
                    &frame.normal_matrix,
                    [normal[0], normal[1], normal[2], zero],
                );
                offset([r[0], r[1], r[2]])
            } else {
                offset(normal)
            };
            let eye = std::array::from_fn(|c| {
                if c < 3 {
                    eye_position[c].add(d[c])
                } else {
                    eye_position[c]
                }
            });
            iv::mat4_mul_vec4(&frame.proj, eye)
        } else if has(DisplacedInClipSpace) {
            let d = offset(normal);
            let clip = clip_either_order(frame, position);
            std::array::from_fn(|c| if c < 3 { clip[c].add(d[c]) } else { clip[c] })
        } else {
            let n = if has(EyeNormalOnObjectVertex) {
                let r = iv::mat4_mul_vec4(
                    &frame.normal_matrix,
                    [normal[0], normal[1], normal[2], zero],
                );
                [r[0], r[1], r[2]]
            } else {
                normal
            };
            let d = offset(n);
            clip_either_order(frame, [px.add(d[0]), py.add(d[1]), pz.add(d[2]), one])
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    #[test]
    fn every_slip_has_one_row_with_a_unique_name() {
        for row in CATALOGUE {
            assert_eq!(row.slip.info(), row);
            assert_eq!(Slip::from_name(row.name), Some(row.slip));
            assert!(row.sentence.len() > 20, "{}", row.name);
        }
        let mut names: Vec<_> = CATALOGUE.iter().map(|r| r.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), CATALOGUE.len());
    }

    fn case() -> ShadingCase {
        let scene = Scene::course_default();
        ShadingCase {
            position_eye: [0.2, -0.1, -2.5, 1.0],
            normal_eye: [0.3, 0.2, 0.6, 0.0],
            shading: scene.shading(),
        }
    }

    #[test]
    fn the_correct_reference_holds_the_f32_reference() {
        use crate::blinn_phong::{blinn_phong, lighting_terms};
        use glam::Vec3;
        let c = case();
        let ramp = Ramp::grey((0..=255).map(|x| x as u8));
        let t = lighting_terms(
            Vec3::from_slice(&c.position_eye[..3]),
            Vec3::from_slice(&c.normal_eye[..3]),
            Vec3::from_slice(&c.shading.light_in_eye_space[..3]),
        );
        let phong = blinn_phong(t, &c.shading);
        let bounds = shade(&c, &ramp, &ramp, 8, &[]);
        for k in 0..3 {
            assert!(
                holds(bounds.phong[k], phong[k]),
                "{k}: {:?} {phong}",
                bounds.phong[k]
            );
        }
    }

    #[test]
    fn each_shading_slip_changes_some_colour() {
        // With distinct ramps and materials, every slip moves some output of a generic case
        // out of the correct bounds (or makes it undefined), so each can be told apart.
        let mut c = case();
        c.shading.ka = [0.2, 0.3, 0.4, 1.0];
        c.shading.kd = [0.5, 0.6, 0.7, 1.0];
        c.shading.ks = [0.8, 0.7, 0.6, 1.0];
        c.shading.ia = [0.25, 0.25, 0.25, 1.0];
        c.shading.id = [0.6, 0.6, 0.6, 1.0];
        c.shading.is = [0.9, 0.9, 0.9, 1.0];
        c.shading.shininess = 3.0;
        let mut behind = c;
        behind.shading.light_in_eye_space = [0.0, 0.0, -10.0, 1.0];
        let d = Ramp::grey((0..=255).map(|x| ((x as f32 / 255.0).powf(0.6) * 255.0) as u8));
        let s = Ramp::grey((0..=255).map(|x| ((x as f32 / 255.0).powf(2.0) * 255.0) as u8));
        for row in CATALOGUE
            .iter()
            .filter(|r| r.files.iter().any(|f| f.ends_with(".frag")))
        {
            let moved = [c, behind].iter().any(|case| {
                let right = shade(case, &d, &s, 8, &[]);
                let wrong = shade(case, &d, &s, 8, &[row.slip]);
                (0..3).any(|k| {
                    let apart = |a: Interval, b: Interval| is_any(b) || a.hi < b.lo || b.hi < a.lo;
                    apart(right.phong[k], wrong.phong[k]) || apart(right.artsy[k], wrong.artsy[k])
                })
            });
            assert!(moved, "{} changes nothing here", row.name);
        }
    }
}
