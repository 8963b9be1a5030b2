//! Copying results back from the GPU with a bounded wait.

use std::sync::mpsc;
use std::time::Duration;

use crate::error::{Error, Result};
use crate::gpu::Gpu;

/// Maps `buffer` (created with `MAP_READ`) after the work submitted so far and returns its
/// bytes.
pub fn read_buffer(gpu: &Gpu, buffer: &wgpu::Buffer) -> Result<Vec<u8>> {
    read_buffer_prefix(gpu, buffer, buffer.size())
}

/// Like [`read_buffer`], for the first `size` bytes only (a pooled buffer may be larger).
pub fn read_buffer_prefix(gpu: &Gpu, buffer: &wgpu::Buffer, size: u64) -> Result<Vec<u8>> {
    map_read(gpu, buffer, size, |bytes| bytes.to_vec())
}

/// Maps the first `size` bytes of `buffer` (`MAP_READ`) after the work submitted so far, with
/// a bounded wait, hands them to `f`, and unmaps.
pub fn map_read<T>(
    gpu: &Gpu,
    buffer: &wgpu::Buffer,
    size: u64,
    f: impl FnOnce(&[u8]) -> T,
) -> Result<T> {
    wait_mapped(gpu, buffer, wgpu::MapMode::Read, size)?;
    let out = {
        let view = buffer
            .get_mapped_range(..size)
            .map_err(|e| Error::Gpu(format!("buffer mapping failed: {e}")))?;
        f(&view)
    };
    buffer.unmap();
    Ok(out)
}

/// Maps the start of `buffer` (`MAP_WRITE`), copies `data` there, and unmaps.
pub fn map_write(gpu: &Gpu, buffer: &wgpu::Buffer, data: &[u8]) -> Result<()> {
    let size = data.len() as u64;
    wait_mapped(gpu, buffer, wgpu::MapMode::Write, size)?;
    {
        let mut view = buffer
            .get_mapped_range_mut(..size)
            .map_err(|e| Error::Gpu(format!("buffer mapping failed: {e}")))?;
        view.copy_from_slice(data);
    }
    buffer.unmap();
    Ok(())
}

fn wait_mapped(gpu: &Gpu, buffer: &wgpu::Buffer, mode: wgpu::MapMode, size: u64) -> Result<()> {
    // Nothing more waits on a device that is lost or still busy past its time limit.
    gpu.check_alive()?;
    let (tx, rx) = mpsc::channel();
    buffer.map_async(mode, ..size, move |r| {
        let _ = tx.send(r);
    });
    gpu.device
        .poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: Some(gpu.readback_timeout()),
        })
        .map_err(|_| gpu.timeout_error())?;
    match rx.recv_timeout(Duration::from_secs(1)) {
        Ok(Ok(())) => gpu.finished(),
        Ok(Err(e)) => {
            // A lost device fails every mapping: say that rather than the mapping's own error.
            gpu.check_alive()?;
            return Err(Error::Gpu(format!("buffer mapping failed: {e}")));
        }
        Err(_) => return Err(gpu.timeout_error()),
    }
    gpu.take_error()
}
