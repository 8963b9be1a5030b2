//! The GPU side: adapter and device, shader composition, pipelines, buffers and readback.

pub mod maps;
pub mod parts;
pub mod program;
pub mod readback;
pub mod render;
pub mod resources;
pub mod shaders;

use std::sync::{Arc, Mutex};
use std::time::Duration;

use crate::error::{Error, Result};

/// How long a readback may take by default before it is reported as an error instead of
/// hanging: far above the slowest frame seen on a software adapter (about a second for
/// 1024 × 768). [`Gpu::set_readback_timeout`] changes it.
pub const READBACK_TIMEOUT: Duration = Duration::from_secs(60);

/// Which wgpu backend to use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum BackendChoice {
    /// wgpu's choice among the backends built in (Vulkan first, then GL).
    #[default]
    Auto,
    /// Vulkan (lavapipe where there is no hardware GPU).
    Vulkan,
    /// OpenGL ES through EGL (llvmpipe where there is no hardware GPU).
    Gl,
}

impl BackendChoice {
    /// The wgpu backend set this choice stands for.
    pub fn backends(self) -> wgpu::Backends {
        match self {
            BackendChoice::Auto => wgpu::Backends::VULKAN | wgpu::Backends::GL,
            BackendChoice::Vulkan => wgpu::Backends::VULKAN,
            BackendChoice::Gl => wgpu::Backends::GL,
        }
    }
}

/// A device and queue on one adapter, with the errors wgpu reported outside an error scope.
#[derive(Clone, Debug)]
pub struct Gpu {
    /// The adapter.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// The adapter's name, backend and driver.
    pub info: wgpu::AdapterInfo,
    errors: Arc<Mutex<Vec<String>>>,
    lost: Arc<Mutex<Option<String>>>,
    readback_timeout: Duration,
    /// Whether a readback has run past `readback_timeout`.
    slow: Arc<std::sync::atomic::AtomicBool>,
    /// Since when the GPU has had work submitted that no readback has seen finish.
    busy_since: Arc<Mutex<Option<std::time::Instant>>>,
}

fn instance(backends: wgpu::Backends) -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = backends;
    wgpu::Instance::new(desc)
}

/// Every adapter of the given backends on this machine, hardware and software alike, in the
/// order wgpu lists them. The GPU tests run once on each.
pub fn adapters(choice: BackendChoice) -> Vec<wgpu::Adapter> {
    pollster::block_on(instance(choice.backends()).enumerate_adapters(choice.backends()))
}

