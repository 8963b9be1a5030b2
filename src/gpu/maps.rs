//! The normal map and the surface texture of a normal-mapped surface on the GPU: their
//! textures, the sampler (repeat, linear filtering) and the flags that say which are on. They
//! bind with the ramps' layout ([`crate::gpu::resources::ramp_layout`]): two textures and a
//! sampler.
//!
//! Texture coordinate v = 0 is the image's first (top) row, as WebGL reads an image it is not
//! told to flip. The course samples with mipmaps (`NEAREST_MIPMAP_LINEAR`); artrender samples
//! the full-size image only.

use wgpu::util::DeviceExt;

use crate::gpu::resources::rgba8_texture;
use crate::gpu::Gpu;

/// The normal map, the surface texture and which of the two are on, bound for one frame.
#[derive(Debug)]
pub struct GpuMaps {
    pub(crate) textures: wgpu::BindGroup,
    pub(crate) flags: wgpu::Buffer,
}

/// WGSL `MapFlags` of `shaders/normal_mapped.wgsl`, padded to 16 bytes.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct MapFlags {
    use_normal_map: u32,
    use_texture: u32,
    _pad: [u32; 2],
}

/// An RGBA8 texture of `image` (not sRGB: texels as stored), or of one white texel.
fn map_texture(gpu: &Gpu, image: Option<&image::RgbaImage>) -> wgpu::Texture {
    let white = image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4]));
    let image = image.unwrap_or(&white);
    rgba8_texture(gpu, "map", image.dimensions(), image.as_raw())
}

/// Uploads the maps of one surface: each is on where given.
pub(crate) fn upload_maps(
    gpu: &Gpu,
    layout: &wgpu::BindGroupLayout,
    normal_map: Option<&image::RgbaImage>,
    texture: Option<&image::RgbaImage>,
) -> GpuMaps {
    let device = &gpu.device;
    let views = [normal_map, texture].map(|m| map_texture(gpu, m).create_view(&Default::default()));
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("map sampler"),
        address_mode_u: wgpu::AddressMode::Repeat,
        address_mode_v: wgpu::AddressMode::Repeat,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    });
    let textures = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("maps"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(&views[0]),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(&views[1]),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::Sampler(&sampler),
            },
        ],
    });
    let flags = MapFlags {
        use_normal_map: u32::from(normal_map.is_some()),
        use_texture: u32::from(texture.is_some()),
        _pad: [0; 2],
    };
    let flags = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("map flags"),
        contents: bytemuck::bytes_of(&flags),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    GpuMaps { textures, flags }
}
