//! Streaming many shading cases through `k_shading`: chunks filled, run and judged on every
//! core at once while the device runs the others.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use super::{map_after, max_batch, sized, workgroups, Kernels, StreamSlot};
use crate::error::{Error, Result};
use crate::gpu::render::{ramp_bind_group, ramp_texture};
use crate::reference::cases::{CounterBatch, ShadingCase, ShadingResult};
use crate::reference::counter::Key;
use crate::reference::ramp::Ramp;

/// Cases per chunk: 5 MiB of cases, small enough that the chunks in flight stay within the
/// caches' reach, large enough that a dispatch's fixed cost is small beside it.
const STREAM_CHUNK: usize = 1 << 15;

/// The fewest cases a chunk is cut to: below this a dispatch's fixed cost shows.
const MIN_CHUNK: usize = 4096;

/// Cases filled at a time: 40 KiB, copied into the mapped buffer while they are in the L1
/// cache.
const FILL_BLOCK: usize = 256;

/// Chunks each worker thread keeps in flight: one the device runs while the worker fills or
/// judges the other.
const SLOTS_PER_WORKER: usize = 2;

/// Where a stream's cases come from.
#[derive(Clone, Copy)]
enum Source<'a> {
    /// Made on the CPU by `fill(first, cases)` and uploaded (`k_shading`).
    Upload(&'a (dyn Fn(usize, &mut [ShadingCase]) + Sync)),
    /// Made by the GPU itself from the key and each case's index (`k_shading_counter`), and
    /// by the judge again on the CPU: only the results travel.
    Counter(Key),
}

/// What the workers share: the next chunk to take, and where to stop.
struct Progress<T> {
    /// Index of the next chunk to take.
    next: AtomicUsize,
    /// Chunks from this index on are not taken: the lowest chunk with a verdict, or 0 after an
    /// error.
    limit: AtomicUsize,
    /// The lowest chunk's verdict so far, with the chunk's index.
    verdict: Mutex<Option<(usize, T)>>,
    /// The first error any worker met.
    error: Mutex<Option<Error>>,
    /// Whether a worker met an error (its slots may hold a pending mapping, so none goes
    /// back to the pool).
    failed: AtomicBool,
}

impl<T> Progress<T> {
    /// The next chunk to run, or `None` when every chunk below the limit is taken.
    fn take(&self, chunks: usize) -> Option<usize> {
        let k = self.next.fetch_add(1, Ordering::Relaxed);
        (k < chunks && k < self.limit.load(Ordering::Acquire)).then_some(k)
    }

    /// Records a verdict for chunk `k`; chunks after it are no longer taken.
    fn found(&self, k: usize, verdict: T) {
        let mut best = self.verdict.lock().expect("stream verdict");
        if best.as_ref().is_none_or(|(j, _)| k < *j) {
            *best = Some((k, verdict));
        }
        self.limit.fetch_min(k, Ordering::AcqRel);
    }

    /// Records an error; no chunk is taken after it.
    fn fail(&self, e: Error) {
        self.error.lock().expect("stream error").get_or_insert(e);
        self.failed.store(true, Ordering::Release);
        self.limit.store(0, Ordering::Release);
    }
}

impl Kernels {
    /// Runs `k_shading` on `count` cases made by `fill` and judges them with `judge`, a chunk
    /// at a time, returning the verdict `judge` gives for the lowest chunk it gives one for
    /// (`None`: it gave none).
    ///
    /// `fill(first, cases)` writes cases `first .. first + cases.len()`; `judge(first, cases,
    /// results)` sees them with their results, read where they lie in the mapped buffer. One
    /// worker thread a core each takes the next chunk, fills it, submits it and judges its
    /// previous one while the device runs it, so `fill` and `judge` are called from several
    /// threads at once, and need start no threads of their own. The buffers are pooled, so after the
    /// first call nothing is allocated. On a device with mappable storage buffers (software
    /// adapters) the cases are copied straight into the kernel's input and the results read
    /// from its output: no staging copies. Once a chunk has a verdict no later chunk is taken,
    /// and every earlier one is still judged, so the verdict is the same however the chunks
    /// fall to the threads.
    pub fn stream_shading<T: Send>(
        &self,
        count: usize,
        diffuse: &Ramp,
        specular: &Ramp,
        fill: impl Fn(usize, &mut [ShadingCase]) + Sync,
        judge: impl Fn(usize, &[ShadingCase], &[ShadingResult]) -> Option<T> + Sync,
    ) -> Result<Option<T>> {
        self.stream(count, diffuse, specular, Source::Upload(&fill), judge)
    }

