//! The verification harness: GPU results judged against the reference's per-sample bounds.
//!
//! - [`kernels`]: compute entry points that call the shading and silhouette functions;
//! - [`capture`]: the real fragment and outline vertex stages with their inputs or decisions
//!   captured;
//! - [`shading`], [`edges`], [`fragments`]: case generation and the per-sample checks;
//! - [`failures`]: failure records a person can act on.

pub mod capture;
pub mod diagnose;
pub mod edges;
pub mod es_diagnose;
pub mod es_edges;
pub mod es_frames;
pub mod es_gouraud;
pub mod es_normal;
pub mod es_outline;
pub mod es_render;
pub mod es_shading;
pub mod es_tangent;
pub mod failures;
pub mod fragments;
pub mod frames;
pub mod kernels;
pub mod lights;
pub mod normal_map;
pub mod outline_colour;
pub mod properties;
pub mod run;
pub mod shading;
pub mod streamed;

/// The sampler's sub-texel precision assumed for an adapter, in bits.
///
/// wgpu does not report `subTexelPrecisionBits`, so it is known per driver: Mesa's llvmpipe
/// (lavapipe on Vulkan and llvmpipe on GL share its sampler) reports 8 (vulkaninfo, Mesa
/// 22.3.6); NVIDIA's Vulkan driver reports 8. Anything else gets Vulkan's required minimum, 4.
pub fn sub_texel_bits(info: &wgpu::AdapterInfo) -> u32 {
    let name = info.name.to_lowercase();
    if name.contains("llvmpipe") || info.vendor == 0x10de {
        8
    } else {
        4
    }
}

/// The rasterizer's sub-pixel precision assumed for an adapter, in bits: how finely the GPU
/// snaps vertex positions, which sets the reference rasterizer's coverage uncertainty (see
/// `artrender_reference::raster`).
///
/// wgpu does not report `subPixelPrecisionBits` either: Mesa's llvmpipe (lavapipe on Vulkan and
/// llvmpipe on GL share its rasterizer) reports 8 (vulkaninfo, Mesa 22.3.6), and NVIDIA's Vulkan
/// driver 8. Anything else gets Vulkan's required minimum, 4, which only widens the ambiguous
/// band along edges.
pub fn sub_pixel_bits(info: &wgpu::AdapterInfo) -> u32 {
    let name = info.name.to_lowercase();
    if name.contains("llvmpipe") || info.vendor == 0x10de {
        8
    } else {
        4
    }
}

/// Runs `f(offset, chunk)` on contiguous chunks of `items` on every core and returns the
/// results in order. Chunks hold a multiple of `align` items and at least `min_chunk`, so
/// small inputs stay on one thread.
pub(crate) fn par_chunks<T: Sync, R: Send>(
    items: &[T],
    align: usize,
    min_chunk: usize,
    f: impl Fn(usize, &[T]) -> R + Sync,
) -> Vec<R> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let per = items
        .len()
        .div_ceil(threads)
        .max(min_chunk)
        .div_ceil(align)
        .max(1)
        * align;
    if items.len() <= per {
        return vec![f(0, items)];
    }
    std::thread::scope(|scope| {
        let f = &f;
        let workers: Vec<_> = items
            .chunks(per)
            .enumerate()
            .map(|(k, c)| scope.spawn(move || f(k * per, c)))
            .collect();
        workers
            .into_iter()
            .map(|w| w.join().expect("worker thread"))
            .collect()
    })
}
