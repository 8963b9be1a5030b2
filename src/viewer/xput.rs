//! Showing frames drawn on a GPU that cannot present to the display (`view --present copy`):
//! each composed frame is read back and put into the window with X11's `PutImage`, over a
//! connection of its own to the same X server.
//!
//! This is for a GPU server whose display is a virtual X server (Xvfb, a VNC server) or a
//! forwarded one, where the GPU's driver makes no surface: NVIDIA's Vulkan driver crashes
//! making one for an Xvfb window. The frame is composed in BGRA8, which is the byte order of a
//! 24-bit TrueColor window's 32-bit Z-format pixels on a little-endian server.

use std::sync::Arc;

use winit::raw_window_handle::{HasWindowHandle, RawWindowHandle};
use winit::window::Window;
use x11rb::connection::{Connection, RequestConnection};
use x11rb::protocol::xproto::{ConnectionExt, CreateGCAux, ImageFormat, ImageOrder};
use x11rb::rust_connection::RustConnection;

use crate::error::{Error, Result};

/// The format frames are composed in for [`Copier`].
pub const COPY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Bgra8Unorm;

/// A connection to the window's X server and what `PutImage` needs.
pub struct Copier {
    conn: RustConnection,
    window: u32,
    gc: u32,
    depth: u8,
    /// The most image bytes one request may carry.
    max_bytes: usize,
}

fn x11(what: &str, e: impl std::fmt::Display) -> Error {
    Error::Usage(format!("cannot show frames by copying them ({what}): {e}"))
}

impl Copier {
    /// Connects to the X server of `DISPLAY` and prepares to draw into `window`.
    pub fn new(window: &Arc<Window>) -> Result<Copier> {
        let handle = window
            .window_handle()
            .map_err(|e| x11("no window handle", e))?;
        let id = match handle.as_raw() {
            RawWindowHandle::Xlib(h) => u32::try_from(h.window)
                .map_err(|_| x11("the window", "its id does not fit 32 bits"))?,
            RawWindowHandle::Xcb(h) => h.window.get(),
            other => {
                return Err(x11(
                    "the window",
                    format!("it is not an X11 window ({other:?}); copying needs X11"),
                ))
            }
        };
        let (conn, _) = x11rb::connect(None).map_err(|e| x11("connecting to DISPLAY", e))?;
        let geometry = conn
            .get_geometry(id)
            .map_err(|e| x11("the window's geometry", e))?
            .reply()
            .map_err(|e| x11("the window's geometry", e))?;
        let setup = conn.setup();
        let format = setup
            .pixmap_formats
            .iter()
            .find(|f| f.depth == geometry.depth)
            .ok_or_else(|| {
                x11(
                    "the window",
                    format!("no pixmap format of depth {}", geometry.depth),
                )
            })?;
        if geometry.depth != 24
            || format.bits_per_pixel != 32
            || setup.image_byte_order != ImageOrder::LSB_FIRST
        {
            return Err(x11(
                "the window",
                format!(
                    "its pixels are depth {}, {} bits, {:?}; copying needs 24-bit colour in 32-bit \
                     little-endian pixels",
                    geometry.depth, format.bits_per_pixel, setup.image_byte_order
                ),
            ));
        }
        let gc = conn.generate_id().map_err(|e| x11("an id", e))?;
        conn.create_gc(gc, id, &CreateGCAux::new())
            .map_err(|e| x11("a graphics context", e))?;
        // The request's own 24 bytes come off its largest size.
        let max_bytes = conn.maximum_request_bytes().saturating_sub(24);
        Ok(Copier {
            conn,
            window: id,
            gc,
            depth: geometry.depth,
            max_bytes,
        })
    }

    /// Puts `pixels` (`width` × `height` BGRA8, rows packed) at the window's top left, in strips
    /// that each fit one request, and waits until the server has them.
    pub fn put(&self, width: u32, height: u32, pixels: &[u8]) -> Result<()> {
        let row = width as usize * 4;
        let rows_per_strip = (self.max_bytes / row.max(1)).clamp(1, height.max(1) as usize);
        for (k, strip) in pixels.chunks(row * rows_per_strip).enumerate() {
            let y = (k * rows_per_strip) as i16;
            self.conn
                .put_image(
                    ImageFormat::Z_PIXMAP,
                    self.window,
                    self.gc,
                    width as u16,
                    (strip.len() / row) as u16,
                    0,
                    y,
                    0,
                    self.depth,
                    strip,
                )
                .map_err(|e| x11("PutImage", e))?;
        }
        // A round trip: the frame is on the screen before the next one is drawn.
        self.conn
            .get_input_focus()
            .map_err(|e| x11("a round trip", e))?
            .reply()
            .map_err(|e| x11("a round trip", e))?;
        Ok(())
    }
}
