//! OBJ model files, parsed into one [`Mesh`].
//!
//! The parser is artrender's own, so that every problem is reported with its line number and
//! nothing in a file can make it panic or allocate more than a small multiple of the file's
//! size. What it reads and what it does with each statement:
//!
//! | statement | use |
//! |---|---|
//! | `v x y z`, `v x y z w`, `v x y z r g b` | a position; `w` divides x, y and z, colours are ignored |
//! | `vn x y z` | a normal |
//! | `vt u [v [w]]` | a texture coordinate (u, v); w is checked to be a number, then unused |
//! | `f c1 c2 c3 …` | a face of at least three corners `v`, `v/vt`, `v//vn` or `v/vt/vn` |
//! | `o`, `g`, `s`, `mg`, `usemtl`, `mtllib`, `l`, `p` and the free-form statements (`vp`, `curv`, `surf`, …) | ignored: every group and object is merged into one mesh, points and lines draw nothing, material libraries are never opened |
//! | anything else | skipped; a file with no faces names the first skipped line in its error |
//!
//! Text from `#` to the end of a line is a comment. Lines end at `\n`, with an optional `\r`
//! before it; line continuations (`\` at the end of a line) are not supported.
//!
//! **Indices.** Positive indices count from 1 over the whole file; negative ones count back
//! from the last element defined before the face (`-1` is the latest). Index 0, an index past
//! the end, or a negative one reaching before the first element is an error.
//!
//! **Polygons** are triangulated as fans around their first corner, which is exact for convex
//! polygons. **Degenerate faces** (repeated or collinear corners) are kept: they draw nothing,
//! and [`crate::reference::edge_mesh::EdgeMesh::build`] counts them and gives them no edges.
//!
//! **Numbers** must be finite: a position or normal with `nan`, `inf` or a value beyond f32's
//! range (`1e39`) is rejected, as is a `w` of 0. Texture coordinates are unused and may be
//! anything numeric.
//!
//! **Not text.** [`load_obj`] and [`parse_obj_bytes`] reject a file that has a NUL byte (no text
//! file has one, and nearly every binary format does, PNG in its first chunk header) or whose
//! bytes are more than one in sixteen outside valid UTF-8 sequences (random bytes: about half;
//! an old file with Latin-1 accents in its comments: far fewer). Below that share, invalid
//! bytes are replaced with U+FFFD, so they matter only where a number is expected.
//!
//! **Vertices and normals.** Each distinct (position, texture coordinate, normal) triple that a
//! corner uses becomes one mesh vertex; positions no face uses are dropped. Texture coordinates
//! are kept where every corner has one (a normal map and a texture are read at them), and
//! dropped where some corner has none. Vertices are not welded here:
//! [`crate::reference::edge_mesh::EdgeMesh::build`] welds positions for the edges. Normals in
//! the file are normalised. Where some corner has no normal, or one of length zero, all normals
//! are computed instead, area-weighted over the faces around each position (corners at the
//! same position share a normal, so seams and duplicate vertices stay smooth).
//!
//! The mesh is then centred and scaled to the unit box, like the course's models.

use std::borrow::Cow;
use std::collections::hash_map::{Entry, HashMap};
use std::path::Path;

use glam::{Vec2, Vec3};

use crate::error::{Error, Result};
use crate::reference::mesh::Mesh;

/// A file is not text when more than one byte in this many is outside valid UTF-8.
const NOT_UTF8_SHARE: usize = 16;

/// Statements of the OBJ format that describe nothing artrender draws.
const IGNORED: &[&str] = &[
    "o",
    "g",
    "s",
    "mg",
    "usemtl",
    "mtllib",
    "usemap",
    "maplib",
    "l",
    "p",
    "vp",
    "cstype",
    "deg",
    "bmat",
    "step",
    "curv",
    "curv2",
    "surf",
    "parm",
    "trim",
    "hole",
    "scrv",
    "sp",
    "end",
    "con",
    "bevel",
    "c_interp",
    "d_interp",
    "lod",
    "shadow_obj",
    "trace_obj",
    "ctech",
    "stech",
    "call",
    "csh",
];