    /// [`Kernels::stream_shading`] of the cases `0 .. count` of the stream `key`, which the
    /// GPU makes itself (`k_shading_counter`): nothing is uploaded but each chunk's first
    /// index. `judge(first, results)` sees a chunk's results where they lie, those of cases
    /// `first .. first + results.len()`, and makes the cases itself
    /// ([`crate::harness::shading::ShadingJudge::first_failure_counter`] does, in registers);
    /// its verdict for the lowest chunk it gives one for is returned.
    pub fn stream_counter<T: Send>(
        &self,
        key: Key,
        count: usize,
        diffuse: &Ramp,
        specular: &Ramp,
        judge: impl Fn(usize, &[ShadingResult]) -> Option<T> + Sync,
    ) -> Result<Option<T>> {
        assert!(count <= 1 << 32, "a stream has 2^32 cases");
        // A counter stream's judge is handed no cases: it makes its own.
        let judge =
            |first: usize, _: &[ShadingCase], results: &[ShadingResult]| judge(first, results);
        self.stream(count, diffuse, specular, Source::Counter(key), judge)
    }

    fn stream<T: Send>(
        &self,
        count: usize,
        diffuse: &Ramp,
        specular: &Ramp,
        source: Source<'_>,
        judge: impl Fn(usize, &[ShadingCase], &[ShadingResult]) -> Option<T> + Sync,
    ) -> Result<Option<T>> {
        self.gpu.check_alive()?;
        if count == 0 {
            return Ok(None);
        }
        let d = ramp_texture(&self.gpu, diffuse);
        let s = ramp_texture(&self.gpu, specular);
        let ramps = ramp_bind_group(&self.gpu.device, &self.ramp_layout, &d, &s, &self.sampler);
        let capacity = STREAM_CHUNK
            .min(max_batch(&self.gpu, size_of::<ShadingCase>()))
            .max(1);
        // A small run is cut finer, so that every core has chunks to overlap.
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let chunk = count
            .div_ceil(cores * SLOTS_PER_WORKER)
            .clamp(MIN_CHUNK, capacity.max(MIN_CHUNK))
            .min(capacity);
        let chunks = count.div_ceil(chunk);
        let workers = cores.min(chunks.div_ceil(SLOTS_PER_WORKER)).max(1);
        let sentinel = self.sentinel((chunk * size_of::<ShadingResult>()) as u64)?;
        let progress = Progress {
            next: AtomicUsize::new(0),
            limit: AtomicUsize::new(usize::MAX),
            verdict: Mutex::new(None),
            error: Mutex::new(None),
            failed: AtomicBool::new(false),
        };
        let worker = Worker {
            kernels: self,
            ramps: &ramps,
            sentinel: &sentinel,
            capacity,
            chunk,
            count,
            chunks,
            source,
            judge: &judge,
            progress: &progress,
        };
        std::thread::scope(|scope| {
            for _ in 1..workers {
                scope.spawn(|| worker.run());
            }
            worker.run();
        });
        if let Some(e) = progress.error.into_inner().expect("stream error") {
            return Err(e);
        }
        Ok(progress
            .verdict
            .into_inner()
            .expect("stream verdict")
            .map(|(_, v)| v))
    }

    /// A pooled slot of `capacity` cases, or a new one.
    fn take_slot(&self, capacity: usize) -> StreamSlot {
        let pooled = self.slots.lock().expect("stream slots").pop();
        match pooled {
            Some(slot) if slot.capacity == capacity => slot,
            _ => self.new_slot(capacity),
        }
    }

