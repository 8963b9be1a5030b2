//! GPU resources shared by the pipelines, the capture passes, the kernels and the viewer: the
//! ramp textures with their layout and sampler, render targets, and texture readback.

use wgpu::util::DeviceExt;

use crate::error::Result;
use crate::gpu::readback::read_buffer;
use crate::gpu::Gpu;
use crate::reference::ramp::Ramp;

fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A WGSL vertex stage `vs_full_screen` drawing one triangle, (-1, -1), (3, -1), (-1, 3), that
/// covers the whole target: three vertices, no buffers.
pub(crate) const FULL_SCREEN_VS: &str = "@vertex
fn vs_full_screen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    let corner = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4f(corner * 2.0 - 1.0, 0.0, 1.0);
}
";

/// Bind group layout of the ramps (group 1 of the artsy pipeline): diffuse, specular, sampler.
pub fn ramp_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("ramps"),
        entries: &[
            texture_entry(0),
            texture_entry(1),
            wgpu::BindGroupLayoutEntry {
                binding: 2,
                visibility: wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
        ],
    })
}

/// The ramp sampler: clamp to edge, linear filtering, as the course set it.
pub fn ramp_sampler(device: &wgpu::Device) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("ramp sampler"),
        address_mode_u: wgpu::AddressMode::ClampToEdge,
        address_mode_v: wgpu::AddressMode::ClampToEdge,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    })
}

/// A depth attachment of `format` cleared to 1.0 (the far plane) and kept, as every pass here
/// uses, its stencil (where the format has one) cleared to 0, as the course app's
/// `clear(STENCIL_BUFFER_BIT)` with the default clear value.
pub(crate) fn cleared_depth(
    view: &wgpu::TextureView,
    format: wgpu::TextureFormat,
) -> wgpu::RenderPassDepthStencilAttachment<'_> {
    wgpu::RenderPassDepthStencilAttachment {
        view,
        depth_ops: Some(wgpu::Operations {
            load: wgpu::LoadOp::Clear(1.0),
            store: wgpu::StoreOp::Store,
        }),
        stencil_ops: format.has_stencil_aspect().then_some(wgpu::Operations {
            load: wgpu::LoadOp::Clear(0),
            store: wgpu::StoreOp::Store,
        }),
    }
}

/// A 2D render target.
pub(crate) fn target(
    device: &wgpu::Device,
    size: wgpu::Extent3d,
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// A ramp as a W × 1 RGBA8 unorm texture.
pub fn ramp_texture(gpu: &Gpu, ramp: &Ramp) -> wgpu::Texture {
    let texels = bytemuck::cast_slice(&ramp.texels);
    rgba8_texture(gpu, "ramp", (ramp.width() as u32, 1), texels)
}

/// A `width` × `height` RGBA8 unorm texture (no sRGB: texel values as stored) holding
/// `texels`, row by row from the top, for sampling.
pub(crate) fn rgba8_texture(
    gpu: &Gpu,
    label: &str,
    (width, height): (u32, u32),
    texels: &[u8],
) -> wgpu::Texture {
    gpu.device.create_texture_with_data(
        &gpu.queue,
        &wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        texels,
    )
}

/// The bind group of two ramp textures and the sampler.
pub fn ramp_bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    diffuse: &wgpu::Texture,
    specular: &wgpu::Texture,
    sampler: &wgpu::Sampler,
) -> wgpu::BindGroup {
    let d = diffuse.create_view(&Default::default());
    let s = specular.create_view(&Default::default());
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("ramps"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(&d),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(&s),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::Sampler(sampler),
            },
        ],
    })
}

/// Copies a 2D texture into a mappable buffer, submits `encoder`, and returns the tightly
/// packed texels (`texel_size` bytes each).
pub fn read_texture(
    gpu: &Gpu,
    encoder: &mut wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    size: wgpu::Extent3d,
    texel_size: u32,
) -> Result<Vec<u8>> {
    let row = size.width * texel_size;
    let padded =
        row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: u64::from(padded) * u64::from(size.height),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(size.height),
            },
        },
        size,
    );
    let done = std::mem::replace(
        encoder,
        gpu.device.create_command_encoder(&Default::default()),
    );
    gpu.submit([done.finish()]);
    let bytes = read_buffer(gpu, &buffer)?;
    let mut out = Vec::with_capacity((row * size.height) as usize);
    for y in 0..size.height as usize {
        let start = y * padded as usize;
        out.extend_from_slice(&bytes[start..start + row as usize]);
    }
    Ok(out)
}
