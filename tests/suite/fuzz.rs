//! Fuzzing the loaders: arbitrary bytes and mutated valid files through the OBJ parser, the
//! edge-mesh build and the silhouette test, and through the ramp decoder.
//!
//! The property is the same everywhere: no panic, and either a sane result (finite positions
//! in the unit box, unit normals, indices in range, an edge mesh whose counts add up) or an
//! error of one short line that starts with the file's name. Each test prints how many inputs
//! it ran and how long it took (`docs/bad-input.md`). Case counts keep each test to a few
//! seconds in release on two cores; set `ARTRENDER_FUZZ_SCALE=N` to run N times as many for a
//! deeper search. A failing case is shrunk and its seed kept in `tests/regressions/<test>.txt`.

use std::cell::Cell;
use std::path::Path;
use std::time::Instant;

use artrender::assets::obj::{parse_obj_bytes, parse_obj_str};
use artrender::assets::ramps::{decode_ramp, MAX_RAMP_WIDTH};
use artrender::reference::camera::Transforms;
use artrender::reference::edge_mesh::EdgeMesh;
use artrender::reference::mesh::Mesh;
use artrender::reference::ramp::sample_ramp;
use artrender::reference::scene::Scene;
use artrender::reference::silhouette::{eye_normal, is_silhouette};
use artrender::Error;
use glam::Vec3;
use image::codecs::png::PngEncoder;
use image::{ExtendedColorType, ImageEncoder};
use proptest::prelude::*;
use proptest::sample::{select, Index};
use proptest::test_runner::{Config, FileFailurePersistence, TestCaseError, TestRunner};

/// Runs `check` on `cases` inputs from `strategy`, then prints how many ran, how many the
/// loader accepted (`check` returns true for those) and the time taken.
fn fuzz<S: Strategy>(
    name: &str,
    cases: u32,
    strategy: S,
    check: impl Fn(S::Value) -> Result<bool, TestCaseError>,
) {
    let scale: u32 = std::env::var("ARTRENDER_FUZZ_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let config = Config {
        cases: cases.saturating_mul(scale),
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            // proptest wants a `&'static str`; one small string per test is no leak to mind.
            Box::leak(format!("tests/regressions/{name}.txt").into_boxed_str()),
        ))),
        ..Config::default()
    };
    let (ran, accepted) = (Cell::new(0u64), Cell::new(0u64));
    let start = Instant::now();
    let result = TestRunner::new(config).run(&strategy, |input| {
        ran.set(ran.get() + 1);
        accepted.set(accepted.get() + u64::from(check(input)?));
        Ok(())
    });
    eprintln!(
        "{name}: {} inputs ({} accepted, the rest refused) in {:.2} s",
        ran.get(),
        accepted.get(),
        start.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
}

// ---------------------------------------------------------------------------------------------
// Mutations.

/// One edit of a file's bytes or lines; positions are taken modulo the current length.
#[derive(Clone, Debug)]
enum Edit {
    /// XOR one byte with a non-zero mask.
    Flip(Index, u8),
    /// Insert bytes.
    Insert(Index, Vec<u8>),
    /// Delete up to `n` bytes.
    Delete(Index, usize),
    /// Copy up to `n` bytes from one place to another.
    Duplicate(Index, usize, Index),
    /// Delete a line.
    DeleteLine(Index),
    /// Repeat a line after itself.
    DuplicateLine(Index),
    /// Swap two lines.
    SwapLines(Index, Index),
    /// Replace a line's `n`th word with another.
    ReplaceWord(Index, Index, &'static str),
}

/// Words that sit at the edges of what the parsers accept.
const WORDS: &[&str] = &[
    "0",
    "-0",
    "+1",
    "1",
    "2",
    "3",
    "-1",
    "-3",
    "-9",
    "7",
    "99999999999999999999999",
    "-99999999999999999999999",
    "nan",
    "inf",
    "-inf",
    "1e39",
    "1e-45",
    "3.4e38",
    "-3.4e38",
    "0.5",
    "/",
    "//",
    "1/1/1",
    "1//1",
    "-1/-1/-1",
    "2/1",
    "1/2/3/4",
    "#",
    "",
    "f",
    "v",
    "vn",
    "vt",
    "o",
    "\u{feff}",
    "\r",
    "\0",
    "é",
    "\u{fffd}",
    "0x10",
];

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<Index>(), 1..=255u8).prop_map(|(i, m)| Edit::Flip(i, m)),
        (any::<Index>(), proptest::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(i, b)| Edit::Insert(i, b)),
        (any::<Index>(), 1..32usize).prop_map(|(i, n)| Edit::Delete(i, n)),
        (any::<Index>(), 1..64usize, any::<Index>()).prop_map(|(i, n, j)| Edit::Duplicate(i, n, j)),
        any::<Index>().prop_map(Edit::DeleteLine),
        any::<Index>().prop_map(Edit::DuplicateLine),
        (any::<Index>(), any::<Index>()).prop_map(|(i, j)| Edit::SwapLines(i, j)),
        (any::<Index>(), any::<Index>(), select(WORDS))
            .prop_map(|(i, j, w)| Edit::ReplaceWord(i, j, w)),
    ]
}