    /// The buffers of one in-flight chunk of up to `capacity` cases.
    fn new_slot(&self, capacity: usize) -> StreamSlot {
        use wgpu::BufferUsages as U;
        let direct = self.gpu.has(wgpu::Features::MAPPABLE_PRIMARY_BUFFERS);
        let buffer = |label: &str, cases: bool, usage: U| {
            let record = if cases {
                size_of::<ShadingCase>()
            } else {
                size_of::<ShadingResult>()
            };
            self.gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: (capacity * record) as u64,
                usage,
                mapped_at_creation: false,
            })
        };
        let (cases, results, staging, readback) = if direct {
            (
                buffer("stream cases", true, U::STORAGE | U::MAP_WRITE),
                buffer(
                    "stream results",
                    false,
                    U::STORAGE | U::COPY_DST | U::MAP_READ,
                ),
                None,
                None,
            )
        } else {
            (
                buffer("stream cases", true, U::STORAGE | U::COPY_DST),
                buffer(
                    "stream results",
                    false,
                    U::STORAGE | U::COPY_DST | U::COPY_SRC,
                ),
                Some(buffer("stream staging", true, U::MAP_WRITE | U::COPY_SRC)),
                Some(buffer("stream readback", false, U::MAP_READ | U::COPY_DST)),
            )
        };
        StreamSlot {
            batch: self.gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("stream batch"),
                size: size_of::<CounterBatch>() as u64,
                usage: U::UNIFORM | U::COPY_DST,
                mapped_at_creation: false,
            }),
            cases,
            results,
            staging,
            readback,
            host: Vec::with_capacity(capacity),
            last: None,
            capacity,
            len: 0,
        }
    }
}

/// One worker thread's share of [`Kernels::stream_shading`].
struct Worker<'a, J, T> {
    kernels: &'a Kernels,
    ramps: &'a wgpu::BindGroup,
    sentinel: &'a wgpu::Buffer,
    /// Cases a slot holds.
    capacity: usize,
    /// Cases a chunk holds (at most `capacity`).
    chunk: usize,
    count: usize,
    chunks: usize,
    source: Source<'a>,
    judge: &'a J,
    progress: &'a Progress<T>,
}