impl Gpu {
    /// A device on wgpu's preferred adapter of the chosen backend. `Auto` tries Vulkan first
    /// and opens GL only when Vulkan has no adapter (EGL's probing is slow and noisy).
    pub fn new(choice: BackendChoice) -> Result<Gpu> {
        let tries: &[BackendChoice] = match choice {
            BackendChoice::Auto => &[BackendChoice::Vulkan, BackendChoice::Gl],
            BackendChoice::Vulkan => &[BackendChoice::Vulkan],
            BackendChoice::Gl => &[BackendChoice::Gl],
        };
        let options = wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        };
        for backend in tries {
            let instance = instance(backend.backends());
            if let Ok(adapter) = pollster::block_on(instance.request_adapter(&options)) {
                return Gpu::from_adapter(adapter);
            }
        }
        Err(Error::NoAdapter {
            detail: match choice {
                BackendChoice::Auto => String::new(),
                BackendChoice::Vulkan => " for Vulkan".into(),
                BackendChoice::Gl => " for GL".into(),
            },
        })
    }

    /// A device on the given adapter, with the adapter's own limits and the optional features
    /// the harness uses where they are offered.
    pub fn from_adapter(adapter: wgpu::Adapter) -> Result<Gpu> {
        let info = adapter.get_info();
        // A stencil beside 32-bit float depth: the inflated outline draws where the surface
        // left the stencil at 0.
        let mut wanted =
            wgpu::Features::VERTEX_WRITABLE_STORAGE | wgpu::Features::DEPTH32FLOAT_STENCIL8;
        if info.device_type == wgpu::DeviceType::Cpu {
            // A software adapter's buffers are host memory: mapping the storage buffers
            // themselves saves the harness a staging copy each way (wgpu warns against this
            // on discrete GPUs, where mapped storage is slow).
            wanted |= wgpu::Features::MAPPABLE_PRIMARY_BUFFERS;
        }
        let desc = wgpu::DeviceDescriptor {
            label: Some("artrender"),
            required_features: adapter.features() & wanted,
            required_limits: adapter.limits(),
            ..Default::default()
        };
        let (device, queue) =
            pollster::block_on(adapter.request_device(&desc)).map_err(|e| Error::Device {
                adapter: describe(&info),
                reason: e.to_string(),
            })?;
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut list) = sink.lock() {
                list.push(e.to_string());
            }
        }));
        let lost = Arc::new(Mutex::new(None));
        let flag = lost.clone();
        device.set_device_lost_callback(move |reason, message| {
            if let Ok(mut l) = flag.lock() {
                let detail = if message.is_empty() {
                    String::new()
                } else {
                    format!(": {message}")
                };
                *l = Some(format!("the GPU device was lost ({reason:?}){detail}"));
            }
        });
        Ok(Gpu {
            adapter,
            device,
            queue,
            info,
            errors,
            lost,
            readback_timeout: READBACK_TIMEOUT,
            slow: Arc::default(),
            busy_since: Arc::default(),
        })
    }

    /// How long a readback may wait for the GPU before it is an error.
    pub fn readback_timeout(&self) -> Duration {
        self.readback_timeout
    }

    /// Sets how long a readback may wait (default [`READBACK_TIMEOUT`]).
    pub fn set_readback_timeout(&mut self, timeout: Duration) {
        self.readback_timeout = timeout;
    }

    /// The error of a readback that waited longer than [`Gpu::readback_timeout`] (a lost
    /// device is said as such); remembered, so that [`Gpu::timed_out`] tells the caller that
    /// the GPU is still busy with that work.
    pub fn timeout_error(&self) -> Error {
        if let Err(lost) = self.check_alive() {
            return lost;
        }
        self.slow.store(true, std::sync::atomic::Ordering::Relaxed);
        self.too_slow()
    }

    fn too_slow(&self) -> Error {
        Error::TooSlow(format!(
            "the GPU took longer than {} s for one step of work; does a loop in a shader run too long?",
            self.readback_timeout.as_secs_f64()
        ))
    }

    /// Submits work to the queue, noting that the GPU is busy from now until a readback sees
    /// it finish ([`Gpu::busy_for`]).
    pub fn submit(
        &self,
        commands: impl IntoIterator<Item = wgpu::CommandBuffer>,
    ) -> wgpu::SubmissionIndex {
        if let Ok(mut since) = self.busy_since.lock() {
            since.get_or_insert_with(std::time::Instant::now);
        }
        self.queue.submit(commands)
    }

    /// Notes that a readback saw every submitted piece of work before it finish.
    pub fn finished(&self) {
        if let Ok(mut since) = self.busy_since.lock() {
            *since = None;
        }
    }

    /// How long the GPU has had work that no readback has seen finish: a watchdog's measure
    /// where a driver runs the work inside the call that waits for it (llvmpipe's GL), so no
    /// wait can time out on its own.
    pub fn busy_for(&self) -> Option<Duration> {
        self.busy_since.lock().ok()?.map(|t| t.elapsed())
    }

    /// Whether a readback has waited longer than [`Gpu::readback_timeout`]: the GPU may still
    /// be running that work, and nothing more should be given to it.
    pub fn timed_out(&self) -> bool {
        self.slow.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// One line naming the adapter, its backend and driver.
    pub fn describe(&self) -> String {
        describe(&self.info)
    }

    /// Whether the device has the feature.
    pub fn has(&self, feature: wgpu::Features) -> bool {
        self.device.features().contains(feature)
    }

    /// The depth format of every render pass: 32-bit float depth, with an 8-bit stencil where
    /// the device offers the pair (`DEPTH32FLOAT_STENCIL8`; the inflated outline needs it).
    pub fn depth_format(&self) -> wgpu::TextureFormat {
        if self.has(wgpu::Features::DEPTH32FLOAT_STENCIL8) {
            wgpu::TextureFormat::Depth32FloatStencil8
        } else {
            wgpu::TextureFormat::Depth32Float
        }
    }

    /// Whether render passes have a stencil ([`Gpu::depth_format`]).
    pub fn has_stencil(&self) -> bool {
        self.depth_format().has_stencil_aspect()
    }

    /// An error if the device has been lost (driver reset, out of memory, destroyed). Checked
    /// before GPU work starts, since wgpu's buffer helpers panic on a lost device.
    /// Work that ran past the time limit counts too: the GPU may still be running it, so no
    /// more is given to it (each wait would only run out again).
    pub fn check_alive(&self) -> Result<()> {
        match self
            .lost
            .lock()
            .map_err(|_| Error::Gpu("device state poisoned".into()))?
            .as_ref()
        {
            Some(why) => Err(Error::Gpu(why.clone())),
            None if self.timed_out() => Err(self.too_slow()),
            None => Ok(()),
        }
    }

    /// The first error wgpu reported outside an error scope since the last check, if any.
    pub fn take_error(&self) -> Result<()> {
        let mut list = self
            .errors
            .lock()
            .map_err(|_| Error::Gpu("error log poisoned".into()))?;
        let first = list.drain(..).next();
        match first {
            Some(first) => Err(Error::Gpu(first)),
            None => Ok(()),
        }
    }
}

/// "name (backend, driver info)", the form printed with `-v` and in every failure record.
pub fn describe(info: &wgpu::AdapterInfo) -> String {
    let driver = [info.driver.as_str(), info.driver_info.as_str()]
        .iter()
        .filter(|s| !s.is_empty())
        .copied()
        .collect::<Vec<_>>()
        .join(" ");
    format!(
        "{} ({:?}, {:?}, {})",
        info.name, info.backend, info.device_type, driver
    )
}

/// A short label for an adapter, safe in file and test names: "vulkan-llvmpipe".
pub fn slug(info: &wgpu::AdapterInfo) -> String {
    let name: String = info
        .name
        .chars()
        .take_while(|c| *c != '(')
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    format!("{:?}-{}", info.backend, name.trim_matches('-')).to_lowercase()
}
