//! The GPU context: instance, adapter, device and queue, headless or for a window.
//!
//! The adapter honours `WGPU_BACKEND` (vulkan, gl, metal, dx12; a comma list works too) and
//! `WGPU_ADAPTER_NAME`. Everything here runs on software rasterisers (Mesa lavapipe for
//! Vulkan, llvmpipe for GL), so only limits that the GL backend also offers are requested.
//!
//! wgpu validation errors are bugs: every error the device reports is collected, and
//! [`Gpu::check_errors`] turns them into a [`GpuError::Validation`].

pub mod floor;
pub mod formats;
pub mod readback;
pub mod util;

use std::sync::{Arc, Mutex};

/// How an out-of-memory error is marked among the collected errors.
const OUT_OF_MEMORY: &str = "out of memory: ";

/// Errors from creating or using the GPU.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error(
        "no GPU adapter found{backend}. Install a Vulkan driver (Debian/Ubuntu: `apt-get install mesa-vulkan-drivers`) \
         or Mesa's OpenGL (llvmpipe), or set WGPU_BACKEND=vulkan|gl"
    )]
    NoAdapter { backend: String },
    #[error("could not create the GPU device on '{adapter}': {message}")]
    Device { adapter: String, message: String },
    #[error("the GPU is out of memory: {0}")]
    OutOfMemory(String),
    #[error("wgpu validation error (a bug in seafrost): {0}")]
    Validation(String),
    #[error("GPU device lost: {0}")]
    Lost(String),
    #[error("GPU readback failed: {0}")]
    Readback(String),
}

/// What the renderer knows about the adapter it got.
#[derive(Clone, Debug, serde::Serialize)]
pub struct AdapterSummary {
    pub name: String,
    pub backend: String,
    pub device_type: String,
    pub driver: String,
    pub driver_info: String,
    /// Timestamp queries inside passes are available, so per-pass GPU times can be measured.
    pub timestamps: bool,
}

/// The device and everything needed to use it.
pub struct Gpu {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    pub features: wgpu::Features,
    pub limits: wgpu::Limits,
    errors: Arc<Mutex<Vec<String>>>,
    /// Why the device was lost, once it has been (a driver reset, a removed GPU, `destroy`).
    lost: Arc<Mutex<Option<String>>>,
}