fn apply(bytes: &mut Vec<u8>, edit: &Edit) {
    let len = bytes.len();
    let at = |i: &Index| if len == 0 { 0 } else { i.index(len) };
    match edit {
        Edit::Flip(i, mask) if len > 0 => bytes[at(i)] ^= mask,
        Edit::Flip(..) => {}
        Edit::Insert(i, new) => {
            let p = at(i);
            bytes.splice(p..p, new.iter().copied());
        }
        Edit::Delete(i, n) => {
            let p = at(i);
            bytes.drain(p..(p + n).min(len));
        }
        Edit::Duplicate(i, n, j) => {
            let p = at(i);
            let copy = bytes[p..(p + n).min(len)].to_vec();
            let q = at(j);
            bytes.splice(q..q, copy);
        }
        _ => {
            let mut lines: Vec<Vec<u8>> =
                bytes.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect();
            let n = lines.len();
            match edit {
                Edit::DeleteLine(i) => {
                    lines.remove(i.index(n));
                }
                Edit::DuplicateLine(i) => {
                    let k = i.index(n);
                    lines.insert(k, lines[k].clone());
                }
                Edit::SwapLines(i, j) => lines.swap(i.index(n), j.index(n)),
                Edit::ReplaceWord(i, j, word) => {
                    let k = i.index(n);
                    let mut words: Vec<Vec<u8>> =
                        lines[k].split(|&b| b == b' ').map(<[u8]>::to_vec).collect();
                    let w = j.index(words.len());
                    words[w] = word.as_bytes().to_vec();
                    lines[k] = words.join(&b' ');
                }
                _ => unreachable!("byte edits are handled above"),
            }
            *bytes = lines.join(&b'\n');
        }
    }
}

/// A base file and a list of edits applied to it in order.
fn mutated(bases: Vec<Vec<u8>>, edits: usize) -> impl Strategy<Value = Vec<u8>> {
    (select(bases), proptest::collection::vec(edit(), 1..=edits)).prop_map(|(mut bytes, list)| {
        for e in &list {
            apply(&mut bytes, e);
        }
        bytes
    })
}

// ---------------------------------------------------------------------------------------------
// OBJ.

const OBJ_ORIGIN: &str = "fuzz.obj";

/// Valid files that between them use every statement and corner form the parser knows.
fn obj_bases() -> Vec<Vec<u8>> {
    let cube = "# cube\nmtllib cube.mtl\no cube\n\
                v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n\
                vn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 0 1 0\nvn -1 0 0\nvn 1 0 0\n\
                usemtl red\ns off\n\
                f 1//1 3//1 4//1 2//1\nf 5//2 6//2 8//2 7//2\nf 1//3 2//3 6//3 5//3\n\
                f 3//4 7//4 8//4 4//4\nf 1//5 5//5 7//5 3//5\nf 2//6 4//6 8//6 6//6\n";
    let tetrahedron = "v 0 0 0\nv 1 0 0 1\nv 0 1 0 0.5 0.5 0.5\nv 0 0 1\n\
                       vt 0 0\nvt 1 0\nvt 0 1 0\n\
                       f 1/1 3/3 2/2\nf 1/1/ 2/2 4/3\nf 1 4 3\nf 2/2 3/3 4/1\n";
    let relative = "g a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf -3//-1 -2//-1 -1//-1\n\
                    g b\nv 1 1 0\nf -3 -2 -1\r\nl 1 2\np 3\nf 1 1 2\nf 2 1 3\nf 2 1 4\n";
    [cube, tetrahedron, relative]
        .map(|s| s.as_bytes().to_vec())
        .to_vec()
}

