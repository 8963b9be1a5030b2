//! Running the test kernels: many cases per dispatch, one readback, output buffers filled with
//! a sentinel first so an unwritten result can never pass.

use wgpu::util::DeviceExt;

use crate::error::Result;
use crate::gpu::readback::{map_write, read_buffer_prefix};
use crate::gpu::render::{compile, ramp_bind_group, ramp_layout, ramp_sampler, ramp_texture};
use crate::gpu::shaders::{Module, ShaderSources};
use crate::gpu::Gpu;
use crate::reference::cases::{OutlineResult, ShadingCase, ShadingResult, SENTINEL_WORD};
use crate::reference::edge_mesh::EdgeVertex;
use crate::reference::ramp::Ramp;
use crate::reference::scene::Frame;

/// Invocations per workgroup (`WORKGROUP` in kernels.wgsl).
const WORKGROUP: u32 = 64;

/// The compiled kernels on one device.
#[derive(Debug)]
pub struct Kernels {
    gpu: Gpu,
    shading: wgpu::ComputePipeline,
    outline: wgpu::ComputePipeline,
    shading_layout: wgpu::BindGroupLayout,
    outline_layout: wgpu::BindGroupLayout,
    ramp_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    pool: std::sync::Mutex<Vec<(&'static str, wgpu::Buffer)>>,
}

fn storage(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE | wgpu::ShaderStages::VERTEX,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// Cases per chunk of [`Kernels::stream_shading`]: 10 MiB of cases, small enough that the
/// chunks in flight stay within the caches' reach, large enough that a dispatch's fixed cost is
/// small beside it (2¹⁷ and 2¹⁸ measured no faster on lavapipe, 2¹⁴ slower).
const STREAM_CHUNK: usize = 1 << 16;

/// Chunks of [`Kernels::stream_shading`] in flight at once: one the device runs, one being
/// judged, one being filled (on lavapipe with two cores, three gave 2.6 to 3.0 M samples/s
/// where two gave 1.8 to 2.0; four no more than three).
const STREAM_SLOTS: usize = 3;

/// One in-flight chunk's buffers: the cases are made in `host`; with mappable storage they are
/// copied into the cases buffer and the results read from the results buffer, otherwise they
/// go up through `staging` and the results come back through `readback`.
struct StreamSlot {
    cases: wgpu::Buffer,
    results: wgpu::Buffer,
    staging: Option<wgpu::Buffer>,
    readback: Option<wgpu::Buffer>,
    host: Vec<ShadingCase>,
    last: Option<wgpu::SubmissionIndex>,
}

fn sized(buffer: &wgpu::Buffer, bytes: u64) -> wgpu::BindingResource<'_> {
    wgpu::BindingResource::Buffer(wgpu::BufferBinding {
        buffer,
        offset: 0,
        size: std::num::NonZeroU64::new(bytes),
    })
}

/// The workgroup grid for `count` invocations: one row while the device allows, else rows of
/// the most workgroups a dimension takes (`case_index` in kernels.wgsl).
fn workgroups(device: &wgpu::Device, count: usize) -> (u32, u32) {
    let groups = (count as u32).div_ceil(WORKGROUP);
    let max = device.limits().max_compute_workgroups_per_dimension;
    if groups <= max {
        (groups, 1)
    } else {
        (max, groups.div_ceil(max))
    }
}

/// Maps the first `size` bytes of `buffer` once the submission `after` (the last that used
/// it) is done, waiting for that one only, so later submissions keep running; bounded by the
/// device's readback timeout.
fn map_after(
    gpu: &Gpu,
    buffer: &wgpu::Buffer,
    mode: wgpu::MapMode,
    size: u64,
    after: &Option<wgpu::SubmissionIndex>,
) -> Result<()> {
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.map_async(mode, ..size, move |r| {
        let _ = tx.send(r);
    });
    let poll = match after {
        Some(index) => wgpu::PollType::Wait {
            submission_index: Some(index.clone()),
            timeout: Some(gpu.readback_timeout()),
        },
        None => wgpu::PollType::Poll,
    };
    gpu.device
        .poll(poll)
        .map_err(|e| crate::Error::Gpu(format!("readback did not complete: {e}")))?;
    let deadline = std::time::Instant::now() + gpu.readback_timeout();
    loop {
        match rx.try_recv() {
            Ok(Ok(())) => return gpu.take_error(),
            Ok(Err(e)) => {
                gpu.check_alive()?;
                return Err(crate::Error::Gpu(format!("buffer mapping failed: {e}")));
            }
            Err(_) if std::time::Instant::now() > deadline => {
                return Err(crate::Error::Gpu("readback did not complete".into()));
            }
            Err(_) => {
                let _ = gpu.device.poll(wgpu::PollType::Poll);
                std::thread::yield_now();
            }
        }
    }
}

/// The largest batch one binding of `record_size`-byte records allows on this device.
pub fn max_batch(gpu: &Gpu, record_size: usize) -> usize {
    let limits = gpu.device.limits();
    let by_binding = limits.max_storage_buffer_binding_size as usize / record_size;
    let by_buffer = limits.max_buffer_size as usize / record_size;
    let by_dispatch =
        limits.max_compute_workgroups_per_dimension as usize * WORKGROUP as usize * 1024;
    by_binding.min(by_buffer).min(by_dispatch)
}

impl Kernels {
    /// Compiles the kernels of `sources`.
    pub fn new(gpu: &Gpu, sources: &ShaderSources) -> Result<Kernels> {
        let device = &gpu.device;
        let module = compile(gpu, sources, Module::Kernels)?;
        let shading_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("k_shading"),
            entries: &[storage(1, true), storage(2, false)],
        });
        let uniform = wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let outline_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("k_outline"),
            entries: &[uniform, storage(3, true), storage(4, false)],
        });
        let ramp_layout = ramp_layout(device);
        let pipeline = |entry: &str, groups: &[Option<&wgpu::BindGroupLayout>]| {
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(entry),
                bind_group_layouts: groups,
                immediate_size: 0,
            });
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: Some(&layout),
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let shading = pipeline("k_shading", &[Some(&shading_layout), Some(&ramp_layout)]);
        let outline = pipeline("k_outline", &[Some(&outline_layout)]);
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(crate::Error::Shader {
                location: "Kernels module".into(),
                message: e.to_string(),
            });
        }
        Ok(Kernels {
            gpu: gpu.clone(),
            shading,
            outline,
            shading_layout,
            outline_layout,
            ramp_layout,
            sampler: ramp_sampler(device),
            pool: Default::default(),
        })
    }

    /// The device.
    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// Runs `k_shading` on every case with the given ramps, in batches the device allows.
    pub fn run_shading(
        &self,
        cases: &[ShadingCase],
        diffuse: &Ramp,
        specular: &Ramp,
    ) -> Result<Vec<ShadingResult>> {
        let d = ramp_texture(&self.gpu, diffuse);
        let s = ramp_texture(&self.gpu, specular);
        let ramps = ramp_bind_group(&self.gpu.device, &self.ramp_layout, &d, &s, &self.sampler);
        let batch = max_batch(&self.gpu, size_of::<ShadingCase>()).max(1);
        let mut out = Vec::with_capacity(cases.len());
        for chunk in cases.chunks(batch) {
            let bytes = self.dispatch(
                &self.shading,
                &self.shading_layout,
                None,
                (1, bytemuck::cast_slice(chunk)),
                2,
                chunk.len(),
                size_of::<ShadingResult>(),
                Some(&ramps),
            )?;
            out.extend_from_slice(bytemuck::cast_slice(&bytes));
        }
        Ok(out)
    }

    /// Runs `k_shading` on `count` cases made by `fill` and judges them with `judge`, a chunk
    /// at a time, returning the first verdict `judge` gives (`None`: it gave none).
    ///
    /// `fill(first, cases)` writes cases `first .. first + cases.len()`; `judge(first, cases,
    /// results)` sees them with their results, read where they lie in the mapped buffer. Three
    /// chunks are in flight, so the device runs one while the caller fills the next and judges
    /// the last; the buffers are pooled, so after the first call nothing is allocated. On a
    /// device with mappable storage buffers (software adapters) the cases are copied straight
    /// into the kernel's input and the results read from its output: no staging copies. A
    /// verdict returns at once, with later chunks possibly still running on the device.
    pub fn stream_shading<T>(
        &self,
        count: usize,
        diffuse: &Ramp,
        specular: &Ramp,
        fill: impl Fn(usize, &mut [ShadingCase]),
        judge: impl Fn(usize, &[ShadingCase], &[ShadingResult]) -> Option<T>,
    ) -> Result<Option<T>> {
        self.gpu.check_alive()?;
        let d = ramp_texture(&self.gpu, diffuse);
        let s = ramp_texture(&self.gpu, specular);
        let ramps = ramp_bind_group(&self.gpu.device, &self.ramp_layout, &d, &s, &self.sampler);
        let chunk = STREAM_CHUNK
            .min(max_batch(&self.gpu, size_of::<ShadingCase>()))
            .min(count)
            .max(1);
        let direct = self.gpu.has(wgpu::Features::MAPPABLE_PRIMARY_BUFFERS);
        let sentinel = self.sentinel((chunk * size_of::<ShadingResult>()) as u64)?;
        let mut slots: Vec<StreamSlot> = (0..STREAM_SLOTS)
            .map(|k| self.stream_slot(k, chunk, direct))
            .collect();
        let mut inflight = std::collections::VecDeque::new();
        let mut next = 0;
        let mut free: Vec<usize> = (0..STREAM_SLOTS).rev().collect();
        loop {
            while let (Some(k), true) = (free.last().copied(), next < count) {
                free.pop();
                let len = chunk.min(count - next);
                let slot = &mut slots[k];
                let case_bytes = (len * size_of::<ShadingCase>()) as u64;
                let result_bytes = (len * size_of::<ShadingResult>()) as u64;
                slot.host.resize(len, bytemuck::Zeroable::zeroed());
                fill(next, &mut slot.host);
                // With mappable storage the kernel's input itself is written, else a staging
                // buffer that is copied into it.
                let upload = slot.staging.as_ref().unwrap_or(&slot.cases);
                map_after(
                    &self.gpu,
                    upload,
                    wgpu::MapMode::Write,
                    case_bytes,
                    &slot.last,
                )?;
                upload
                    .get_mapped_range_mut(..case_bytes)
                    .map_err(|e| crate::Error::Gpu(format!("buffer mapping failed: {e}")))?
                    .copy_from_slice(bytemuck::cast_slice(&slot.host));
                upload.unmap();
                let device = &self.gpu.device;
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: None,
                    layout: &self.shading_layout,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: sized(&slot.cases, case_bytes),
                        },
                        wgpu::BindGroupEntry {
                            binding: 2,
                            resource: sized(&slot.results, result_bytes),
                        },
                    ],
                });
                let mut encoder = device.create_command_encoder(&Default::default());
                if let Some(staging) = &slot.staging {
                    encoder.copy_buffer_to_buffer(staging, 0, &slot.cases, 0, case_bytes);
                }
                // Every result starts as the sentinel, so one the kernel never writes cannot pass.
                encoder.copy_buffer_to_buffer(&sentinel, 0, &slot.results, 0, result_bytes);
                {
                    let mut pass = encoder.begin_compute_pass(&Default::default());
                    pass.set_pipeline(&self.shading);
                    pass.set_bind_group(0, &group, &[]);
                    pass.set_bind_group(1, &ramps, &[]);
                    let (x, y) = workgroups(device, len);
                    pass.dispatch_workgroups(x, y, 1);
                }
                if let Some(readback) = &slot.readback {
                    encoder.copy_buffer_to_buffer(&slot.results, 0, readback, 0, result_bytes);
                }
                slot.last = Some(self.gpu.queue.submit([encoder.finish()]));
                inflight.push_back((k, next, len));
                next += len;
            }
            let Some((k, first, len)) = inflight.pop_front() else {
                return Ok(None);
            };
            let slot = &slots[k];
            let result_bytes = (len * size_of::<ShadingResult>()) as u64;
            let results = slot.readback.as_ref().unwrap_or(&slot.results);
            map_after(
                &self.gpu,
                results,
                wgpu::MapMode::Read,
                result_bytes,
                &slot.last,
            )?;
            let verdict = {
                let r = results
                    .get_mapped_range(..result_bytes)
                    .map_err(|e| crate::Error::Gpu(format!("buffer mapping failed: {e}")))?;
                match bytemuck::try_cast_slice(&r) {
                    Ok(r) => judge(first, &slot.host, r),
                    Err(_) => judge(first, &slot.host, &bytemuck::pod_collect_to_vec(&r)),
                }
            };
            results.unmap();
            if verdict.is_some() {
                return Ok(verdict);
            }
            free.push(k);
        }
    }

    /// The buffers of one in-flight chunk of [`Kernels::stream_shading`], pooled.
    fn stream_slot(&self, k: usize, chunk: usize, direct: bool) -> StreamSlot {
        use wgpu::BufferUsages as U;
        const ROLES: [[&str; 4]; STREAM_SLOTS] = [
            [
                "stream cases 0",
                "stream results 0",
                "stream staging 0",
                "stream readback 0",
            ],
            [
                "stream cases 1",
                "stream results 1",
                "stream staging 1",
                "stream readback 1",
            ],
            [
                "stream cases 2",
                "stream results 2",
                "stream staging 2",
                "stream readback 2",
            ],
        ];
        let [cases, results, staging, readback] = ROLES[k];
        let case_bytes = (chunk * size_of::<ShadingCase>()) as u64;
        let result_bytes = (chunk * size_of::<ShadingResult>()) as u64;
        if direct {
            StreamSlot {
                cases: self.pooled(cases, case_bytes, U::STORAGE | U::MAP_WRITE),
                results: self.pooled(
                    results,
                    result_bytes,
                    U::STORAGE | U::COPY_DST | U::MAP_READ,
                ),
                staging: None,
                readback: None,
                host: Vec::with_capacity(chunk),
                last: None,
            }
        } else {
            StreamSlot {
                cases: self.pooled(cases, case_bytes, U::STORAGE | U::COPY_DST),
                results: self.pooled(
                    results,
                    result_bytes,
                    U::STORAGE | U::COPY_DST | U::COPY_SRC,
                ),
                staging: Some(self.pooled(staging, case_bytes, U::MAP_WRITE | U::COPY_SRC)),
                readback: Some(self.pooled(readback, result_bytes, U::MAP_READ | U::COPY_DST)),
                host: Vec::with_capacity(chunk),
                last: None,
            }
        }
    }

    /// Runs `k_outline` on every edge-quad vertex for one frame.
    pub fn run_outline(
        &self,
        frame: &Frame,
        vertices: &[EdgeVertex],
    ) -> Result<Vec<OutlineResult>> {
        let batch = max_batch(&self.gpu, size_of::<EdgeVertex>()).max(1);
        let mut out = Vec::with_capacity(vertices.len());
        for chunk in vertices.chunks(batch) {
            let bytes = self.dispatch(
                &self.outline,
                &self.outline_layout,
                Some(bytemuck::bytes_of(frame)),
                (3, bytemuck::cast_slice(chunk)),
                4,
                chunk.len(),
                size_of::<OutlineResult>(),
                None,
            )?;
            out.extend_from_slice(bytemuck::cast_slice(&bytes));
        }
        Ok(out)
    }

    #[allow(clippy::too_many_arguments)]
    fn dispatch(
        &self,
        pipeline: &wgpu::ComputePipeline,
        layout: &wgpu::BindGroupLayout,
        uniform: Option<&[u8]>,
        (input_binding, input): (u32, &[u8]),
        output_binding: u32,
        count: usize,
        record: usize,
        group1: Option<&wgpu::BindGroup>,
    ) -> Result<Vec<u8>> {
        self.gpu.check_alive()?;
        let device = &self.gpu.device;
        let size = (count * record) as u64;
        let in_size = input.len() as u64;
        // Pooled buffers: after the first batch nothing is allocated (allocation and page
        // faults, not the kernel, dominated the time on software adapters).
        let staging = self.pooled(
            "staging",
            in_size,
            wgpu::BufferUsages::MAP_WRITE | wgpu::BufferUsages::COPY_SRC,
        );
        let cases = self.pooled(
            "cases",
            in_size,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        let output = self.pooled(
            "results",
            size,
            wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_SRC
                | wgpu::BufferUsages::COPY_DST,
        );
        let sentinel = self.sentinel(size)?;
        let readback = self.pooled(
            "readback",
            size,
            wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        );
        map_write(&self.gpu, &staging, input)?;
        fn binding(buffer: &wgpu::Buffer, bytes: u64) -> wgpu::BindingResource<'_> {
            wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer,
                offset: 0,
                size: std::num::NonZeroU64::new(bytes),
            })
        }
        let input = &cases;
        let uniform_buf = uniform.map(|u| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("frame"),
                contents: u,
                usage: wgpu::BufferUsages::UNIFORM,
            })
        });
        let mut entries = vec![
            wgpu::BindGroupEntry {
                binding: input_binding,
                resource: binding(input, in_size),
            },
            wgpu::BindGroupEntry {
                binding: output_binding,
                resource: binding(&output, size),
            },
        ];
        if let Some(u) = &uniform_buf {
            entries.push(wgpu::BindGroupEntry {
                binding: 0,
                resource: u.as_entire_binding(),
            });
        }
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout,
            entries: &entries,
        });
        let (x, y) = workgroups(device, count);
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(&staging, 0, input, 0, in_size);
        // Every result starts as the sentinel, so one the kernel never writes cannot pass.
        encoder.copy_buffer_to_buffer(&sentinel, 0, &output, 0, size);
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &group, &[]);
            if let Some(g) = group1 {
                pass.set_bind_group(1, g, &[]);
            }
            pass.dispatch_workgroups(x.max(1), y, 1);
        }
        encoder.copy_buffer_to_buffer(&output, 0, &readback, 0, size);
        self.gpu.queue.submit([encoder.finish()]);
        read_buffer_prefix(&self.gpu, &readback, size)
    }

    /// A buffer of at least `size` bytes for `role`, reused across dispatches.
    fn pooled(&self, role: &'static str, size: u64, usage: wgpu::BufferUsages) -> wgpu::Buffer {
        let mut pool = self.pool.lock().expect("buffer pool");
        if let Some(b) = pool.iter().find(|(r, b)| *r == role && b.size() >= size) {
            return b.1.clone();
        }
        pool.retain(|(r, _)| *r != role);
        let buffer = self.gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(role),
            size: size.max(4).next_power_of_two(),
            usage,
            mapped_at_creation: false,
        });
        pool.push((role, buffer.clone()));
        buffer
    }

    /// A buffer of at least `size` bytes holding the sentinel, written once.
    fn sentinel(&self, size: u64) -> Result<wgpu::Buffer> {
        let mut pool = self.pool.lock().expect("buffer pool");
        if let Some(b) = pool
            .iter()
            .find(|(r, b)| *r == "sentinel" && b.size() >= size)
        {
            return Ok(b.1.clone());
        }
        pool.retain(|(r, _)| *r != "sentinel");
        let bytes = size.max(4).next_power_of_two();
        let words = vec![SENTINEL_WORD; (bytes / 4) as usize];
        let buffer = self
            .gpu
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("sentinel"),
                contents: bytemuck::cast_slice(&words),
                usage: wgpu::BufferUsages::COPY_SRC,
            });
        pool.push(("sentinel", buffer.clone()));
        Ok(buffer)
    }
}
