//! Bad input: every kind of broken OBJ or ramp file a user may hand the tool, each with the
//! exact error it gets or the behaviour it is defined to have (`docs/bad-input.md`).
//!
//! Test images are generated here with the `image` crate's PNG encoder and, for the formats it
//! cannot write (palette, grey below 8 bits), with the `png` crate it uses itself.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::{Path, PathBuf};

use artrender::assets::obj::{load_obj, parse_obj_bytes, parse_obj_str};
use artrender::assets::ramps::{decode_ramp, load_ramp};
use artrender::reference::edge_mesh::EdgeMesh;
use artrender::reference::mesh::Mesh;
use artrender::reference::ramp::{sample_ramp, Ramp};
use glam::Vec3;
use image::codecs::png::PngEncoder;
use image::{ExtendedColorType, ImageEncoder};

// ---------------------------------------------------------------------------------------------
// Peak memory, to show that absurd inputs are refused before anything big is allocated.

/// The system allocator, counting the bytes live on each thread and their peak.
struct Counting;

thread_local! {
    static LIVE: Cell<isize> = const { Cell::new(0) };
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

fn track(delta: isize) {
    // `try_with`: the allocator also runs while a thread's locals are being torn down.
    let _ = LIVE.try_with(|live| {
        let now = live.get() + delta;
        live.set(now);
        let _ = PEAK.try_with(|peak| peak.set(peak.get().max(now)));
    });
}

// SAFETY: every call is forwarded to the system allocator unchanged; only counters are added.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            track(layout.size() as isize);
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            track(layout.size() as isize);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        unsafe { System.dealloc(p, layout) };
        track(-(layout.size() as isize));
    }
    unsafe fn realloc(&self, p: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let q = unsafe { System.realloc(p, layout, new_size) };
        if !q.is_null() {
            track(new_size as isize - layout.size() as isize);
        }
        q
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The result of `f` and the most bytes it had allocated on this thread at any one time.
fn peak_bytes<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let start = LIVE.with(Cell::get);
    PEAK.with(|p| p.set(start));
    let out = f();
    (out, (PEAK.with(Cell::get) - start).max(0) as usize)
}

// ---------------------------------------------------------------------------------------------
// Helpers.

/// A file in this process's temporary directory, removed on drop.
struct TempFile(PathBuf);