/// The fixed view every edge vertex is classified under.
fn camera() -> Transforms {
    Scene::course_default().transforms(1.0)
}

/// Checks a mesh, its edge mesh and the silhouette decision of every edge vertex.
fn check_mesh(mesh: &Mesh, t: &Transforms) -> Result<(), TestCaseError> {
    prop_assert!(mesh.validate().is_ok(), "{:?}", mesh.validate());
    prop_assert!(!mesh.triangles.is_empty());
    for p in &mesh.positions {
        prop_assert!(
            p.abs().max_element() <= 0.5 + 1e-6,
            "{p} outside the unit box"
        );
    }
    for n in &mesh.normals {
        prop_assert!((n.length() - 1.0).abs() < 1e-5, "normal {n} is not unit");
    }
    let edges = EdgeMesh::build(mesh);
    let quads = edges.edge_count();
    prop_assert_eq!(edges.vertices.len(), 4 * quads);
    prop_assert_eq!(edges.triangles.len(), 2 * quads);
    prop_assert!(edges.degenerate_triangles <= mesh.triangles.len());
    // Every half-edge of a drawn triangle either opens a quad or closes one.
    let half_edges = 3 * (mesh.triangles.len() - edges.degenerate_triangles);
    prop_assert!(edges.boundary_edges <= quads);
    prop_assert_eq!(half_edges, 2 * quads - edges.boundary_edges);
    prop_assert!(edges
        .triangles
        .iter()
        .flatten()
        .all(|&i| (i as usize) < edges.vertices.len()));
    for v in &edges.vertices {
        let left = Vec3::from(v.left_normal);
        let right = Vec3::from(v.right_normal);
        prop_assert!(Vec3::from(v.position).is_finite() && Vec3::from(v.normal).is_finite());
        prop_assert!((left.length() - 1.0).abs() < 1e-5);
        prop_assert!((right.length() - 1.0).abs() < 1e-5);
        let position_eye = t.model_view.transform_point3(Vec3::from(v.position));
        let left_eye = eye_normal(t.normal_matrix, left);
        let right_eye = eye_normal(t.normal_matrix, right);
        prop_assert!(position_eye.is_finite() && left_eye.is_finite() && right_eye.is_finite());
        let silhouette = is_silhouette(position_eye, left_eye, right_eye);
        // A boundary quad (right = −left) faces both ways, so it is always a silhouette unless
        // the eye lies exactly in its face's plane.
        if right == -left && left_eye.dot(-position_eye) != 0.0 {
            prop_assert!(silhouette, "a boundary edge was not a silhouette");
        }
    }
    Ok(())
}

/// Checks an OBJ error: one short line naming the file, and a line number inside the file.
fn check_obj_error(e: &Error, text_lines: usize) -> Result<(), TestCaseError> {
    let message = e.to_string();
    let prefix = format!("{OBJ_ORIGIN}: malformed OBJ: ");
    prop_assert!(message.starts_with(&prefix), "{message}");
    prop_assert!(
        !message.contains('\n') && !message.contains('\r'),
        "{message:?}"
    );
    prop_assert!(message.chars().count() < 300, "{message:?}");
    if let Some(rest) = message[prefix.len()..].strip_prefix("line ") {
        let number: usize = rest.split(':').next().unwrap_or("").parse().unwrap_or(0);
        prop_assert!((1..=text_lines).contains(&number), "{message}");
    }
    Ok(())
}

/// Checks the outcome of one OBJ input; true if it was accepted.
fn check_obj(
    result: artrender::error::Result<Mesh>,
    lines: usize,
    t: &Transforms,
) -> Result<bool, TestCaseError> {
    match result {
        Ok(mesh) => check_mesh(&mesh, t).map(|()| true),
        Err(e) => check_obj_error(&e, lines).map(|()| false),
    }
}

fn check_obj_bytes(bytes: &[u8], t: &Transforms) -> Result<bool, TestCaseError> {
    let lines = bytes.split(|&b| b == b'\n').count();
    check_obj(parse_obj_bytes(bytes, Path::new(OBJ_ORIGIN)), lines, t)
}

fn check_obj_text(text: &str, t: &Transforms) -> Result<bool, TestCaseError> {
    let lines = text.split('\n').count();
    check_obj(parse_obj_str(text, Path::new(OBJ_ORIGIN)), lines, t)
}

