//! Ramp textures: the built-in ones, generated here (the same values as the course's files,
//! see seed-facts "The ramps"), and ramp images a user names.
//!
//! A ramp image must be a PNG. It is read by its **top row** only: the lookup is
//! one-dimensional, and uploading a W × 1 texture makes the vertical coordinate irrelevant, so
//! an N × 1 image is its one row, a 1 × N image is one texel and a 1-texel ramp is constant.
//! Any size up to [`MAX_RAMP_WIDTH`] × [`MAX_RAMP_HEIGHT`] (powers of two or not), any bit
//! depth and every PNG colour type is accepted, each converted to RGBA8 by the `image` crate:
//!
//! - **grey** (1, 2, 4, 8 or 16 bits) becomes r = g = b, with alpha 255; low bit depths are
//!   scaled to the full range (a 1-bit 1 is 255);
//! - **grey with alpha** keeps its alpha; **RGB** gets alpha 255; **RGBA** is kept as it is;
//! - **palette** images are expanded through their palette, with the alpha of a `tRNS` chunk
//!   where there is one;
//! - **16-bit** channels become 8 bits rounded to nearest, (c + 128) / 257 in integers, which
//!   is round(c · 255 / 65535): 511 becomes 2, not the high byte 1.
//!
//! Alpha is kept in the [`Ramp`] but the shading never reads it. Gamma, sRGB and colour
//! profile chunks are ignored: texel values are used as stored, as the course's loader did.
//!
//! Decoding is bounded before anything is allocated: the header's size is checked against
//! the maxima first, and the decoder may allocate at most [`MAX_RAMP_ALLOC`] bytes.

use std::io::Cursor;
use std::panic::AssertUnwindSafe;
use std::path::Path;

use image::{ImageError, ImageFormat, ImageReader};

use crate::error::{Error, Result};
use crate::reference::ramp::Ramp;

/// Which lookup a ramp serves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RampRole {
    /// Looked up with 0.5·(n·l) + 0.5.
    Diffuse,
    /// Looked up with max(h·n, 0)^s.
    Specular,
}

/// Built-in diffuse ramps.
pub const DIFFUSE_RAMPS: &[&str] = &["standard", "toon", "coolwarm"];
/// Built-in specular ramps.
pub const SPECULAR_RAMPS: &[&str] = &["standard", "toon", "none"];

/// The width of the built-in ramps, as the course's.
pub const RAMP_WIDTH: usize = 256;

fn round_unit(v: f64) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// A built-in ramp by role and name.
pub fn builtin_ramp(role: RampRole, name: &str) -> Option<Ramp> {
    let x = 0..RAMP_WIDTH;
    let w = RAMP_WIDTH as f64;
    Some(match (role, name) {
        // Texel x's centre is n·l = (2x + 1)/256 − 1 = (2x − 255)/256: the ramp holds
        // max(n·l, 0) there, so linear filtering reproduces the plain diffuse term.
        (RampRole::Diffuse, "standard") => {
            Ramp::grey(x.map(|x| round_unit((2.0 * x as f64 - 255.0) / w)))
        }
        (RampRole::Diffuse, "toon") => Ramp::grey(x.map(|x| match x {
            0..=127 => 0,
            128..=191 => 152,
            _ => 255,
        })),
        (RampRole::Diffuse, "coolwarm") => {
            Ramp::new(x.map(|x| coolwarm(x as f64 / (w - 1.0))).collect())
        }
        // Texel x's centre is u = (x + 0.5)/256: the ramp holds u, the identity.
        (RampRole::Specular, "standard") => Ramp::grey(x.map(|x| round_unit((x as f64 + 0.5) / w))),
        (RampRole::Specular, "toon") => Ramp::grey(x.map(|x| if x < 128 { 0 } else { 255 })),
        (RampRole::Specular, "none") => Ramp::grey(x.map(|_| 0)),
        _ => return None,
    })
}

