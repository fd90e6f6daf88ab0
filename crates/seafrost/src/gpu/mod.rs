//! The GPU context: instance, adapter, device and queue — seafrost's own (headless or for a
//! window), or the caller's.
//!
//! * [`Gpu::headless`] and [`Gpu::with_instance`] make their own adapter and device. The
//!   adapter honours `WGPU_BACKEND` (vulkan, gl, metal, dx12; a comma list works too) and
//!   `WGPU_ADAPTER_NAME`. Everything here runs on software rasterisers (Mesa lavapipe for
//!   Vulkan, llvmpipe for GL), so only limits that the GL backend also offers are requested.
//! * [`Gpu::from_parts`] wraps a device the caller made, after checking that it has what
//!   seafrost needs ([`requirements`]).
//!
//! wgpu validation errors are bugs, and they come back from seafrost as errors:
//! [`Gpu::check_errors`] turns them into a [`GpuError::Validation`] (or
//! [`GpuError::OutOfMemory`]), and a lost device into [`GpuError::Lost`]. How they are caught
//! depends on who made the device:
//!
//! | device made by | seafrost's errors | a lost device |
//! |---|---|---|
//! | `headless`, `with_instance` | seafrost's uncaptured-error callback collects every error | seafrost's device-lost callback |
//! | the caller (`from_parts`) | error scopes that seafrost pushes around its own calls (creating passes and the renderer, recording, rendering, reading back) collect them; the device's callbacks stay the caller's, and see none of seafrost's errors | the caller's callback, which forwards it with [`Gpu::loss_handler`] |
//!
//! With a caller's device, commands that seafrost records into the caller's own
//! `CommandEncoder` are validated when the caller finishes or submits it, so an error there
//! would reach the caller's error scopes or handler; the passes check every texture they are
//! given first ([`formats::TextureError`]) so that accepted textures make none.

pub mod floor;
pub mod formats;
pub mod readback;
pub mod requirements;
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
    /// A device given to [`Gpu::from_parts`] lacks limits or capabilities seafrost needs;
    /// `missing` names each (see [`requirements`]).
    #[error("the device on '{adapter}' lacks what seafrost needs: {}", missing.join("; "))]
    Unsupported {
        adapter: String,
        missing: Vec<String>,
    },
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

/// Who reports the device's errors and its loss (see the module's table).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Reporting {
    /// seafrost's device: its uncaptured-error and device-lost callbacks.
    Callbacks,
    /// The caller's device: error scopes around seafrost's calls; the callbacks are the caller's.
    Scopes,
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
    reporting: Reporting,
}

/// Collects one wgpu error; out of memory is a runtime condition, not a bug, so it is marked.
fn push_error(sink: &Mutex<Vec<String>>, e: &wgpu::Error) {
    let text = match e {
        wgpu::Error::OutOfMemory { .. } => format!("{OUT_OF_MEMORY}{e}"),
        _ => e.to_string(),
    };
    if let Ok(mut v) = sink.lock() {
        v.push(text);
    }
}