/// Loads the OBJ file at `path` as one mesh in the unit box.
///
/// Fails with [`Error::Read`] if the file cannot be read and [`Error::Obj`] if it is not a
/// usable OBJ mesh, by the rules of the module documentation.
pub fn load_obj(path: &Path) -> Result<Mesh> {
    let bytes = std::fs::read(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_obj_bytes(&bytes, path)
}

/// Parses the bytes of an OBJ file as [`load_obj`] does; `origin` names them in errors.
pub fn parse_obj_bytes(bytes: &[u8], origin: &Path) -> Result<Mesh> {
    let text = as_text(bytes).map_err(|reason| obj_error(origin, reason))?;
    parse_obj_str(&text, origin)
}

/// Parses OBJ text as [`load_obj`] does; `origin` names the text in error messages.
pub fn parse_obj_str(text: &str, origin: &Path) -> Result<Mesh> {
    parse(text).map_err(|reason| obj_error(origin, reason))
}

fn obj_error(origin: &Path, reason: String) -> Error {
    Error::Obj {
        path: origin.to_path_buf(),
        reason,
    }
}

/// The bytes as text, or why they are not text (the rule of the module documentation).
fn as_text(bytes: &[u8]) -> std::result::Result<Cow<'_, str>, String> {
    check_no_nul(bytes)?;
    let invalid: usize = bytes.utf8_chunks().map(|c| c.invalid().len()).sum();
    if invalid * NOT_UTF8_SHARE > bytes.len() {
        return Err(format!(
            "not a text file ({invalid} of its {} bytes are not UTF-8)",
            bytes.len()
        ));
    }
    Ok(String::from_utf8_lossy(bytes))
}

fn check_no_nul(bytes: &[u8]) -> std::result::Result<(), String> {
    match bytes.iter().position(|&b| b == 0) {
        Some(offset) => Err(format!("not a text file (a NUL byte at offset {offset})")),
        None => Ok(()),
    }
}

/// The kinds of element a face corner refers to.
#[derive(Clone, Copy)]
enum Kind {
    Position = 0,
    Texture = 1,
    Normal = 2,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Position => "vertex",
            Kind::Texture => "texture coordinate",
            Kind::Normal => "normal",
        }
    }

    fn of(keyword: &str) -> Option<Kind> {
        match keyword {
            "v" => Some(Kind::Position),
            "vt" => Some(Kind::Texture),
            "vn" => Some(Kind::Normal),
            _ => None,
        }
    }
}

/// A face corner: 0-based indices of its position, of its texture coordinate ([`NO_NORMAL`]
/// if none) and of its normal ([`NO_NORMAL`] if none).
type Corner = (usize, usize, usize);

const NO_NORMAL: usize = usize::MAX;

/// The statement on a line: its keyword and the words after it, comments removed.
fn statement(line: &str) -> Option<(&str, std::str::SplitWhitespace<'_>)> {
    let code = line.split('#').next().unwrap_or("");
    let mut words = code.split_whitespace();
    Some((words.next()?, words))
}

/// A word for an error message: escaped so the message stays on one line, and shortened.
fn quote(word: &str) -> String {
    const MAX_CHARS: usize = 40;
    let mut chars = word.chars();
    let head: String = chars.by_ref().take(MAX_CHARS).collect();
    if chars.next().is_some() {
        format!("{head:?}…")
    } else {
        format!("{head:?}")
    }
}

/// What the parser collects: the file's positions and normals and the triangles' corners.
#[derive(Default)]
struct Parsed {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    texcoords: Vec<Vec2>,
    triangles: Vec<[Corner; 3]>,
    /// Lines that are not OBJ statements: how many, and the first one's number and text.
    skipped: usize,
    /// The line is kept quoted and shortened, so a huge garbage line costs no memory.
    first_skipped: Option<(usize, String)>,
}

impl Parsed {
    fn seen(&self, kind: Kind) -> usize {
        match kind {
            Kind::Position => self.positions.len(),
            Kind::Texture => self.texcoords.len(),
            Kind::Normal => self.normals.len(),
        }
    }
}