#[test]
fn fuzz_obj_arbitrary_bytes() {
    let t = camera();
    fuzz(
        "fuzz_obj_arbitrary_bytes",
        200_000,
        proptest::collection::vec(any::<u8>(), 0..512),
        |bytes| check_obj_bytes(&bytes, &t),
    );
}

#[test]
fn fuzz_obj_arbitrary_text() {
    let t = camera();
    // Any Unicode, and printable ASCII with line breaks, which looks more like OBJ.
    let text = prop_oneof![
        any::<String>(),
        "[ -~\n]{0,400}",
        "([vnft/ 0-9.eE+-]{0,24}\n){0,24}",
    ];
    fuzz("fuzz_obj_arbitrary_text", 100_000, text, |text| {
        check_obj_text(&text, &t)
    });
}

#[test]
fn fuzz_obj_mutated_files() {
    let t = camera();
    fuzz(
        "fuzz_obj_mutated_files",
        200_000,
        mutated(obj_bases(), 8),
        |bytes| check_obj_bytes(&bytes, &t),
    );
}

#[test]
fn fuzz_obj_random_statements() {
    let t = camera();
    // Statements built from OBJ's grammar with mostly valid words, so that many files get
    // through the parser whole and reach the edge mesh with odd shapes: repeated and
    // collinear corners, shared and flipped edges, relative indices, polygons.
    let number = select(&["0", "1", "-1", "0.5", "2", "-3.25", "1e-3", "+4", "-0"][..]);
    let corner = prop_oneof![
        8 => select(&["1", "2", "3", "4", "5", "-1", "-2", "-3"][..]),
        1 => select(&["1/1", "2/1/1", "3//1", "-1//-1", "4/-1/1"][..]),
    ];
    let vertex = |keyword: &'static str, n: usize| {
        proptest::collection::vec(number.clone(), n)
            .prop_map(move |w| format!("{keyword} {}", w.join(" ")))
    };
    // Each bad line is one of the errors the parser reports, or a line it skips.
    let bad = select(
        &[
            "v nan 0 0",
            "v 1 2",
            "v 1 0 0 0",
            "vn inf 0 0",
            "vn 1 0",
            "vt",
            "f 1",
            "f 0 1 2",
            "f 99 1 2",
            "f -99 1 2",
            "f 1/2/3/4 1 2",
            "f / 1 2",
            "hello",
            "v 1e39 0 0",
        ][..],
    );
    let line = prop_oneof![
        40 => vertex("v", 3),
        10 => vertex("vn", 3),
        5 => vertex("vt", 2),
        30 => proptest::collection::vec(corner, 3..=5).prop_map(|w| format!("f {}", w.join(" "))),
        5 => select(&["o a", "g b", "s 1", "usemtl m", "mtllib x.mtl", "# c", "l 1 2", "p 1", ""][..])
            .prop_map(String::from),
        1 => bad.prop_map(String::from),
    ];
    let files = proptest::collection::vec(line, 0..32);
    fuzz("fuzz_obj_random_statements", 200_000, files, |lines| {
        let text: String = lines.iter().map(|line| format!("{line}\n")).collect();
        check_obj_text(&text, &t)
    });
}

// ---------------------------------------------------------------------------------------------
// Ramps.

const RAMP_ORIGIN: &str = "fuzz.png";
const SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";

fn encode(data: &[u8], width: u32, height: u32, color: ExtendedColorType) -> Vec<u8> {
    let mut out = Vec::new();
    PngEncoder::new(&mut out)
        .write_image(data, width, height, color)
        .unwrap();
    out
}

fn encode_png(
    data: &[u8],
    (width, height): (u32, u32),
    color: png::ColorType,
    depth: png::BitDepth,
    palette: Option<(&[u8], &[u8])>,
) -> Vec<u8> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(color);
    encoder.set_depth(depth);
    if let Some((plte, trns)) = palette {
        encoder.set_palette(plte.to_vec());
        encoder.set_trns(trns.to_vec());
    }
    let mut writer = encoder.write_header().unwrap();
    writer.write_image_data(data).unwrap();
    writer.finish().unwrap();
    out
}