/// Records why the device was lost (the first reason is kept).
fn note_loss(lost: &Mutex<Option<String>>, reason: wgpu::DeviceLostReason, msg: &str) {
    let why = match (reason, msg.trim()) {
        (wgpu::DeviceLostReason::Destroyed, "") => "the device was destroyed".to_string(),
        (wgpu::DeviceLostReason::Destroyed, m) => format!("the device was destroyed: {m}"),
        (_, "") => "the driver gave no reason".to_string(),
        (_, m) => m.to_string(),
    };
    log::error!("wgpu: device lost: {why}");
    if let Ok(mut l) = lost.lock() {
        l.get_or_insert(why);
    }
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
        let features = adapter.features() & requirements::OPTIONAL_FEATURES;
        // WebGPU's default limits, with larger textures, never more than the adapter offers
        // (the GL backend on llvmpipe is the weakest adapter we run on).
        let supported = adapter.limits();
        let wanted = wgpu::Limits {
            max_texture_dimension_2d: 16384,
            max_texture_dimension_1d: 16384,
            ..wgpu::Limits::default()
        };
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
            push_error(&sink, &e);
        }));
        // A lost device stays lost: every later call on it fails or does nothing, so the
        // reason is kept apart from the errors (which are taken and cleared) and checked first.
        let lost: Arc<Mutex<Option<String>>> = Arc::default();
        let lost_sink = lost.clone();
        device.set_device_lost_callback(move |reason, msg| note_loss(&lost_sink, reason, &msg));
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
            reporting: Reporting::Callbacks,
        })
    }

    /// Wrap a device that the caller made (from its own instance and adapter), for every pass
    /// and the [`Renderer`](crate::render::Renderer).
    ///
    /// It checks the device against [`requirements::missing`] — the limits of
    /// [`requirements::limits`] and the adapter's downlevel capabilities of
    /// [`requirements::DOWNLEVEL`] — and returns [`GpuError::Unsupported`] naming each that
    /// is missing. No feature is required; timestamp queries, when the device has them, give
    /// per-pass GPU times, and `FLOAT32_FILTERABLE` lets the passes that filter their input
    /// take `Rgba32Float` too.
    ///
    /// seafrost installs no callback on the device: the uncaptured-error and device-lost
    /// callbacks stay the caller's. seafrost's own calls run inside error scopes, whose
    /// errors [`Gpu::check_errors`] (and the renderer) report; a loss that the caller's
    /// callback sees reaches seafrost through [`Gpu::loss_handler`]. See the module's table.
    pub fn from_parts(
        instance: wgpu::Instance,
        adapter: wgpu::Adapter,
        device: wgpu::Device,
        queue: wgpu::Queue,
    ) -> Result<Gpu, GpuError> {
        let info = adapter.get_info();
        let missing = requirements::missing(&adapter, &device);
        if !missing.is_empty() {
            return Err(GpuError::Unsupported {
                adapter: info.name.clone(),
                missing,
            });
        }
        let features = device.features() & requirements::OPTIONAL_FEATURES;
        let limits = device.limits();
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
            info,
            features,
            limits,
            errors: Arc::default(),
            lost: Arc::default(),
            reporting: Reporting::Scopes,
        })
    }

    /// True for a device given to [`Gpu::from_parts`] (its callbacks are the caller's).
    pub fn is_callers_device(&self) -> bool {
        self.reporting == Reporting::Scopes
    }

    /// For a caller's device ([`Gpu::from_parts`]): a function to call from the caller's own
    /// device-lost callback, so that seafrost knows the device is lost ([`Gpu::lost`],
    /// [`GpuError::Lost`] from every later call) — wgpu reports a loss to that one callback
    /// only, and seafrost does not replace it. (A device made by seafrost has its own.)
    ///
    /// ```no_run
    /// # fn demo(gpu: &seafrost::gpu::Gpu) {
    /// let tell_seafrost = gpu.loss_handler();
    /// gpu.device.set_device_lost_callback(move |reason, message| {
    ///     eprintln!("my program: the GPU device is lost: {message}");
    ///     tell_seafrost(reason, message);
    /// });
    /// # }
    /// ```
    pub fn loss_handler(&self) -> impl Fn(wgpu::DeviceLostReason, String) + Send + Sync + 'static {
        let lost = self.lost.clone();
        move |reason, msg| note_loss(&lost, reason, &msg)
    }

    /// Run `f`, which makes or uses GPU objects on this device, inside error scopes when the
    /// device is the caller's, keeping what they catch for [`Gpu::check_errors`]; on
    /// seafrost's own device the uncaptured-error callback collects them already, and `f`
    /// just runs. Scopes are per thread: `f` must not move the work to another thread.
    pub(crate) fn scoped<T>(&self, f: impl FnOnce() -> T) -> T {
        if self.reporting == Reporting::Callbacks {
            return f();
        }
        let scopes = [
            wgpu::ErrorFilter::Internal,
            wgpu::ErrorFilter::OutOfMemory,
            wgpu::ErrorFilter::Validation,
        ]
        .map(|filter| self.device.push_error_scope(filter));
        let out = f();
        for scope in scopes.into_iter().rev() {
            if let Some(e) = pollster::block_on(scope.pop()) {
                log::error!("wgpu: {e}");
                push_error(&self.errors, &e);
            }
        }
        out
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
    /// [`Gpu`] (the viewer does), or stop (`render` and `bench` exit 1). For a caller's device,
    /// seafrost knows of a loss only through [`Gpu::loss_handler`].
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
    ///
    /// On a caller's device ([`Gpu::from_parts`]) "any error" means those of seafrost's own
    /// calls (caught in its error scopes); the caller's errors go to the caller's handler.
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