/// The mesh of OBJ text, or the reason it has none: the rules of the module documentation.
fn parse(text: &str) -> std::result::Result<Mesh, String> {
    check_no_nul(text.as_bytes())?;
    // A UTF-8 byte order mark is not whitespace: left in, it would hide the first keyword.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.trim().is_empty() {
        return Err("empty file".into());
    }
    // Positive indices may refer to elements defined later in the file, so count them first.
    let mut totals = [0usize; 3];
    for (keyword, _) in text.lines().filter_map(statement) {
        if let Some(kind) = Kind::of(keyword) {
            totals[kind as usize] += 1;
        }
    }
    let mut parsed = Parsed::default();
    for (number, line) in text.lines().enumerate().map(|(i, l)| (i + 1, l)) {
        let Some((keyword, words)) = statement(line) else {
            continue;
        };
        let result = match keyword {
            "v" => position(words, parsed.positions.len() + 1).map(|p| parsed.positions.push(p)),
            "vn" => normal(words, parsed.normals.len() + 1).map(|n| parsed.normals.push(n)),
            "vt" => numbers(words, 3, "texture coordinate").and_then(|values| {
                if values.is_empty() {
                    return Err("a texture coordinate needs 1 to 3 numbers, this one has 0".into());
                }
                let v = values.get(1).copied().unwrap_or(0.0);
                parsed.texcoords.push(Vec2::new(values[0], v));
                Ok(())
            }),
            "f" => face(words, &mut parsed, &totals),
            _ if IGNORED.contains(&keyword) => Ok(()),
            _ => {
                parsed.skipped += 1;
                parsed
                    .first_skipped
                    .get_or_insert_with(|| (number, quote(line.trim())));
                Ok(())
            }
        };
        result.map_err(|e| format!("line {number}: {e}"))?;
    }
    build(parsed)
}

/// Parses every word as a number; fails on a word that is not one or on more than `max` words.
fn numbers<'a>(
    words: impl Iterator<Item = &'a str>,
    max: usize,
    what: &str,
) -> std::result::Result<Vec<f32>, String> {
    let mut values = Vec::new();
    for word in words {
        if values.len() == max {
            return Err(format!("a {what} has more than {max} numbers"));
        }
        let value = word
            .parse::<f32>()
            .map_err(|_| format!("{} is not a number", quote(word)))?;
        values.push(value);
    }
    Ok(values)
}

/// The position of `v` statement number `n`.
fn position<'a>(
    words: impl Iterator<Item = &'a str>,
    n: usize,
) -> std::result::Result<Vec3, String> {
    let values = numbers(words, 6, "vertex")?;
    let p = Vec3::new(
        *values.first().unwrap_or(&0.0),
        *values.get(1).unwrap_or(&0.0),
        *values.get(2).unwrap_or(&0.0),
    );
    let p = match values.len() {
        3 | 6 => p,
        // Divided in f32, as a reader of the file in f32 would.
        4 if values[3] == 0.0 => return Err(format!("vertex {n} has w = 0")),
        4 => p / values[3],
        count => {
            return Err(format!(
                "a vertex needs x y z, optionally followed by w or by r g b, this one has {count} numbers"
            ))
        }
    };
    if !p.is_finite() {
        return Err(format!(
            "vertex {n} has a non-finite coordinate ({}, {}, {})",
            p.x, p.y, p.z
        ));
    }
    Ok(p)
}

/// The normal of `vn` statement number `n`.
fn normal<'a>(words: impl Iterator<Item = &'a str>, n: usize) -> std::result::Result<Vec3, String> {
    let values = numbers(words, 3, "normal")?;
    let [x, y, z] = values[..] else {
        let count = values.len();
        return Err(format!("a normal needs 3 numbers, this one has {count}"));
    };
    let v = Vec3::new(x, y, z);
    if !v.is_finite() {
        return Err(format!(
            "normal {n} has a non-finite coordinate ({x}, {y}, {z})"
        ));
    }
    Ok(v)
}

/// Parses an `f` statement and appends its fan of triangles.
fn face<'a>(
    words: impl Iterator<Item = &'a str>,
    parsed: &mut Parsed,
    totals: &[usize; 3],
) -> std::result::Result<(), String> {
    let mut corners: Vec<Corner> = Vec::new();
    for word in words {
        corners.push(corner(word, parsed, totals)?);
    }
    if corners.len() < 3 {
        let count = corners.len();
        return Err(format!(
            "a face needs at least 3 corners, this one has {count}"
        ));
    }
    let first = corners[0];
    parsed
        .triangles
        .extend(corners[1..].windows(2).map(|w| [first, w[0], w[1]]));
    Ok(())
}