/// Small valid PNGs of several colour types and depths.
fn png_bases() -> Vec<Vec<u8>> {
    let pattern = |n: usize| (0..n).map(|i| (i * 37 % 256) as u8).collect::<Vec<u8>>();
    vec![
        encode(&pattern(13 * 6 * 3), 13, 6, ExtendedColorType::Rgb8),
        encode(&pattern(5 * 3 * 2), 5, 3, ExtendedColorType::L16),
        encode(&pattern(4 * 2 * 2), 4, 2, ExtendedColorType::La8),
        encode(&pattern(3 * 3 * 8), 3, 3, ExtendedColorType::Rgba16),
        encode(&pattern(16), 16, 1, ExtendedColorType::L8),
        encode_png(
            &[0, 1, 2, 3, 3, 2, 1, 0],
            (4, 2),
            png::ColorType::Indexed,
            png::BitDepth::Eight,
            Some((&[255, 0, 0, 0, 255, 0, 0, 0, 255, 9, 9, 9], &[0, 128])),
        ),
        encode_png(
            &[0b1010_1010, 0b1000_0000, 0b0101_0101, 0],
            (9, 2),
            png::ColorType::Grayscale,
            png::BitDepth::One,
            None,
        ),
    ]
}

/// Checks the outcome of one ramp input; true if it was accepted.
fn check_ramp(bytes: &[u8]) -> Result<bool, TestCaseError> {
    match decode_ramp(bytes, Path::new(RAMP_ORIGIN)) {
        Ok(ramp) => {
            prop_assert!((1..=MAX_RAMP_WIDTH as usize).contains(&ramp.width()));
            for u in [0.0, 0.37, 1.0] {
                let c = sample_ramp(&ramp, u);
                prop_assert!(c.is_finite() && c.min_element() >= 0.0 && c.max_element() <= 1.0);
            }
            Ok(true)
        }
        Err(e) => {
            let message = e.to_string();
            let prefix = format!("{RAMP_ORIGIN}: unreadable ramp image: ");
            prop_assert!(message.starts_with(&prefix), "{message}");
            prop_assert!(message.len() > prefix.len(), "{message}");
            prop_assert!(!message.contains('\n'), "{message:?}");
            prop_assert!(!message.contains("ChunkType {"), "{message}");
            prop_assert!(!message.contains("panicked"), "{message}");
            Ok(false)
        }
    }
}

#[test]
fn fuzz_ramp_arbitrary_bytes() {
    // Plain bytes are refused at the signature; behind a PNG signature they reach the decoder.
    let bytes = (
        any::<bool>(),
        proptest::collection::vec(any::<u8>(), 0..512),
    )
        .prop_map(|(signed, mut bytes)| {
            if signed {
                bytes.splice(0..0, SIGNATURE.iter().copied());
            }
            bytes
        });
    fuzz("fuzz_ramp_arbitrary_bytes", 200_000, bytes, |bytes| {
        check_ramp(&bytes)
    });
}

#[test]
fn fuzz_ramp_mutated_pngs() {
    fuzz(
        "fuzz_ramp_mutated_pngs",
        200_000,
        mutated(png_bases(), 4),
        |bytes| check_ramp(&bytes),
    );
}

/// A PNG's chunks: type and data, without lengths and checksums.
fn chunks(png: &[u8]) -> Vec<([u8; 4], Vec<u8>)> {
    let mut out = Vec::new();
    let mut at = SIGNATURE.len();
    while at + 12 <= png.len() {
        let len = u32::from_be_bytes(png[at..at + 4].try_into().unwrap()) as usize;
        let kind = png[at + 4..at + 8].try_into().unwrap();
        out.push((kind, png[at + 8..at + 8 + len].to_vec()));
        at += 12 + len;
    }
    out
}

/// Chunks back into a PNG, with correct lengths and checksums.
fn assemble(chunks: &[([u8; 4], Vec<u8>)]) -> Vec<u8> {
    let mut out = SIGNATURE.to_vec();
    for (kind, data) in chunks {
        out.extend((data.len() as u32).to_be_bytes());
        let start = out.len();
        out.extend(kind);
        out.extend(data);
        let crc = crc32(&out[start..]);
        out.extend(crc.to_be_bytes());
    }
    out
}

/// CRC-32 as PNG chunks use it (ISO 3309, reflected, polynomial 0xEDB88320).
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = u32::MAX;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xedb8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// One edit of a PNG's chunk structure; the checksums are fixed afterwards, so the decoder
/// gets past them to the contents.
#[derive(Clone, Debug)]
enum ChunkEdit {
    /// New IHDR fields: width, height, bit depth, colour type, interlace method.
    Header(u32, u32, u8, u8, u8),
    /// XOR one byte of a chunk's data.
    Flip(Index, Index, u8),
    /// Cut a chunk's data short.
    Truncate(Index, Index),
    Drop(Index),
    Repeat(Index),
    Swap(Index, Index),
    /// A new chunk of a type the decoder knows, with arbitrary data.
    Insert(Index, [u8; 4], Vec<u8>),
}