impl Gpu {
    /// A headless device (no surface), for offline rendering, benchmarks and tests.
    pub fn headless() -> Result<Gpu, GpuError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        Self::with_instance(instance, None)
    }

    /// A device that can present to `surface` (created from `instance`).
    pub fn with_instance(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Gpu, GpuError> {
        let backend = std::env::var("WGPU_BACKEND")
            .map(|b| format!(" for WGPU_BACKEND={b}"))
            .unwrap_or_default();
        let adapter = pollster::block_on(wgpu::util::initialize_adapter_from_env_or_default(
            &instance, surface,
        ))
        .map_err(|_| GpuError::NoAdapter { backend })?;
        let info = adapter.get_info();
        let wanted = wgpu::Features::TIMESTAMP_QUERY
            | wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS
            | wgpu::Features::TIMESTAMP_QUERY_INSIDE_PASSES
            | wgpu::Features::FLOAT32_FILTERABLE;
        let features = adapter.features() & wanted;
        // WebGPU's default limits, with larger textures, never more than the adapter offers
        // (the GL backend on llvmpipe is the weakest adapter we run on).
        let supported = adapter.limits();
        let mut wanted = wgpu::Limits::default();
        wanted.max_texture_dimension_2d = 16384;
        wanted.max_texture_dimension_1d = 16384;
        let limits = wanted.or_worse_values_from(&supported);
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("seafrost"),
            required_features: features,
            required_limits: limits.clone(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| GpuError::Device {
            adapter: info.name.clone(),
            message: e.to_string(),
        })?;
        let errors: Arc<Mutex<Vec<String>>> = Arc::default();
        let sink = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            log::error!("wgpu: {e}");
            // Out of memory is a runtime condition, not a bug: keep it apart.
            let text = match &e {
                wgpu::Error::OutOfMemory { .. } => format!("{OUT_OF_MEMORY}{e}"),
                _ => e.to_string(),
            };
            if let Ok(mut v) = sink.lock() {
                v.push(text);
            }
        }));
        // A lost device stays lost: every later call on it fails or does nothing, so the
        // reason is kept apart from the errors (which are taken and cleared) and checked first.
        let lost: Arc<Mutex<Option<String>>> = Arc::default();
        let lost_sink = lost.clone();
        device.set_device_lost_callback(move |reason, msg| {
            let why = match (reason, msg.trim()) {
                (wgpu::DeviceLostReason::Destroyed, "") => "the device was destroyed".to_string(),
                (wgpu::DeviceLostReason::Destroyed, m) => format!("the device was destroyed: {m}"),
                (_, "") => "the driver gave no reason".to_string(),
                (_, m) => m.to_string(),
            };
            log::error!("wgpu: device lost: {why}");
            if let Ok(mut l) = lost_sink.lock() {
                l.get_or_insert(why);
            }
        });
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
            info,
            features,
            limits,
            errors,
            lost,
        })
    }

    /// Anisotropy for texture samplers: 8 on hardware, 1 on CPU rasterisers, where lavapipe's
    /// anisotropic filtering costs 10–20× a trilinear fetch at grazing angles (measured: the
    /// water pass went from 10.6 s to 0.57 s per frame at 160×90).
    pub fn anisotropy(&self) -> u16 {
        if self.info.device_type == wgpu::DeviceType::Cpu {
            1
        } else {
            8
        }
    }

    /// True when per-pass GPU timing is possible.
    pub fn has_timestamps(&self) -> bool {
        self.features.contains(
            wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS,
        )
    }

    pub fn summary(&self) -> AdapterSummary {
        AdapterSummary {
            name: self.info.name.clone(),
            backend: format!("{:?}", self.info.backend).to_lowercase(),
            device_type: format!("{:?}", self.info.device_type),
            driver: self.info.driver.clone(),
            driver_info: self.info.driver_info.clone(),
            timestamps: self.has_timestamps(),
        }
    }

    /// Return and clear the validation errors reported so far.
    pub fn take_errors(&self) -> Vec<String> {
        self.errors
            .lock()
            .map(|mut v| std::mem::take(&mut *v))
            .unwrap_or_default()
    }

    /// Why the device was lost, if it was. A lost device does not come back: render with a new
    /// [`Gpu`] (the viewer does), or stop (`render` and `bench` exit 1).
    pub fn lost(&self) -> Option<String> {
        // wgpu reports a loss from its maintenance, not at once: a non-blocking poll runs it.
        let _ = self.device.poll(wgpu::PollType::Poll);
        self.lost.lock().ok().and_then(|l| l.clone())
    }

    /// `Err(GpuError::Lost)` once the device is lost, `Ok` before.
    pub fn check_lost(&self) -> Result<(), GpuError> {
        match self.lost() {
            Some(why) => Err(GpuError::Lost(why)),
            None => Ok(()),
        }
    }

    /// Wait for the device, then fail if it reported any error. A lost device is reported as
    /// [`GpuError::Lost`] whatever else failed after it (every call on a lost device fails).
    pub fn check_errors(&self) -> Result<(), GpuError> {
        let _ = self.device.poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: None,
        });
        let errs = self.take_errors();
        self.check_lost()?;
        if errs.is_empty() {
            Ok(())
        } else if let Some(oom) = errs.iter().find_map(|e| e.strip_prefix(OUT_OF_MEMORY)) {
            Err(GpuError::OutOfMemory(oom.to_string()))
        } else {
            Err(GpuError::Validation(errs.join("\n")))
        }
    }

    /// Block until all submitted work is done.
    pub fn wait(&self) {
        let _ = self.device.poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: None,
        });
    }

    /// Compile a top-level WGSL shader: [`crate::shaders::compose_module`] resolves its
    /// `#import`s and validates it, and wgpu gets the composed naga module.
    ///
    /// A shader that does not compose (a bug in our WGSL) is reported like a wgpu validation
    /// error, without a panic: the message joins [`Gpu::take_errors`], and the module returned
    /// is wgpu's for the raw source (which wgpu rejects too when it has `#import`s).
    pub fn shader(&self, label: &str, source: &str) -> wgpu::ShaderModule {
        let source = match crate::shaders::compose_module(label, source) {
            Ok(module) => wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(module)),
            Err(e) => {
                log::error!("{e}");
                if let Ok(mut errs) = self.errors.lock() {
                    errs.push(e.to_string());
                }
                wgpu::ShaderSource::Wgsl(source.into())
            }
        };
        self.device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source,
            })
    }
}