/// Parses one face corner `v`, `v/vt`, `v//vn` or `v/vt/vn`.
fn corner(word: &str, parsed: &Parsed, totals: &[usize; 3]) -> std::result::Result<Corner, String> {
    let bad = || {
        format!(
            "face corner {} is not v, v/vt, v//vn or v/vt/vn",
            quote(word)
        )
    };
    let parts: Vec<&str> = word.splitn(4, '/').collect();
    if parts.len() > 3 || parts[0].is_empty() {
        return Err(bad());
    }
    let kinds = [Kind::Position, Kind::Texture, Kind::Normal];
    let mut resolved = [None; 3];
    for ((slot, kind), part) in resolved.iter_mut().zip(kinds).zip(parts) {
        // `v//vn` and a trailing `/` leave a part empty: that element is absent.
        if !part.is_empty() {
            let seen = parsed.seen(kind);
            let index = index(part, kind, seen, totals[kind as usize]).ok_or_else(bad)?;
            *slot = Some(index?);
        }
    }
    let v = resolved[0].ok_or_else(bad)?;
    Ok((
        v,
        resolved[1].unwrap_or(NO_NORMAL),
        resolved[2].unwrap_or(NO_NORMAL),
    ))
}

/// Resolves one index of `kind` to 0-based: `None` if `part` is not an integer, an error if it
/// is one but refers to nothing; `seen` elements are defined before it, `total` in the file.
fn index(
    part: &str,
    kind: Kind,
    seen: usize,
    total: usize,
) -> Option<std::result::Result<usize, String>> {
    let name = kind.name();
    let digits = part.strip_prefix(['+', '-']).unwrap_or(part);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let negative = part.starts_with('-');
    // Beyond u64, an index is out of range all the same; saturate rather than fail to parse.
    let magnitude = digits.parse::<u64>().unwrap_or(u64::MAX);
    // The digits are ASCII, so any byte offset is a character boundary.
    let shown = part.strip_prefix('+').unwrap_or(part);
    let shown = if shown.len() > 40 {
        format!("{}…", &shown[..40])
    } else {
        shown.to_string()
    };
    Some(if magnitude == 0 {
        Err(format!("{name} index {shown} (OBJ indices start at 1)"))
    } else if negative {
        match usize::try_from(magnitude) {
            Ok(back) if back <= seen => Ok(seen - back),
            _ => {
                let verb = if seen == 1 { "is" } else { "are" };
                Err(format!(
                    "{name} index {shown}, but only {seen} {verb} defined before it"
                ))
            }
        }
    } else {
        match usize::try_from(magnitude) {
            Ok(i) if i <= total => Ok(i - 1),
            _ => Err(format!(
                "{name} index {shown}, but the file defines {total}"
            )),
        }
    })
}

/// The mesh of the parsed triangles, with normals, in the unit box.
fn build(parsed: Parsed) -> std::result::Result<Mesh, String> {
    if parsed.triangles.is_empty() {
        return Err(match parsed.first_skipped {
            None => "no faces".into(),
            Some((number, line)) => match parsed.skipped - 1 {
                0 => format!("no faces; line {number} ({line}) is not an OBJ statement"),
                more => format!(
                    "no faces; line {number} ({line}) and {more} more lines are not OBJ statements"
                ),
            },
        });
    }
    let mut mesh = Mesh::default();
    let mut corner_normals: Vec<usize> = Vec::new();
    let mut corner_uvs: Vec<usize> = Vec::new();
    let mut ids: HashMap<Corner, u32> = HashMap::new();
    for tri in &parsed.triangles {
        let mut out = [0u32; 3];
        for (o, &c) in out.iter_mut().zip(tri) {
            *o = match ids.entry(c) {
                Entry::Occupied(e) => *e.get(),
                Entry::Vacant(e) => {
                    let id = u32::try_from(mesh.positions.len())
                        .map_err(|_| "more than 2^32 vertices".to_string())?;
                    mesh.positions.push(parsed.positions[c.0]);
                    corner_uvs.push(c.1);
                    corner_normals.push(c.2);
                    *e.insert(id)
                }
            };
        }
        mesh.triangles.push(out);
    }
    // Normalised in f64: in f32 the squared length of (1e30, 0, 0) overflows to infinity and
    // normalize() would return a zero vector.
    let file_normals: Option<Vec<Vec3>> = corner_normals
        .iter()
        .map(|&n| {
            let v = parsed.normals.get(n)?;
            Some(v.as_dvec3().try_normalize()?.as_vec3())
        })
        .collect();
    match file_normals {
        Some(normals) => mesh.normals = normals,
        None => compute_welded_normals(&mut mesh),
    }
    // Texture coordinates where every corner has one, else none.
    let uvs: Option<Vec<Vec2>> = corner_uvs
        .iter()
        .map(|&t| parsed.texcoords.get(t).copied())
        .collect();
    mesh.uvs = uvs.unwrap_or_default();
    mesh.validate().map_err(|e| e.to_string())?;
    mesh.normalize_to_unit_box();
    Ok(mesh)
}