impl<J, T> Worker<'_, J, T>
where
    J: Fn(usize, &[ShadingCase], &[ShadingResult]) -> Option<T> + Sync,
{
    /// Takes chunks until none is left, keeping [`SLOTS_PER_WORKER`] in flight. The slots go
    /// back to the pool unless an error left one with a mapping pending.
    fn run(&self) {
        let mut free: Vec<StreamSlot> = (0..SLOTS_PER_WORKER)
            .map(|_| self.kernels.take_slot(self.capacity))
            .collect();
        let mut inflight = VecDeque::new();
        loop {
            while !free.is_empty() {
                let Some(k) = self.progress.take(self.chunks) else {
                    break;
                };
                let mut slot = free.pop().expect("a free slot");
                match self.submit(k, &mut slot) {
                    Ok(()) => inflight.push_back((k, slot)),
                    Err(e) => return self.progress.fail(e),
                }
            }
            let Some((k, slot)) = inflight.pop_front() else {
                break;
            };
            // A chunk after the lowest with a verdict cannot change the verdict.
            if k >= self.progress.limit.load(Ordering::Acquire) {
                free.push(slot);
                continue;
            }
            match self.judge(k, &slot) {
                Ok(Some(verdict)) => self.progress.found(k, verdict),
                Ok(None) => {}
                Err(e) => return self.progress.fail(e),
            }
            free.push(slot);
        }
        if !self.progress.failed.load(Ordering::Acquire) {
            self.kernels
                .slots
                .lock()
                .expect("stream slots")
                .extend(free);
        }
    }

    /// Fills chunk `k` into `slot` (or, for a counter stream, writes its first index) and
    /// submits its kernel run.
    fn submit(&self, k: usize, slot: &mut StreamSlot) -> Result<()> {
        let gpu = &self.kernels.gpu;
        let first = k * self.chunk;
        let len = self.chunk.min(self.count - first);
        let case_bytes = (len * size_of::<ShadingCase>()) as u64;
        let result_bytes = (len * size_of::<ShadingResult>()) as u64;
        slot.len = len;
        let device = &gpu.device;
        let (pipeline, group) = match self.source {
            Source::Upload(fill) => {
                slot.host.resize(len, bytemuck::Zeroable::zeroed());
                // With mappable storage the kernel's input itself is written, else a staging
                // buffer that is copied into it; a block at a time, each copied while it is in
                // the cache.
                let upload = slot.staging.as_ref().unwrap_or(&slot.cases);
                map_after(gpu, upload, wgpu::MapMode::Write, case_bytes, &slot.last)?;
                let mut mapped = upload.get_mapped_range_mut(..case_bytes).map_err(mapping)?;
                for (b, block) in slot.host.chunks_mut(FILL_BLOCK).enumerate() {
                    let at = b * FILL_BLOCK;
                    fill(first + at, block);
                    let bytes = at * size_of::<ShadingCase>()
                        ..(at + block.len()) * size_of::<ShadingCase>();
                    mapped
                        .slice(bytes)
                        .copy_from_slice(bytemuck::cast_slice(block));
                }
                drop(mapped);
                upload.unmap();
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: None,
                    layout: &self.kernels.shading_layout,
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
                (&self.kernels.shading, group)
            }
            Source::Counter(key) => {
                let batch = CounterBatch {
                    key,
                    first: first as u32,
                    count: len as u32,
                };
                gpu.queue
                    .write_buffer(&slot.batch, 0, bytemuck::bytes_of(&batch));
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: None,
                    layout: &self.kernels.counter_layout,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 5,
                            resource: slot.batch.as_entire_binding(),
                        },
                        wgpu::BindGroupEntry {
                            binding: 2,
                            resource: sized(&slot.results, result_bytes),
                        },
                    ],
                });
                (&self.kernels.shading_counter, group)
            }
        };
        let mut encoder = device.create_command_encoder(&Default::default());
        if let (Some(staging), Source::Upload(_)) = (&slot.staging, self.source) {
            encoder.copy_buffer_to_buffer(staging, 0, &slot.cases, 0, case_bytes);
        }
        // Every result starts as the sentinel, so one the kernel never writes cannot pass.
        encoder.copy_buffer_to_buffer(self.sentinel, 0, &slot.results, 0, result_bytes);
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &group, &[]);
            pass.set_bind_group(1, self.ramps, &[]);
            let (x, y) = workgroups(device, len);
            pass.dispatch_workgroups(x, y, 1);
        }
        if let Some(readback) = &slot.readback {
            encoder.copy_buffer_to_buffer(&slot.results, 0, readback, 0, result_bytes);
        }
        slot.last = Some(gpu.submit([encoder.finish()]));
        Ok(())
    }

    /// Waits for chunk `k`'s run and judges its results where they lie.
    fn judge(&self, k: usize, slot: &StreamSlot) -> Result<Option<T>> {
        let gpu = &self.kernels.gpu;
        let result_bytes = (slot.len * size_of::<ShadingResult>()) as u64;
        let results = slot.readback.as_ref().unwrap_or(&slot.results);
        map_after(gpu, results, wgpu::MapMode::Read, result_bytes, &slot.last)?;
        let verdict = {
            let r = results.get_mapped_range(..result_bytes).map_err(mapping)?;
            let first = k * self.chunk;
            let aligned;
            let r: &[ShadingResult] = match bytemuck::try_cast_slice(&r) {
                Ok(r) => r,
                Err(_) => {
                    aligned = bytemuck::pod_collect_to_vec(&r);
                    &aligned
                }
            };
            match self.source {
                Source::Upload(_) => (self.judge)(first, &slot.host, r),
                Source::Counter(_) => (self.judge)(first, &[], r),
            }
        };
        results.unmap();
        Ok(verdict)
    }
}

fn mapping(e: impl std::fmt::Display) -> Error {
    Error::Gpu(format!("buffer mapping failed: {e}"))
}