/// A cool-to-warm tone in the spirit of Gooch et al. 1998: blue in shadow, grey at the
/// terminator, pale yellow in full light.
fn coolwarm(t: f64) -> [u8; 4] {
    let cool = [0.12, 0.24, 0.80];
    let mid = [0.50, 0.50, 0.50];
    let warm = [1.00, 0.95, 0.60];
    let (a, b, s) = if t < 0.5 {
        (cool, mid, t * 2.0)
    } else {
        (mid, warm, t * 2.0 - 1.0)
    };
    let c = |i: usize| round_unit(a[i] + (b[i] - a[i]) * s);
    [c(0), c(1), c(2), 255]
}

/// The file name of a built-in ramp under `data/`: `toonDiffuse.png` and so on.
pub fn builtin_file_name(role: RampRole, name: &str) -> String {
    let role = match role {
        RampRole::Diffuse => "Diffuse",
        RampRole::Specular => "Specular",
    };
    format!("{name}{role}.png")
}

/// Every built-in ramp with its role and name.
pub fn all_builtin() -> Vec<(RampRole, &'static str, Ramp)> {
    let d = DIFFUSE_RAMPS.iter().map(|n| (RampRole::Diffuse, *n));
    let s = SPECULAR_RAMPS.iter().map(|n| (RampRole::Specular, *n));
    d.chain(s)
        .filter_map(|(r, n)| builtin_ramp(r, n).map(|ramp| (r, n, ramp)))
        .collect()
}

/// A ramp as an image `height` rows tall, every row the same (the layout of the course's files).
pub fn ramp_image(ramp: &Ramp, height: u32) -> image::RgbaImage {
    image::RgbaImage::from_fn(ramp.width() as u32, height, |x, _| {
        image::Rgba(ramp.texels[x as usize])
    })
}