/// [`Mesh::compute_normals`] on the mesh welded by position, so that corners split only by
/// their normals, or duplicate `v` statements at one position, get the same normal.
fn compute_welded_normals(mesh: &mut Mesh) {
    let mut ids: HashMap<[u32; 3], u32> = HashMap::new();
    let mut welded = Mesh::default();
    let id: Vec<u32> = mesh
        .positions
        .iter()
        .map(|p| {
            let key = (*p + Vec3::ZERO).to_array().map(f32::to_bits);
            *ids.entry(key).or_insert_with(|| {
                welded.positions.push(*p);
                welded.positions.len() as u32 - 1
            })
        })
        .collect();
    welded.triangles = mesh
        .triangles
        .iter()
        .map(|t| t.map(|i| id[i as usize]))
        .collect();
    welded.compute_normals();
    mesh.normals = id.iter().map(|&w| welded.normals[w as usize]).collect();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::edge_mesh::EdgeMesh;
    use std::path::PathBuf;

    const CUBE_V: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n\
                          v 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n";

    fn parse(text: &str) -> Result<Mesh> {
        parse_obj_str(text, Path::new("test.obj"))
    }

    /// A file in a fresh temporary directory, removed on drop.
    struct TempFile(PathBuf);

    impl TempFile {
        fn new(name: &str, text: &str) -> Self {
            let dir = std::env::temp_dir().join(format!("artrender-obj-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let path = dir.join(name);
            std::fs::write(&path, text).unwrap();
            TempFile(path)
        }
    }

    impl Drop for TempFile {
        fn drop(&mut self) {
            let _ = std::fs::remove_file(&self.0);
        }
    }

    #[test]
    fn quads_are_triangulated_and_split_normals_weld() {
        let text = format!(
            "{CUBE_V}vn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 0 1 0\nvn -1 0 0\nvn 2 0 0\n\
             f 1//1 3//1 4//1 2//1\nf 5//2 6//2 8//2 7//2\nf 1//3 2//3 6//3 5//3\n\
             f 3//4 7//4 8//4 4//4\nf 1//5 5//5 7//5 3//5\nf 2//6 4//6 8//6 6//6\n"
        );
        let file = TempFile::new("cube.obj", &text);
        let mesh = load_obj(&file.0).unwrap();
        assert_eq!((mesh.positions.len(), mesh.triangles.len()), (24, 12));
        assert!(
            mesh.normals.contains(&Vec3::X),
            "file normals are normalised"
        );
        assert!(mesh.positions.iter().all(|p| p.abs().max_element() == 0.5));
        let edges = EdgeMesh::build(&mesh);
        assert_eq!((edges.edge_count(), edges.boundary_edges), (18, 0));
    }

    #[test]
    fn missing_normals_are_computed_across_seams() {
        // A tetrahedron whose vertex 1 is split by two normals on two of its faces.
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 1 0 0\nvn 0 1 0\n\
                    f 1//1 3//1 2//1\nf 1//2 2//1 4//1\nf 1 4 3\nf 2 3 4\n";
        let mesh = parse(text).unwrap();
        let corner: Vec<Vec3> = (0..mesh.positions.len())
            .filter(|&i| mesh.positions[i] == mesh.positions[0])
            .map(|i| mesh.normals[i])
            .collect();
        assert_eq!(corner.len(), 3, "split by the normals given and missing");
        assert!(corner.iter().all(|n| *n == corner[0]));
        assert!((corner[0] + Vec3::ONE.normalize()).length() < 1e-6);
        for n in &mesh.normals {
            assert!((n.length() - 1.0).abs() < 1e-6);
        }
        let edges = EdgeMesh::build(&mesh);
        assert_eq!((edges.edge_count(), edges.boundary_edges), (6, 0));
    }

    #[test]
    fn texture_coordinates_split_vertices_where_they_differ() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 1\n\
                    f 1/1 2/1 3/1\nf 1/2 3/1 2/2\n";
        let mesh = parse(text).unwrap();
        // Vertex 1 with two coordinates, vertex 2 with two; vertex 3 with one.
        assert_eq!(mesh.positions.len(), 5);
        assert_eq!(mesh.uvs.len(), 5);
        assert_eq!(mesh.uvs[0], Vec2::ZERO);
        assert!(mesh.uvs.contains(&Vec2::ONE));
    }

    #[test]
    fn texture_coordinates_on_some_corners_only_are_dropped() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5\nf 1/1 2/1 3\n";
        let mesh = parse(text).unwrap();
        assert!(mesh.uvs.is_empty());
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5\nf 1/1 2/1 3/1\n";
        assert_eq!(parse(text).unwrap().uvs, vec![Vec2::new(0.5, 0.0); 3]);
    }

    #[test]
    fn partial_normals_are_recomputed() {
        // The file's normal points the wrong way; the second face has none.
        let text = format!("{CUBE_V}vn 0 0 -1\nf 1//1 2//1 4//1\nf 1 4 3\n");
        let normals = parse(&text).unwrap().normals;
        assert!(normals.iter().all(|n| (*n - Vec3::Z).length() < 1e-6));
        let zero = format!("{CUBE_V}vn 0 0 0\nf 1//1 2//1 4//1\n");
        let normals = parse(&zero).unwrap().normals;
        assert!(normals.iter().all(|n| (*n - Vec3::Z).length() < 1e-6));
    }

    #[test]
    fn huge_and_tiny_file_normals_are_normalised() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 3e38\nvn 0 0 1e-44\n\
                    f 1//1 2//2 3//1\n";
        let normals = parse(text).unwrap().normals;
        assert!(normals.iter().all(|n| *n == Vec3::Z), "{normals:?}");
    }

    #[test]
    fn objects_and_polygons_are_merged() {
        let text = format!(
            "o first\n{CUBE_V}f 1 2 4 3\no second\nv 5 5 5\nv 6 5 5\nv 5 6 5\nf -3 -2 -1\n\
             o fan\nf 1 2 6 8 7 5\nl 1 2 3\np 3\n"
        );
        let mesh = parse(&text).unwrap();
        assert_eq!(mesh.triangles.len(), 2 + 1 + 4);
        mesh.validate().unwrap();
        let hi = mesh
            .positions
            .iter()
            .fold(Vec3::NEG_INFINITY, |m, p| m.max(*p));
        assert_eq!(hi.max_element(), 0.5);
    }

    #[test]
    fn unused_positions_are_dropped() {
        let text = "v 0 0 0\nv 100 100 100\nv 1 0 0\nv 0 1 0\nf 1 3 4\n";
        let mesh = parse(text).unwrap();
        assert_eq!(mesh.positions.len(), 3);
        assert!(mesh.positions.iter().all(|p| p.abs().max_element() <= 0.5));
    }

    #[test]
    fn comments_whitespace_and_crlf_are_accepted() {
        let text = "# a triangle\r\nv 0 0 0 # origin\r\n\tv  1 0 0\r\nv 0 1 0\r\n\r\nf 1 2 3#\r\n";
        assert_eq!(parse(text).unwrap().triangles.len(), 1);
    }

    #[test]
    fn a_missing_file_is_a_read_error() {
        let path = std::env::temp_dir().join("artrender-no-such-dir/none.obj");
        assert!(matches!(load_obj(&path), Err(Error::Read { .. })));
        let dir = std::env::temp_dir();
        assert!(matches!(load_obj(&dir), Err(Error::Read { .. })));
    }
}
