//! Running the test kernels: many cases per dispatch, one readback, output buffers filled with
//! a sentinel first so an unwritten result can never pass.

use wgpu::util::DeviceExt;

mod stream;

use crate::error::Result;
use crate::gpu::program::compile;
use crate::gpu::readback::{map_read, map_write, read_buffer_prefix};
use crate::gpu::render::{ramp_bind_group, ramp_layout, ramp_sampler, ramp_texture, GpuModel};
use crate::gpu::shaders::{Module, ShaderSources};
use crate::gpu::Gpu;
use crate::reference::cases::{
    CounterBatch, OutlineResult, ShadingCase, ShadingResult, SENTINEL_WORD,
};
use crate::reference::counter::Key;
use crate::reference::edge_mesh::EdgeVertex;
use crate::reference::ramp::Ramp;
use crate::reference::scene::Frame;

/// A kernel's input: bytes to upload, or a range of a buffer already on the device.
enum Input<'a> {
    Bytes(&'a [u8]),
    Bound(wgpu::BufferBinding<'a>),
}

/// Invocations per workgroup (`WORKGROUP` in kernels.wgsl).
const WORKGROUP: u32 = 64;

/// The compiled kernels on one device.
#[derive(Debug)]
pub struct Kernels {
    gpu: Gpu,
    shading: wgpu::ComputePipeline,
    /// `k_shading_counter`: cases made on the GPU.
    shading_counter: wgpu::ComputePipeline,
    /// `k_counter_cases`: those cases written out.
    counter_cases: wgpu::ComputePipeline,
    outline: wgpu::ComputePipeline,
    shading_layout: wgpu::BindGroupLayout,
    /// Bindings 5 (the batch) and 2 (results) of `k_shading_counter`.
    counter_layout: wgpu::BindGroupLayout,
    /// Bindings 5 (the batch) and 6 (cases) of `k_counter_cases`.
    cases_layout: wgpu::BindGroupLayout,
    outline_layout: wgpu::BindGroupLayout,
    ramp_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    pool: std::sync::Mutex<Vec<(&'static str, wgpu::Buffer)>>,
    slots: std::sync::Mutex<Vec<StreamSlot>>,
}

/// One in-flight chunk's buffers: the cases are made in `host`; with mappable storage they are
/// copied into the cases buffer and the results read from the results buffer, otherwise they
/// go up through `staging` and the results come back through `readback`. (wgpu maps memory
/// for writing write-only, so the cases cannot be made in place.) A counter stream writes only
/// `batch`; its judge makes the cases again.
#[derive(Debug)]
struct StreamSlot {
    batch: wgpu::Buffer,
    cases: wgpu::Buffer,
    results: wgpu::Buffer,
    staging: Option<wgpu::Buffer>,
    readback: Option<wgpu::Buffer>,
    host: Vec<ShadingCase>,
    last: Option<wgpu::SubmissionIndex>,
    /// Cases the buffers hold.
    capacity: usize,
    /// Cases of the chunk in flight.
    len: usize,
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
    gpu.check_alive()?;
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
    gpu.device.poll(poll).map_err(|_| gpu.timeout_error())?;
    let deadline = std::time::Instant::now() + gpu.readback_timeout();
    loop {
        match rx.try_recv() {
            Ok(Ok(())) => {
                gpu.finished();
                return gpu.take_error();
            }
            Ok(Err(e)) => {
                gpu.check_alive()?;
                return Err(crate::Error::Gpu(format!("buffer mapping failed: {e}")));
            }
            Err(_) if std::time::Instant::now() > deadline => return Err(gpu.timeout_error()),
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
        let batch = wgpu::BindGroupLayoutEntry {
            binding: 5,
            ..uniform
        };
        let counter_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("k_shading_counter"),
            entries: &[batch, storage(2, false)],
        });
        let cases_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("k_counter_cases"),
            entries: &[batch, storage(6, false)],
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
        let shading_counter = pipeline(
            "k_shading_counter",
            &[Some(&counter_layout), Some(&ramp_layout)],
        );
        let counter_cases = pipeline("k_counter_cases", &[Some(&cases_layout)]);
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
            shading_counter,
            counter_cases,
            outline,
            shading_layout,
            counter_layout,
            cases_layout,
            outline_layout,
            ramp_layout,
            sampler: ramp_sampler(device),
            pool: Default::default(),
            slots: Default::default(),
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
            self.dispatch(
                &self.shading,
                &self.shading_layout,
                None,
                (1, bytemuck::cast_slice(chunk)),
                2,
                chunk.len(),
                Some(&ramps),
                |r| out.extend_from_slice(r),
            )?;
        }
        Ok(out)
    }

    /// The cases `first .. first + count` of the stream `key` as the GPU makes them
    /// (`k_counter_cases`), to compare with [`crate::reference::counter::shading_case_at`].
    pub fn run_counter_cases(
        &self,
        key: Key,
        first: u32,
        count: usize,
    ) -> Result<Vec<ShadingCase>> {
        self.counter_batches(
            &self.counter_cases,
            &self.cases_layout,
            key,
            first,
            count,
            6,
            None,
        )
    }

    /// Runs `k_shading_counter` on the cases `first .. first + count` of the stream `key`,
    /// which the GPU makes itself.
    pub fn run_shading_counter(
        &self,
        key: Key,
        first: u32,
        count: usize,
        diffuse: &Ramp,
        specular: &Ramp,
    ) -> Result<Vec<ShadingResult>> {
        let d = ramp_texture(&self.gpu, diffuse);
        let s = ramp_texture(&self.gpu, specular);
        let ramps = ramp_bind_group(&self.gpu.device, &self.ramp_layout, &d, &s, &self.sampler);
        self.counter_batches(
            &self.shading_counter,
            &self.counter_layout,
            key,
            first,
            count,
            2,
            Some(&ramps),
        )
    }

    /// Records `T` of the cases `first .. first + count` of the stream `key` from a counter
    /// kernel writing them at `output_binding`, in as many dispatches as the device needs.
    #[allow(clippy::too_many_arguments)]
    fn counter_batches<T: bytemuck::Pod>(
        &self,
        pipeline: &wgpu::ComputePipeline,
        layout: &wgpu::BindGroupLayout,
        key: Key,
        first: u32,
        count: usize,
        output_binding: u32,
        group1: Option<&wgpu::BindGroup>,
    ) -> Result<Vec<T>> {
        let batch = max_batch(&self.gpu, size_of::<T>()).max(1);
        let mut out = Vec::with_capacity(count);
        for at in (0..count).step_by(batch) {
            let batch = CounterBatch {
                key,
                first: first.wrapping_add(at as u32),
                count: batch.min(count - at) as u32,
            };
            let bytes = self.dispatch_counter(
                pipeline,
                layout,
                batch,
                output_binding,
                size_of::<T>(),
                group1,
            )?;
            out.extend_from_slice(&bytemuck::pod_collect_to_vec::<u8, T>(&bytes));
        }
        Ok(out)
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
            self.dispatch(
                &self.outline,
                &self.outline_layout,
                Some(bytemuck::bytes_of(frame)),
                (3, bytemuck::cast_slice(chunk)),
                4,
                chunk.len(),
                None,
                |r| out.extend_from_slice(r),
            )?;
        }
        Ok(out)
    }

    /// Runs `k_outline` for one frame on the edge-quad vertices of `model`, read where they
    /// already lie on the device (the outline pass draws from the same buffers), so that the
    /// many views of one model upload nothing but the frame.
    pub fn run_outline_model(&self, frame: &Frame, model: &GpuModel) -> Result<Vec<OutlineResult>> {
        let mut out = Vec::with_capacity(model.edge_vertex_count as usize);
        self.run_outline_model_with(frame, model, |_, r| out.extend_from_slice(r))?;
        Ok(out)
    }

    /// [`Kernels::run_outline_model`] handing each run's results to `judge` where they lie in
    /// the mapped readback buffer, with the index of its first vertex in the edge mesh (parts
    /// are cut between quads and runs at multiples of 16 vertices, so an edge's four vertices
    /// come in one run): nothing is copied or allocated for them.
    pub fn run_outline_model_with(
        &self,
        frame: &Frame,
        model: &GpuModel,
        mut judge: impl FnMut(usize, &[OutlineResult]),
    ) -> Result<()> {
        // A multiple of 16 vertices (768 bytes) keeps every chunk's offset a multiple of the
        // storage offset alignment, which WebGPU bounds by 256 bytes.
        let batch = (max_batch(&self.gpu, size_of::<EdgeVertex>()) / 16 * 16).max(16);
        for part in &model.edges {
            let count = part.vertex_count as usize;
            for at in (0..count).step_by(batch) {
                let n = batch.min(count - at);
                let input = wgpu::BufferBinding {
                    buffer: &part.draw.vertices,
                    offset: (at * size_of::<EdgeVertex>()) as u64,
                    size: std::num::NonZeroU64::new((n * size_of::<EdgeVertex>()) as u64),
                };
                self.dispatch_on(
                    &self.outline,
                    &self.outline_layout,
                    Some(bytemuck::bytes_of(frame)),
                    (3, Input::Bound(input)),
                    4,
                    n,
                    None,
                    |r| judge(part.first_vertex as usize + at, r),
                )?;
            }
        }
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn dispatch<T: bytemuck::Pod, R>(
        &self,
        pipeline: &wgpu::ComputePipeline,
        layout: &wgpu::BindGroupLayout,
        uniform: Option<&[u8]>,
        (input_binding, input): (u32, &[u8]),
        output_binding: u32,
        count: usize,
        group1: Option<&wgpu::BindGroup>,
        read: impl FnOnce(&[T]) -> R,
    ) -> Result<R> {
        self.dispatch_on(
            pipeline,
            layout,
            uniform,
            (input_binding, Input::Bytes(input)),
            output_binding,
            count,
            group1,
            read,
        )
    }

    /// One run of `pipeline` on `count` inputs (uploaded through a staging buffer, or already
    /// on the device), the sentinel-filled output of `T` records at `output_binding`, handed
    /// to `read` where they lie mapped (the output itself where storage may be mapped, else
    /// a readback copy).
    #[allow(clippy::too_many_arguments)]
    fn dispatch_on<T: bytemuck::Pod, R>(
        &self,
        pipeline: &wgpu::ComputePipeline,
        layout: &wgpu::BindGroupLayout,
        uniform: Option<&[u8]>,
        (input_binding, input): (u32, Input<'_>),
        output_binding: u32,
        count: usize,
        group1: Option<&wgpu::BindGroup>,
        read: impl FnOnce(&[T]) -> R,
    ) -> Result<R> {
        self.gpu.check_alive()?;
        let device = &self.gpu.device;
        let size = (count * size_of::<T>()) as u64;
        use wgpu::BufferUsages as U;
        // Where storage buffers may be mapped (a software adapter's are host memory), the
        // kernel's output is read where it wrote it; else through a readback copy.
        let direct = self.gpu.has(wgpu::Features::MAPPABLE_PRIMARY_BUFFERS);
        let output = if direct {
            self.pooled(
                "mapped results",
                size,
                U::STORAGE | U::COPY_DST | U::MAP_READ,
            )
        } else {
            self.pooled("results", size, U::STORAGE | U::COPY_SRC | U::COPY_DST)
        };
        let sentinel = self.sentinel(size)?;
        let readback = (!direct).then(|| self.pooled("readback", size, U::MAP_READ | U::COPY_DST));
        // Pooled buffers: after the first batch nothing is allocated (allocation and page
        // faults, not the kernel, dominated the time on software adapters).
        let staged = match input {
            Input::Bytes(bytes) => {
                let in_size = bytes.len() as u64;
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
                map_write(&self.gpu, &staging, bytes)?;
                Some((staging, cases, in_size))
            }
            Input::Bound(_) => None,
        };
        let input = match (&staged, input) {
            (Some((_, cases, in_size)), _) => sized(cases, *in_size),
            (None, Input::Bound(binding)) => wgpu::BindingResource::Buffer(binding),
            (None, Input::Bytes(_)) => unreachable!("bytes are always staged"),
        };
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
                resource: input,
            },
            wgpu::BindGroupEntry {
                binding: output_binding,
                resource: sized(&output, size),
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
        if let Some((staging, cases, in_size)) = &staged {
            encoder.copy_buffer_to_buffer(staging, 0, cases, 0, *in_size);
        }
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
        if let Some(readback) = &readback {
            encoder.copy_buffer_to_buffer(&output, 0, readback, 0, size);
        }
        self.gpu.submit([encoder.finish()]);
        let mapped = readback.as_ref().unwrap_or(&output);
        map_read(&self.gpu, mapped, size, |bytes| with_records(bytes, read))
    }

    /// One run of a counter kernel on `batch.count` cases: the batch in a uniform at binding
    /// 5, the sentinel-filled output of `record`-byte records at `output_binding`, read back.
    fn dispatch_counter(
        &self,
        pipeline: &wgpu::ComputePipeline,
        layout: &wgpu::BindGroupLayout,
        batch: CounterBatch,
        output_binding: u32,
        record: usize,
        group1: Option<&wgpu::BindGroup>,
    ) -> Result<Vec<u8>> {
        self.gpu.check_alive()?;
        let device = &self.gpu.device;
        let count = batch.count as usize;
        let size = (count * record) as u64;
        let output = self.pooled(
            "counter results",
            size,
            wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_SRC
                | wgpu::BufferUsages::COPY_DST,
        );
        let readback = self.pooled(
            "counter readback",
            size,
            wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        );
        let sentinel = self.sentinel(size)?;
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("counter batch"),
            contents: bytemuck::bytes_of(&batch),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: output_binding,
                    resource: sized(&output, size),
                },
            ],
        });
        let (x, y) = workgroups(device, count);
        let mut encoder = device.create_command_encoder(&Default::default());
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
        self.gpu.submit([encoder.finish()]);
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

/// `f` of the records in `bytes` (a whole number of them): where they lie when `bytes` is
/// aligned for `T` (wgpu aligns mappings to 8 bytes), else from an aligned copy.
fn with_records<T: bytemuck::Pod, R>(bytes: &[u8], f: impl FnOnce(&[T]) -> R) -> R {
    match bytemuck::try_cast_slice(bytes) {
        Ok(records) => f(records),
        Err(_) => f(&bytemuck::pod_collect_to_vec(bytes)),
    }
}