/// Reads a ramp image: its top row, as RGBA8.
pub fn load_ramp(path: &Path) -> Result<Ramp> {
    let bytes = std::fs::read(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    decode_ramp(&bytes, path)
}

/// The widest ramp image accepted: 8192 texels, the 2D texture size that wgpu's default
/// limits (and WebGPU) guarantee, far beyond what an 8-bit lookup can resolve.
pub const MAX_RAMP_WIDTH: u32 = 8192;

/// The tallest ramp image accepted. Only the top row is used, but the whole image is decoded.
pub const MAX_RAMP_HEIGHT: u32 = 65536;

/// The most memory the PNG decoder may allocate for one ramp image, in bytes (256 MiB).
pub const MAX_RAMP_ALLOC: u64 = 256 << 20;

/// Decodes ramp image bytes by the rules of the module documentation; `path` names the source
/// in errors.
///
/// Fails with [`Error::Ramp`] if the bytes are not a PNG, are truncated or corrupt, or
/// describe an image larger than the maxima.
pub fn decode_ramp(bytes: &[u8], path: &Path) -> Result<Ramp> {
    let bad = |reason: String| Error::Ramp {
        path: path.to_path_buf(),
        reason,
    };
    let img = decode_png(
        bytes,
        (MAX_RAMP_WIDTH, MAX_RAMP_HEIGHT),
        "a ramp image",
        &bad,
    )?;
    // Convert only the row that is used: the whole image in RGBA8 could double the memory.
    let row = img.crop_imm(0, 0, img.width(), 1).to_rgba8();
    Ok(Ramp::new(row.pixels().map(|p| p.0).collect()))
}

/// Decodes PNG bytes of at most `max` (width, height) pixels, bounded as the module
/// documentation says; `what` names the image in the size error ("a ramp image"), `bad` makes
/// the error of a reason.
pub(crate) fn decode_png(
    bytes: &[u8],
    (max_width, max_height): (u32, u32),
    what: &str,
    bad: &dyn Fn(String) -> Error,
) -> Result<image::DynamicImage> {
    match image::guess_format(bytes) {
        Ok(ImageFormat::Png) => {}
        Ok(other) => {
            let name = format!("{other:?}").to_uppercase();
            return Err(bad(format!("not a PNG image (it looks like {name})")));
        }
        Err(_) => return Err(bad("not a PNG image".into())),
    }
    // The size first, from the header chunk that the PNG format requires to come first, so
    // that an absurd image is refused with its size in the message and before the decoder
    // runs at all.
    let size = header_size(bytes);
    if let Some((width, height)) = size {
        if width == 0 || height == 0 {
            return Err(bad(format!("the image is empty ({width}x{height} pixels)")));
        }
        if width > max_width || height > max_height {
            return Err(bad(format!(
                "the image is {width}x{height} pixels; {what} may be at most \
                 {max_width}x{max_height}"
            )));
        }
    }
    check_palette(bytes).map_err(bad)?;
    let mut reader = ImageReader::with_format(Cursor::new(bytes), ImageFormat::Png);
    // The same size limits again, for the decoder's own checks, and a bound on its memory.
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(max_width);
    limits.max_image_height = Some(max_height);
    limits.max_alloc = Some(MAX_RAMP_ALLOC);
    reader.limits(limits);
    // The decoder is third-party code fed with a stranger's bytes; it has panicked on a case
    // `check_palette` now catches, so any other panic is turned into an error too. The panic
    // hook still prints the panic, which keeps such a case visible.
    let decoded =
        std::panic::catch_unwind(AssertUnwindSafe(|| reader.decode())).map_err(|panic| {
            bad(format!(
                "corrupt PNG: the PNG decoder panicked ({})",
                panic_text(&panic)
            ))
        })?;
    let img = decoded.map_err(|e| match (e, size) {
        (ImageError::Limits(_), Some((width, height))) => bad(format!(
            "decoding the {width}x{height} image needs more than {} MiB",
            MAX_RAMP_ALLOC >> 20
        )),
        (e, _) => bad(describe(e)),
    })?;
    if img.width() == 0 || img.height() == 0 {
        // Not reached through the checks above and the decoder's own; kept so that a decoder
        // change could never hand an empty image on.
        return Err(bad("the image is empty".into()));
    }
    Ok(img)
}

/// Rejects a PLTE chunk whose length is not a whole number of RGB entries, which the PNG
/// format forbids and on which the `png` crate 0.18 panics while expanding a palette image.
fn check_palette(bytes: &[u8]) -> std::result::Result<(), String> {
    // Chunks after the 8-byte signature: length (4 bytes, big-endian), type (4), data, CRC (4).
    let mut at = 8usize;
    while let Some(head) = bytes.get(at..at + 8) {
        let len = u32::from_be_bytes([head[0], head[1], head[2], head[3]]);
        if &head[4..8] == b"PLTE" && len % 3 != 0 {
            return Err(format!(
                "corrupt PNG: the PLTE chunk is {len} bytes long, not a whole number of RGB \
                 entries"
            ));
        }
        at = at.saturating_add(12).saturating_add(len as usize);
    }
    Ok(())
}

/// The message of a caught panic, if it has one.
fn panic_text(panic: &(dyn std::any::Any + Send)) -> String {
    let text = match (panic.downcast_ref::<&str>(), panic.downcast_ref::<String>()) {
        (Some(s), _) => s,
        (_, Some(s)) => s.as_str(),
        _ => "no message",
    };
    text.chars().take(120).collect()
}

/// The width and height in the IHDR chunk of PNG bytes, if the bytes go that far.
fn header_size(bytes: &[u8]) -> Option<(u32, u32)> {
    // The 8-byte signature, then IHDR's length and type, then width and height, big-endian.
    if bytes.get(12..16)? != b"IHDR" {
        return None;
    }
    let word = |at: usize| Some(u32::from_be_bytes(bytes.get(at..at + 4)?.try_into().ok()?));
    Some((word(16)?, word(20)?))
}

/// The decoder's error as one line: a truncated file says so, a corrupt one says what the
/// PNG decoder found, without the Rust debug formatting of chunk types it contains.
fn describe(error: ImageError) -> String {
    let text = match &error {
        ImageError::IoError(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => {
            "truncated PNG (the data ends early)".to_string()
        }
        ImageError::Decoding(_) => {
            let text = error.to_string();
            let detail = text
                .strip_prefix("Format error decoding Png: ")
                .unwrap_or(&text);
            format!("corrupt PNG: {}", name_chunk_types(detail))
        }
        _ => error.to_string(),
    };
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Replaces each `ChunkType { type: IDAT, critical: true, … }` by `IDAT`.
fn name_chunk_types(text: &str) -> String {
    const OPEN: &str = "ChunkType { type: ";
    let mut out = String::new();
    let mut rest = text;
    while let Some(start) = rest.find(OPEN) {
        let after = &rest[start + OPEN.len()..];
        let Some(end) = after.find(" }") else {
            break;
        };
        out.push_str(&rest[..start]);
        out.push_str(after[..end].split(',').next().unwrap_or(""));
        rest = &after[end + 2..];
    }
    out.push_str(rest);
    out
}

impl RampRole {
    /// The role's name in messages: `diffuse` or `specular`.
    pub fn name(self) -> &'static str {
        match self {
            RampRole::Diffuse => "diffuse",
            RampRole::Specular => "specular",
        }
    }

    /// The built-in ramps of this role.
    pub fn builtin_names(self) -> &'static [&'static str] {
        match self {
            RampRole::Diffuse => DIFFUSE_RAMPS,
            RampRole::Specular => SPECULAR_RAMPS,
        }
    }

    /// The other role.
    fn other(self) -> RampRole {
        match self {
            RampRole::Diffuse => RampRole::Specular,
            RampRole::Specular => RampRole::Diffuse,
        }
    }
}

/// A ramp given on the command line: a built-in name for the role, or a path to an image.
///
/// A name that is neither (no such file, and nothing that looks like a path: no `/`, no `.`)
/// is reported as an unknown ramp with the role's built-in names, and, where it is a built-in
/// ramp of the other role, says so.
pub fn resolve_ramp(role: RampRole, spec: &str) -> Result<Ramp> {
    if let Some(ramp) = builtin_ramp(role, spec) {
        return Ok(ramp);
    }
    let path = Path::new(spec);
    if path.exists() || spec.contains('/') || spec.contains('.') {
        return load_ramp(path);
    }
    let other = role.other();
    let elsewhere = if other.builtin_names().contains(&spec) {
        format!("; {spec} is a {} ramp", other.name())
    } else {
        String::new()
    };
    Err(Error::UnknownRamp {
        name: spec.to_string(),
        role: role.name(),
        known: format!("{}{elsewhere}", role.builtin_names().join(", ")),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toon_ramps_have_the_course_values() {
        let d = builtin_ramp(RampRole::Diffuse, "toon").unwrap();
        assert_eq!(d.texels[127][0], 0);
        assert_eq!(d.texels[128][0], 152);
        assert_eq!(d.texels[191][0], 152);
        assert_eq!(d.texels[192][0], 255);
        let s = builtin_ramp(RampRole::Specular, "toon").unwrap();
        assert_eq!((s.texels[127][0], s.texels[128][0]), (0, 255));
    }

    #[test]
    fn data_files_are_the_generated_ramps() {
        // data/ holds the built-in ramps for users to start from; keep them generated.
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
        for (role, name, ramp) in all_builtin() {
            let file = dir.join(builtin_file_name(role, name));
            let loaded = load_ramp(&file)
                .unwrap_or_else(|e| panic!("{e} (run `cargo run --example make_data`)"));
            assert_eq!(
                loaded,
                ramp,
                "{} differs from the generator",
                file.display()
            );
        }
    }

    #[test]
    fn not_an_image_is_an_error_naming_the_file() {
        let e = decode_ramp(b"hello", Path::new("x.png"))
            .unwrap_err()
            .to_string();
        assert_eq!(e, "x.png: unreadable ramp image: not a PNG image");
    }
}