impl TempFile {
    fn new(name: &str, bytes: &[u8]) -> Self {
        let dir = std::env::temp_dir().join(format!("artrender-bad-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        TempFile(path)
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

fn obj(text: &str) -> Mesh {
    parse_obj_str(text, Path::new("m.obj")).unwrap_or_else(|e| panic!("{e}"))
}

/// The whole error line for OBJ text named `m.obj`.
fn obj_error(text: &str) -> String {
    match parse_obj_str(text, Path::new("m.obj")) {
        Ok(_) => panic!("{text:?} loaded"),
        Err(e) => e.to_string(),
    }
}

fn assert_obj_errors(cases: &[(&str, &str)]) {
    for (text, reason) in cases {
        assert_eq!(
            obj_error(text),
            format!("m.obj: malformed OBJ: {reason}"),
            "{text:?}"
        );
    }
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-6
}

/// The four vertices of edge quad `q`: (left normal, right normal) of its first vertex, after
/// checking that all four agree.
fn quad_normals(e: &EdgeMesh, q: usize) -> (Vec3, Vec3) {
    let v = &e.vertices[4 * q..4 * q + 4];
    for w in v {
        assert_eq!(
            (w.left_normal, w.right_normal),
            (v[0].left_normal, v[0].right_normal)
        );
    }
    (v[0].left_normal.into(), v[0].right_normal.into())
}

const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

// ---------------------------------------------------------------------------------------------
// OBJ files.

#[test]
fn obj_empty_file() {
    assert_obj_errors(&[
        ("", "empty file"),
        (" \n\t\r\n\n", "empty file"),
        ("# only a comment\n", "no faces"),
        (TRIANGLE, "no faces"),
        ("v 0 0 0\nv 1 0 0\nl 1 2\np 1\n", "no faces"),
    ]);
    let file = TempFile::new("empty.obj", b"");
    let message = load_obj(&file.0).unwrap_err().to_string();
    assert_eq!(
        message,
        format!("{}: malformed OBJ: empty file", file.0.display())
    );
}

#[test]
fn obj_garbage_lines() {
    // Lines that are no OBJ statement are skipped where there are faces...
    let mesh = obj(&format!("hello world\n{TRIANGLE}V 1 2 3\nvv 0\nf 1 2 3\n"));
    assert_eq!((mesh.positions.len(), mesh.triangles.len()), (3, 1));
    // ...and named where there are none.
    assert_obj_errors(&[
        (
            "hello world\n",
            "no faces; line 1 (\"hello world\") is not an OBJ statement",
        ),
        (
            "# a README, not a model\n\nThis is text.\nIt has lines.\n",
            "no faces; line 3 (\"This is text.\") and 1 more lines are not OBJ statements",
        ),
        (
            &format!("{}\n", "x".repeat(1000)),
            &format!(
                "no faces; line 1 (\"{}\"…) is not an OBJ statement",
                "x".repeat(40)
            ),
        ),
    ]);
    // Malformed statements are errors with their line.
    assert_obj_errors(&[
        ("v 0 0 zz\n", "line 1: \"zz\" is not a number"),
        (
            "v 0 0\n",
            "line 1: a vertex needs x y z, optionally followed by w or by r g b, this one has 2 numbers",
        ),
        (
            "v 1 2 3 4 5\n",
            "line 1: a vertex needs x y z, optionally followed by w or by r g b, this one has 5 numbers",
        ),
        ("v 1 2 3 4 5 6 7\n", "line 1: a vertex has more than 6 numbers"),
        ("vn 1 0\n", "line 1: a normal needs 3 numbers, this one has 2"),
        ("vn 1 0 0 0\n", "line 1: a normal has more than 3 numbers"),
        (
            "vt\n",
            "line 1: a texture coordinate needs 1 to 3 numbers, this one has 0",
        ),
        ("vt 0 0 0 0\n", "line 1: a texture coordinate has more than 3 numbers"),
        ("vt 0 x\n", "line 1: \"x\" is not a number"),
        (
            &format!("{TRIANGLE}f a b c\n"),
            "line 4: face corner \"a\" is not v, v/vt, v//vn or v/vt/vn",
        ),
        (
            &format!("{TRIANGLE}f 1 2\n"),
            "line 4: a face needs at least 3 corners, this one has 2",
        ),
        (&format!("{TRIANGLE}f\n"), "line 4: a face needs at least 3 corners, this one has 0"),
        (
            &format!("{TRIANGLE}f 1/1/1/1 2 3\n"),
            "line 4: face corner \"1/1/1/1\" is not v, v/vt, v//vn or v/vt/vn",
        ),
        (
            &format!("{TRIANGLE}f /1 2 3\n"),
            "line 4: face corner \"/1\" is not v, v/vt, v//vn or v/vt/vn",
        ),
        (
            &format!("{TRIANGLE}f 1.0 2 3\n"),
            "line 4: face corner \"1.0\" is not v, v/vt, v//vn or v/vt/vn",
        ),
        (
            "v 0 0 \u{1b}[31m\n",
            "line 1: \"\\u{1b}[31m\" is not a number",
        ),
    ]);
    let file = TempFile::new("garbage.obj", format!("{TRIANGLE}f a b c\n").as_bytes());
    assert_eq!(
        load_obj(&file.0).unwrap_err().to_string(),
        format!(
            "{}: malformed OBJ: line 4: face corner \"a\" is not v, v/vt, v//vn or v/vt/vn",
            file.0.display()
        )
    );
}

#[test]
fn obj_indices_out_of_range_or_zero() {
    let with_vt_vn = format!("{TRIANGLE}vt 0 0\nvn 0 0 1\n");
    assert_obj_errors(&[
        (
            &format!("{TRIANGLE}f 1 2 4\n"),
            "line 4: vertex index 4, but the file defines 3",
        ),
        (
            &format!("{TRIANGLE}f 0 1 2\n"),
            "line 4: vertex index 0 (OBJ indices start at 1)",
        ),
        (
            &format!("{TRIANGLE}f 1 2 -0\n"),
            "line 4: vertex index -0 (OBJ indices start at 1)",
        ),
        (
            &format!("{with_vt_vn}f 1/2 2/1 3/1\n"),
            "line 6: texture coordinate index 2, but the file defines 1",
        ),
        (
            &format!("{with_vt_vn}f 1//1 2//1 3//0\n"),
            "line 6: normal index 0 (OBJ indices start at 1)",
        ),
        (
            &format!("{with_vt_vn}f 1/1/1 2/1/1 3/1/7\n"),
            "line 6: normal index 7, but the file defines 1",
        ),
        (
            &format!("{TRIANGLE}f 1/1 2/1 3/1\n"),
            "line 4: texture coordinate index 1, but the file defines 0",
        ),
        (
            &format!("{TRIANGLE}f 1 2 99999999999999999999999999\n"),
            "line 4: vertex index 99999999999999999999999999, but the file defines 3",
        ),
    ]);
    // Indices may refer to vertices further down the file.
    let forward = obj(&format!("f 1 2 3\n{TRIANGLE}"));
    assert_eq!(forward, obj(&format!("{TRIANGLE}f 1 2 3\n")));
}

#[test]
fn obj_negative_indices_resolve_relative_to_the_vertices_so_far() {
    let relative = obj(&format!(
        "{TRIANGLE}vn 0 0 1\nf -3//-1 -2//-1 -1//-1\nv 1 1 0\nvn 0 0 2\nf -3//-1 -2//1 -1//-1\n"
    ));
    let absolute = obj(&format!(
        "{TRIANGLE}vn 0 0 1\nf 1//1 2//1 3//1\nv 1 1 0\nvn 0 0 2\nf 2//2 3//1 4//2\n"
    ));
    assert_eq!(relative, absolute);
    assert_eq!(relative.triangles.len(), 2);
    assert_obj_errors(&[
        (
            &format!("{TRIANGLE}f -1 -2 -4\n"),
            "line 4: vertex index -4, but only 3 are defined before it",
        ),
        (
            &format!("f -1 -2 -3\n{TRIANGLE}"),
            "line 1: vertex index -1, but only 0 are defined before it",
        ),
        (
            &format!("{TRIANGLE}vt 0 0\nf 1/-2 2/-1 3/-1\n"),
            "line 5: texture coordinate index -2, but only 1 is defined before it",
        ),
        (
            &format!("{TRIANGLE}f 1 2 -99999999999999999999999999\n"),
            "line 4: vertex index -99999999999999999999999999, but only 3 are defined before it",
        ),
    ]);
}

#[test]
fn obj_polygons_are_triangulated_as_fans() {
    let pentagon = "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\n";
    let polygon = obj(&format!("{pentagon}f 1 2 3 4 5\n"));
    let fan = obj(&format!("{pentagon}f 1 2 3\nf 1 3 4\nf 1 4 5\n"));
    assert_eq!(polygon, fan);
    assert_eq!(polygon.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
    let edges = EdgeMesh::build(&polygon);
    assert_eq!((edges.edge_count(), edges.boundary_edges), (7, 5));
    // A quad with normals: two triangles sharing the file's normal.
    let quad = obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 5\nf 1//1 2//1 3//1 4//1\n");
    assert_eq!(quad.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    assert!(quad.normals.iter().all(|n| *n == Vec3::Z));
}

#[test]
fn obj_faces_without_normals_get_computed_normals() {
    // A tetrahedron wound outward: the area-weighted normals at the corners on the axes are
    // exactly the axes, at the origin the inward diagonal's opposite.
    let tetrahedron = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    let mesh = obj(tetrahedron);
    for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
        // Back from the unit box to the file's coordinates, which are 0 or 1.
        let corner = *p + 0.5;
        let expected = if corner == Vec3::ZERO {
            -Vec3::ONE.normalize()
        } else {
            corner
        };
        assert!(close(*n, expected), "{corner}: {n}");
    }
    // One face with normals does not stop the others' being computed: all are.
    let partial = obj(&tetrahedron.replace("f 1 3 2", "vn 1 0 0\nf 1//1 3//1 2//1"));
    for (p, n) in partial.positions.iter().zip(&partial.normals) {
        let same = mesh.positions.iter().position(|q| q == p).unwrap();
        assert_eq!(*n, mesh.normals[same]);
    }
    let edges = EdgeMesh::build(&mesh);
    assert_eq!((edges.edge_count(), edges.boundary_edges), (6, 0));
}

#[test]
fn obj_non_finite_coordinates_are_rejected_with_their_line() {
    assert_obj_errors(&[
        (
            "v 0 0 nan\n",
            "line 1: vertex 1 has a non-finite coordinate (0, 0, NaN)",
        ),
        (
            "v 0 0 0\nv 1e39 0 0\n",
            "line 2: vertex 2 has a non-finite coordinate (inf, 0, 0)",
        ),
        (
            "v -inf 0 0\n",
            "line 1: vertex 1 has a non-finite coordinate (-inf, 0, 0)",
        ),
        (
            "v 0 Infinity 0\n",
            "line 1: vertex 1 has a non-finite coordinate (0, inf, 0)",
        ),
        (
            "# w divides: 1 / 1e-40 is beyond f32\nv 1 0 0 1e-40\n",
            "line 2: vertex 1 has a non-finite coordinate (inf, 0, 0)",
        ),
        ("v 1 0 0 0\n", "line 1: vertex 1 has w = 0"),
        (
            &format!("{TRIANGLE}vn 0 inf 0\n"),
            "line 4: normal 1 has a non-finite coordinate (0, inf, 0)",
        ),
        (
            &format!("{TRIANGLE}vn 0 0 1\nvn NaN 0 1\n"),
            "line 5: normal 2 has a non-finite coordinate (NaN, 0, 1)",
        ),
    ]);
    // Texture coordinates are unused: anything numeric goes.
    let mesh = obj(&format!("{TRIANGLE}vt nan inf\nf 1/1 2/1 3/1\n"));
    mesh.validate().unwrap();
}

#[test]
fn obj_degenerate_triangles_have_no_normal_and_no_edges() {
    // A unit square, a collinear sliver along its bottom and a triangle with a repeated corner.
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n\
                f 1 2 3\nf 1 3 4\nf 1 2 5\nf 2 2 3\n";
    let mesh = obj(text);
    assert_eq!(
        mesh.triangles.len(),
        4,
        "degenerate faces are kept in the mesh"
    );
    assert!(
        mesh.normals.iter().all(|n| *n == Vec3::Z),
        "and add nothing to the normals"
    );
    let edges = EdgeMesh::build(&mesh);
    assert_eq!(edges.degenerate_triangles, 2);
    assert_eq!((edges.edge_count(), edges.boundary_edges), (5, 4));
    // The sliver's far corner is in no edge quad, so no silhouette test sees it.
    let far = mesh.positions[4];
    assert!(edges.vertices.iter().all(|v| Vec3::from(v.position) != far));
}

#[test]
fn obj_duplicate_vertices_are_welded_for_the_edge_mesh() {
    // A square whose two triangles each have their own copies of the diagonal's ends.
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 4 5 6\n";
    let mesh = obj(text);
    assert_eq!(mesh.positions.len(), 6, "the mesh keeps the copies");
    assert!(mesh.normals.iter().all(|n| *n == Vec3::Z));
    let edges = EdgeMesh::build(&mesh);
    assert_eq!((edges.edge_count(), edges.boundary_edges), (5, 4));
    // The diagonal's quad has both faces' normals: not a boundary.
    let interior = (0..5)
        .filter(|&q| {
            let (l, r) = quad_normals(&edges, q);
            l == Vec3::Z && r == Vec3::Z
        })
        .count();
    assert_eq!(interior, 1);
}

#[test]
fn obj_non_manifold_edges_pair_in_file_order() {
    // Three faces on the edge 1-2: the square's two halves continue each other, then a fin
    // goes up from it; a fourth face would be a fin going down.
    let base = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n\
                f 1 2 3\nf 2 1 4\nf 2 1 5\n";
    let three = EdgeMesh::build(&obj(base));
    // Face 1 opens 3 quads, face 2 matches the first and opens 2, the fin opens 3.
    assert_eq!((three.edge_count(), three.boundary_edges), (8, 7));
    assert_eq!(quad_normals(&three, 0), (Vec3::Z, Vec3::Z));
    assert_eq!(
        quad_normals(&three, 5),
        (Vec3::Y, -Vec3::Y),
        "the left-over face opens its own quad, drawn like a boundary"
    );
    let four = EdgeMesh::build(&obj(&format!("{base}f 1 2 6\n")));
    assert_eq!((four.edge_count(), four.boundary_edges), (10, 8));
    assert_eq!(quad_normals(&four, 0), (Vec3::Z, Vec3::Z));
    assert_eq!(
        quad_normals(&four, 5),
        (Vec3::Y, Vec3::Y),
        "the fourth face matches the quad the third left open"
    );
}

#[test]
fn obj_inconsistent_winding_leaves_two_open_quads() {
    // Both faces cross the edge 1-2 from 1 to 2.
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nf 1 2 3\nf 1 2 4\n";
    let edges = EdgeMesh::build(&obj(text));
    assert_eq!((edges.edge_count(), edges.boundary_edges), (6, 6));
    assert_eq!(quad_normals(&edges, 0), (Vec3::Z, -Vec3::Z));
    assert_eq!(quad_normals(&edges, 3), (-Vec3::Z, Vec3::Z));
}

/// A small RGB PNG, 13 × 6, every texel different.
fn rgb_png() -> Vec<u8> {
    let data: Vec<u8> = (0..13 * 6 * 3).map(|i| (i * 7 % 256) as u8).collect();
    encode(&data, 13, 6, ExtendedColorType::Rgb8)
}

#[test]
fn obj_a_file_that_is_not_text_is_refused() {
    let png = TempFile::new("picture.obj", &rgb_png());
    assert_eq!(
        load_obj(&png.0).unwrap_err().to_string(),
        format!(
            "{}: malformed OBJ: not a text file (a NUL byte at offset 8)",
            png.0.display()
        )
    );
    let high: Vec<u8> = (0x80..=0xff).collect();
    let err = parse_obj_bytes(&high, Path::new("m.obj")).unwrap_err();
    assert_eq!(
        err.to_string(),
        "m.obj: malformed OBJ: not a text file (128 of its 128 bytes are not UTF-8)"
    );
    // One stray byte in sixteen is the most that is still text: here 1 in 20 (Latin-1 'é').
    let latin1 = b"# caf\xe9 ...\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    assert!(latin1.len() >= 16);
    parse_obj_bytes(latin1, Path::new("m.obj")).unwrap();
    // Where a number is expected, the replaced byte is an error like any other.
    let err = parse_obj_bytes(
        b"v 0 0 \xff\n# padding to make it text\n",
        Path::new("m.obj"),
    );
    assert_eq!(
        err.unwrap_err().to_string(),
        "m.obj: malformed OBJ: line 1: \"\u{fffd}\" is not a number"
    );
    // NUL bytes in text are refused the same way.
    assert_eq!(
        obj_error("v 0 0 0\0"),
        "m.obj: malformed OBJ: not a text file (a NUL byte at offset 7)"
    );
}

#[test]
fn obj_other_defined_behaviour() {
    // A byte order mark, CRLF line ends, tabs and trailing comments.
    let text = "\u{feff}v 0 0 0\r\nv\t1 0 0 # x axis\r\nv 0 1 0\r\nf 1 2 3#\r\n";
    assert_eq!(obj(text), obj(&format!("{TRIANGLE}f 1 2 3\n")));
    // Vertex colours are ignored and w divides.
    let mesh = obj("v 0 0 0 1 0 0\nv 2 0 0 2\nv 0 1 0 0 0 1\nf 1 2 3\n");
    assert_eq!(mesh, obj(&format!("{TRIANGLE}f 1 2 3\n")));
    // Objects, groups, smoothing, materials, lines, points and free-form statements.
    let text = format!(
        "mtllib none.mtl\no a\ng b c\ns 1\nusemtl red\n{TRIANGLE}l 1 2 3\np 1\n\
         vp 0.5\ncstype bspline\nf 1 2 3\n"
    );
    assert_eq!(obj(&text), obj(&format!("{TRIANGLE}f 1 2 3\n")));
    // A huge polygon costs memory in proportion to its line, no more.
    let corners: String = (1..=100_000).map(|i| format!(" {}", i % 3 + 1)).collect();
    let (mesh, peak) = peak_bytes(|| obj(&format!("{TRIANGLE}f{corners}\n")));
    assert_eq!(mesh.triangles.len(), 99_998);
    assert!(peak < 64 << 20, "{peak} bytes");
    // A missing file is a read error naming it.
    let missing = std::env::temp_dir().join("artrender-no-such-dir/none.obj");
    assert_eq!(
        load_obj(&missing).unwrap_err().to_string(),
        format!(
            "{}: cannot read: No such file or directory (os error 2)",
            missing.display()
        )
    );
}

// ---------------------------------------------------------------------------------------------
// Ramp images.

/// PNG bytes from the `image` crate's encoder; 16-bit samples in native byte order.
fn encode(data: &[u8], width: u32, height: u32, color: ExtendedColorType) -> Vec<u8> {
    let mut out = Vec::new();
    PngEncoder::new(&mut out)
        .write_image(data, width, height, color)
        .unwrap();
    out
}

/// PNG bytes from the `png` crate, for what the `image` crate's encoder cannot write.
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
        if !trns.is_empty() {
            encoder.set_trns(trns.to_vec());
        }
    }
    let mut writer = encoder.write_header().unwrap();
    writer.write_image_data(data).unwrap();
    writer.finish().unwrap();
    out
}

/// Decodes `bytes`, checks the texels and that the lookup at each texel centre returns them.
fn assert_ramp(bytes: &[u8], expected: &[[u8; 4]]) -> Ramp {
    let ramp = decode_ramp(bytes, Path::new("r.png")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(ramp.texels, expected);
    let w = ramp.width();
    for (i, t) in expected.iter().enumerate() {
        let want = Vec3::new(t[0] as f32, t[1] as f32, t[2] as f32) / 255.0;
        // The centre (i + 0.5) / w is rounded to f32, so the filter may take a weight of a few
        // ULP from the neighbour: far below the 1/255 of one texel unit.
        let got = sample_ramp(&ramp, (i as f32 + 0.5) / w as f32);
        assert!(
            (got - want).abs().max_element() < 1e-6,
            "texel {i}: {got} vs {want}"
        );
    }
    ramp
}

fn ramp_error(bytes: &[u8]) -> String {
    match decode_ramp(bytes, Path::new("r.png")) {
        Ok(r) => panic!("decoded {} texels", r.width()),
        Err(e) => e.to_string(),
    }
}

fn grey(v: u8) -> [u8; 4] {
    [v, v, v, 255]
}

#[test]
fn ramp_sizes_one_by_one_one_by_n_n_by_one_and_not_powers_of_two() {
    // 1 x 1: one texel, so the ramp is constant.
    let one = assert_ramp(
        &encode(&[10, 20, 30], 1, 1, ExtendedColorType::Rgb8),
        &[[10, 20, 30, 255]],
    );
    for u in [-1.0, 0.0, 0.25, 0.5, 0.99, 1.0, 2.0] {
        assert_eq!(sample_ramp(&one, u), Vec3::new(10.0, 20.0, 30.0) / 255.0);
    }
    // 1 x N: one texel wide, the top one counts.
    assert_ramp(
        &encode(&[7, 8, 9, 10, 11], 1, 5, ExtendedColorType::L8),
        &[grey(7)],
    );
    // N x 1: the one row.
    let row: Vec<u8> = (0..7).map(|i| i * 30).collect();
    let texels: Vec<[u8; 4]> = row.iter().map(|&v| grey(v)).collect();
    assert_ramp(&encode(&row, 7, 1, ExtendedColorType::L8), &texels);
    // 13 x 6, every row different: the top row.
    let data: Vec<u8> = (0..13 * 6 * 3).map(|i| (i * 7 % 256) as u8).collect();
    let top: Vec<[u8; 4]> = data[..13 * 3]
        .chunks(3)
        .map(|c| [c[0], c[1], c[2], 255])
        .collect();
    assert_ramp(&rgb_png(), &top);
    // Wide and not a power of two.
    let wide: Vec<u8> = (0..1000u32).map(|i| (i % 251) as u8).collect();
    let texels: Vec<[u8; 4]> = wide.iter().map(|&v| grey(v)).collect();
    assert_ramp(&encode(&wide, 1000, 1, ExtendedColorType::L8), &texels);
}

#[test]
fn ramp_8_bit_colour_types() {
    assert_ramp(
        &encode(&[0, 128, 255], 3, 1, ExtendedColorType::L8),
        &[grey(0), grey(128), grey(255)],
    );
    assert_ramp(
        &encode(&[10, 0, 20, 128, 30, 255], 3, 1, ExtendedColorType::La8),
        &[[10, 10, 10, 0], [20, 20, 20, 128], [30, 30, 30, 255]],
    );
    assert_ramp(
        &encode(&[1, 2, 3, 4, 5, 6], 2, 1, ExtendedColorType::Rgb8),
        &[[1, 2, 3, 255], [4, 5, 6, 255]],
    );
    assert_ramp(
        &encode(&[1, 2, 3, 0, 4, 5, 6, 77], 2, 1, ExtendedColorType::Rgba8),
        &[[1, 2, 3, 0], [4, 5, 6, 77]],
    );
}

#[test]
fn ramp_16_bit_channels_round_to_nearest_8_bit() {
    // (c + 128) / 257: 385 is 1.498 units of 257 and 386 is 1.502; 511 is 1.99, whose high byte
    // would be 1; 32896 = 128 · 257 exactly.
    let values: [u16; 6] = [0, 385, 386, 511, 32896, 65535];
    let expected = [0u8, 1, 2, 2, 128, 255];
    let bytes = |samples: &[u16]| bytemuck::cast_slice::<u16, u8>(samples).to_vec();
    let n = values.len() as u32;
    let greys: Vec<[u8; 4]> = expected.iter().map(|&v| grey(v)).collect();
    assert_ramp(
        &encode(&bytes(&values), n, 1, ExtendedColorType::L16),
        &greys,
    );
    let la: Vec<u16> = values.iter().flat_map(|&v| [v, 65535 - v]).collect();
    let la_texels: Vec<[u8; 4]> = expected.iter().map(|&v| [v, v, v, 255 - v]).collect();
    assert_ramp(
        &encode(&bytes(&la), n, 1, ExtendedColorType::La16),
        &la_texels,
    );
    let rgb: Vec<u16> = values.iter().flat_map(|&v| [v, 0, 65535]).collect();
    let rgb_texels: Vec<[u8; 4]> = expected.iter().map(|&v| [v, 0, 255, 255]).collect();
    assert_ramp(
        &encode(&bytes(&rgb), n, 1, ExtendedColorType::Rgb16),
        &rgb_texels,
    );
    let rgba: Vec<u16> = values.iter().flat_map(|&v| [0, v, 511, v]).collect();
    let rgba_texels: Vec<[u8; 4]> = expected.iter().map(|&v| [0, v, 2, v]).collect();
    assert_ramp(
        &encode(&bytes(&rgba), n, 1, ExtendedColorType::Rgba16),
        &rgba_texels,
    );
}

#[test]
fn ramp_palette_and_low_bit_depth_images() {
    use png::{BitDepth, ColorType};
    let plte = [255, 0, 0, 0, 255, 0, 0, 0, 255, 9, 9, 9];
    // 8-bit indices, no transparency: RGB through the palette.
    let indexed = encode_png(
        &[2, 0, 1, 3],
        (4, 1),
        ColorType::Indexed,
        BitDepth::Eight,
        Some((&plte, &[])),
    );
    assert_ramp(
        &indexed,
        &[
            [0, 0, 255, 255],
            [255, 0, 0, 255],
            [0, 255, 0, 255],
            [9, 9, 9, 255],
        ],
    );
    // With tRNS: alpha for the first two entries, opaque after.
    let trns = encode_png(
        &[0, 1, 2, 3],
        (4, 1),
        ColorType::Indexed,
        BitDepth::Eight,
        Some((&plte, &[0, 100])),
    );
    assert_ramp(
        &trns,
        &[
            [255, 0, 0, 0],
            [0, 255, 0, 100],
            [0, 0, 255, 255],
            [9, 9, 9, 255],
        ],
    );
    // 2-bit indices, four to a byte: 3, 2, 1, 0.
    let packed = encode_png(
        &[0b11_10_01_00],
        (4, 1),
        ColorType::Indexed,
        BitDepth::Two,
        Some((&plte, &[])),
    );
    assert_ramp(
        &packed,
        &[
            [9, 9, 9, 255],
            [0, 0, 255, 255],
            [0, 255, 0, 255],
            [255, 0, 0, 255],
        ],
    );
    // Grey of 1, 2 and 4 bits is scaled to the full 8-bit range.
    let one = encode_png(
        &[0b1010_0000],
        (4, 1),
        ColorType::Grayscale,
        BitDepth::One,
        None,
    );
    assert_ramp(&one, &[grey(255), grey(0), grey(255), grey(0)]);
    let two = encode_png(
        &[0b00_01_10_11],
        (4, 1),
        ColorType::Grayscale,
        BitDepth::Two,
        None,
    );
    assert_ramp(&two, &[grey(0), grey(85), grey(170), grey(255)]);
    let four = encode_png(
        &[0x0f, 0x70],
        (4, 1),
        ColorType::Grayscale,
        BitDepth::Four,
        None,
    );
    assert_ramp(&four, &[grey(0), grey(255), grey(119), grey(0)]);
}

#[test]
fn ramp_alpha_is_kept_but_unused_by_the_lookup() {
    let opaque = assert_ramp(
        &encode(&[0, 255, 200, 255], 2, 1, ExtendedColorType::La8),
        &[[0, 0, 0, 255], [200, 200, 200, 255]],
    );
    let clear = assert_ramp(
        &encode(&[0, 0, 200, 0], 2, 1, ExtendedColorType::La8),
        &[[0, 0, 0, 0], [200, 200, 200, 0]],
    );
    for u in [0.0, 0.3, 0.5, 0.61, 1.0] {
        assert_eq!(sample_ramp(&opaque, u), sample_ramp(&clear, u));
    }
}

#[test]
fn ramp_a_file_that_is_not_an_image() {
    assert_eq!(
        ramp_error(b""),
        "r.png: unreadable ramp image: not a PNG image"
    );
    assert_eq!(
        ramp_error(b"this is not an image"),
        "r.png: unreadable ramp image: not a PNG image"
    );
    assert_eq!(
        ramp_error(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
        "r.png: unreadable ramp image: not a PNG image"
    );
    assert_eq!(
        ramp_error(b"\xff\xd8\xff\xe0\x00\x10JFIF"),
        "r.png: unreadable ramp image: not a PNG image (it looks like JPEG)"
    );
    assert_eq!(
        ramp_error(b"GIF89a\x01\x00\x01\x00"),
        "r.png: unreadable ramp image: not a PNG image (it looks like GIF)"
    );
    let file = TempFile::new("notes.png", b"not an image at all");
    assert_eq!(
        load_ramp(&file.0).unwrap_err().to_string(),
        format!(
            "{}: unreadable ramp image: not a PNG image",
            file.0.display()
        )
    );
}

#[test]
fn ramp_a_truncated_or_corrupt_png() {
    let png = rgb_png();
    // Signature (8 bytes), IHDR (25), one IDAT, IEND (12).
    let idat_end = png.len() - 12;
    for cut in [8, 12, 20, 33, 40, idat_end - 1, idat_end] {
        assert_eq!(
            ramp_error(&png[..cut]),
            "r.png: unreadable ramp image: truncated PNG (the data ends early)",
            "cut at {cut}"
        );
    }
    // Cut inside the closing IEND chunk, after all the image data: still decodes.
    assert_eq!(
        decode_ramp(&png[..png.len() - 1], Path::new("r.png"))
            .unwrap()
            .width(),
        13
    );
    // A flipped bit in the image data fails the chunk's checksum.
    let mut flipped = png.clone();
    flipped[50] ^= 0x10;
    assert_eq!(
        ramp_error(&flipped),
        "r.png: unreadable ramp image: corrupt PNG: CRC error: expected 0x98d343d2 have \
         0x19eb81b2 while decoding IDAT chunk."
    );
    let file = TempFile::new("cut.png", &png[..40]);
    assert_eq!(
        load_ramp(&file.0).unwrap_err().to_string(),
        format!(
            "{}: unreadable ramp image: truncated PNG (the data ends early)",
            file.0.display()
        )
    );
}

/// `png` with the data of its first chunk of type `kind` replaced (length and checksum fixed).
fn replace_chunk(png: &[u8], kind: &[u8; 4], data: &[u8]) -> Vec<u8> {
    let mut out = png[..8].to_vec();
    let mut at = 8;
    let mut done = false;
    while at + 12 <= png.len() {
        let len = u32::from_be_bytes(png[at..at + 4].try_into().unwrap()) as usize;
        let (this, old) = (&png[at + 4..at + 8], &png[at + 8..at + 8 + len]);
        let new = if this == kind && !done {
            done = true;
            data
        } else {
            old
        };
        out.extend((new.len() as u32).to_be_bytes());
        let mut chunk = this.to_vec();
        chunk.extend(new);
        out.extend(&chunk);
        out.extend(crc32(&chunk).to_be_bytes());
        at += 12 + len;
    }
    out
}

#[test]
fn ramp_a_palette_of_partial_entries_is_refused() {
    use png::{BitDepth, ColorType};
    // Found by tests/suite/fuzz.rs: the `png` crate 0.18.1 panics expanding a palette image whose
    // PLTE length is not a multiple of 3 (here 4 bytes: one entry and a third).
    let plte = [255, 0, 0, 0, 255, 0];
    let indexed = encode_png(
        &[0, 1],
        (2, 1),
        ColorType::Indexed,
        BitDepth::Eight,
        Some((&plte, &[])),
    );
    assert_ramp(&indexed, &[[255, 0, 0, 255], [0, 255, 0, 255]]);
    let partial = replace_chunk(&indexed, b"PLTE", &[255, 0, 0, 0]);
    assert_eq!(
        ramp_error(&partial),
        "r.png: unreadable ramp image: corrupt PNG: the PLTE chunk is 4 bytes long, not a whole \
         number of RGB entries"
    );
}

/// A PNG that claims any size: the 8-byte signature, an IHDR chunk for `width` x `height` at
/// `depth` bits and colour type `color`, an IDAT of an empty zlib stream and an IEND, each with
/// a correct checksum.
fn png_header(width: u32, height: u32, depth: u8, color: u8) -> Vec<u8> {
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(width.to_be_bytes());
    ihdr.extend(height.to_be_bytes());
    ihdr.extend([depth, color, 0, 0, 0]);
    let mut idat = b"IDAT".to_vec();
    idat.extend([0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01]);
    for chunk in [ihdr, idat, b"IEND".to_vec()] {
        out.extend((chunk.len() as u32 - 4).to_be_bytes());
        out.extend(&chunk);
        out.extend(crc32(&chunk).to_be_bytes());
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

#[test]
fn ramp_absurd_sizes_are_refused_before_allocating() {
    let cases = [
        (
            png_header(100_000, 100_000, 8, 2),
            "r.png: unreadable ramp image: the image is 100000x100000 pixels; a ramp image may be at most 8192x65536",
        ),
        (
            png_header(8193, 1, 8, 0),
            "r.png: unreadable ramp image: the image is 8193x1 pixels; a ramp image may be at most 8192x65536",
        ),
        (
            png_header(1, 65537, 8, 0),
            "r.png: unreadable ramp image: the image is 1x65537 pixels; a ramp image may be at most 8192x65536",
        ),
        (
            // 8192 x 65536 RGBA at 16 bits is 4 GiB.
            png_header(8192, 65536, 16, 6),
            "r.png: unreadable ramp image: decoding the 8192x65536 image needs more than 256 MiB",
        ),
        (
            png_header(0, 1, 8, 0),
            "r.png: unreadable ramp image: the image is empty (0x1 pixels)",
        ),
    ];
    for (bytes, expected) in cases {
        let (result, peak) = peak_bytes(|| decode_ramp(&bytes, Path::new("r.png")));
        assert_eq!(result.unwrap_err().to_string(), expected);
        assert!(peak < 1 << 20, "{expected}: {peak} bytes allocated");
    }
    // Within the limits the header alone is a truncated file, with the full buffer never made:
    // 8192 x 8192 grey is 64 MiB.
    let (result, peak) =
        peak_bytes(|| decode_ramp(&png_header(8192, 8192, 8, 0), Path::new("r.png")));
    assert_eq!(
        result.unwrap_err().to_string(),
        "r.png: unreadable ramp image: corrupt PNG: IDAT or fDAT chunk does not have enough \
         data for image."
    );
    // The 64 MiB image buffer, allowed, and little else.
    assert!((64 << 20..80 << 20).contains(&peak), "{peak} bytes");
}