fn chunk_edit() -> impl Strategy<Value = ChunkEdit> {
    let side = prop_oneof![
        select(
            &[
                0,
                1,
                2,
                3,
                7,
                13,
                255,
                8192,
                8193,
                65536,
                65537,
                100_000,
                1 << 31,
                u32::MAX
            ][..]
        ),
        any::<u32>(),
        1..64u32,
    ];
    const KINDS: &[[u8; 4]] = &[
        *b"IHDR", *b"PLTE", *b"tRNS", *b"IDAT", *b"IEND", *b"gAMA", *b"sRGB", *b"iCCP", *b"zTXt",
        *b"iTXt", *b"acTL", *b"fcTL", *b"fdAT", *b"sBIT", *b"bKGD",
    ];
    prop_oneof![
        (
            side.clone(),
            side,
            select(&[0, 1, 2, 3, 4, 8, 16, 255][..]),
            select(&[0, 1, 2, 3, 4, 5, 6, 7][..]),
            select(&[0, 1, 2][..]),
        )
            .prop_map(|(w, h, d, c, i)| ChunkEdit::Header(w, h, d, c, i)),
        (any::<Index>(), any::<Index>(), 1..=255u8).prop_map(|(c, i, m)| ChunkEdit::Flip(c, i, m)),
        (any::<Index>(), any::<Index>()).prop_map(|(c, i)| ChunkEdit::Truncate(c, i)),
        any::<Index>().prop_map(ChunkEdit::Drop),
        any::<Index>().prop_map(ChunkEdit::Repeat),
        (any::<Index>(), any::<Index>()).prop_map(|(i, j)| ChunkEdit::Swap(i, j)),
        (
            any::<Index>(),
            select(KINDS),
            proptest::collection::vec(any::<u8>(), 0..48)
        )
            .prop_map(|(i, k, d)| ChunkEdit::Insert(i, k, d)),
    ]
}

fn apply_chunk_edit(chunks: &mut Vec<([u8; 4], Vec<u8>)>, edit: &ChunkEdit) {
    let n = chunks.len();
    if n == 0 {
        if let ChunkEdit::Insert(_, kind, data) = edit {
            chunks.push((*kind, data.clone()));
        }
        return;
    }
    match edit {
        ChunkEdit::Header(w, h, depth, color, interlace) => {
            if let Some((_, data)) = chunks.iter_mut().find(|(k, _)| k == b"IHDR") {
                let mut new = Vec::with_capacity(13);
                new.extend(w.to_be_bytes());
                new.extend(h.to_be_bytes());
                new.extend([*depth, *color, 0, 0, *interlace]);
                *data = new;
            }
        }
        ChunkEdit::Flip(c, i, mask) => {
            let data = &mut chunks[c.index(n)].1;
            if !data.is_empty() {
                let k = i.index(data.len());
                data[k] ^= mask;
            }
        }
        ChunkEdit::Truncate(c, i) => {
            let data = &mut chunks[c.index(n)].1;
            let keep = i.index(data.len() + 1);
            data.truncate(keep);
        }
        ChunkEdit::Drop(c) => {
            chunks.remove(c.index(n));
        }
        ChunkEdit::Repeat(c) => {
            let k = c.index(n);
            chunks.insert(k, chunks[k].clone());
        }
        ChunkEdit::Swap(i, j) => chunks.swap(i.index(n), j.index(n)),
        ChunkEdit::Insert(i, kind, data) => chunks.insert(i.index(n + 1), (*kind, data.clone())),
    }
}

#[test]
fn fuzz_ramp_mutated_chunks() {
    let bases: Vec<Vec<([u8; 4], Vec<u8>)>> = png_bases().iter().map(|p| chunks(p)).collect();
    let strategy = (
        select(bases),
        proptest::collection::vec(chunk_edit(), 1..=4),
    )
        .prop_map(|(mut chunks, edits)| {
            for e in &edits {
                apply_chunk_edit(&mut chunks, e);
            }
            assemble(&chunks)
        });
    fuzz("fuzz_ramp_mutated_chunks", 200_000, strategy, |bytes| {
        check_ramp(&bytes)
    });
}
