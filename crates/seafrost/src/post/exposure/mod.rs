//! Automatic exposure (eye adaptation) from a luminance histogram, after the approach of
//! Alex Tardif's "Automatic Exposure Using a Luminance Histogram" and Lagarde & de Rousiers
//! 2014 (EV100 and the saturation-based exposure 1 / (1.2 · 2^EV100)).
//!
//! The exposure never leaves the GPU: the tonemapper reads the multiplier from [`buffer`].
//! [`ExposureSettings`] gives the EV range, the compensation
//! and the adaptation speeds (faster toward bright scenes, as eyes do).
//!
//! **Formats** ([`AutoExposure::record`]): the HDR input any colour format read as float, of
//! the size given; others are a [`TextureError`].
//!
//! [`buffer`]: AutoExposure::buffer

use crate::gpu::Gpu;
use crate::gpu::formats::{Accepts, Check, TextureError};
use crate::gpu::util;

crate::settings_struct! {
    /// `[render.exposure]`. Also checked: `max_ev >= min_ev`.
    #[derive(Clone, Debug, PartialEq)]
    pub struct ExposureSettings in "exposure" {
        /// Eye adaptation from a luminance histogram; off = `fixed_ev`.
        pub auto: bool = true => "eye adaptation (auto)";
        /// Exposure value (EV100) used when `auto` is off.
        pub fixed_ev: f32 = 4.0 => "fixed EV100", range(-10.0, 20.0);
        /// Added to the metered exposure, in stops.
        pub compensation: f32 = 0.0 => "compensation (stops)", range(-10.0, 10.0);
        /// Limits of the metered EV100.
        pub min_ev: f32 = -8.0 => "min EV100", range(-10.0, 20.0);
        /// Upper limit of the metered EV100, at least `min_ev`.
        pub max_ev: f32 = 16.0 => "max EV100", range(-10.0, 20.0);
        /// Adaptation speed toward brighter / darker scenes, in 1/s.
        pub speed_up: f32 = 3.0 => "adapt to brighter (1/s)", range(0.0, 100.0);
        /// Adaptation speed toward darker scenes, in 1/s.
        pub speed_down: f32 = 1.0 => "adapt to darker (1/s)", range(0.0, 100.0);
    }
}

/// The viewer's section (`seafrost view`), drawn from the schema.
impl crate::schema::Panel for ExposureSettings {
    const TITLE: &'static str = "Exposure";
    const ROWS: &'static [crate::schema::Row] = &[
        crate::schema::Row::Keys(&["auto"]),
        crate::schema::Row::When {
            key: "auto",
            on: false,
            rows: &[crate::schema::Row::Keys(&["fixed_ev"])],
        },
        crate::schema::Row::Keys(&["compensation"]),
        crate::schema::Row::When {
            key: "auto",
            on: true,
            rows: &[
                crate::schema::Row::Ordered("min_ev", "max_ev"),
                crate::schema::Row::Keys(&["speed_up", "speed_down"]),
            ],
        },
    ];
}

pub const WGSL: &str = include_str!("exposure.wgsl");
/// Every `STRIDE`-th pixel in x and y votes; enough for a mean and 4× cheaper.
const STRIDE: u32 = 2;

/// Keep in sync with `ExposureParams` in exposure.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ExposureParams {
    pub a: [f32; 4],
    pub b: [f32; 4],
    pub c: [f32; 4],
}

pub struct AutoExposure {
    histogram_pipe: wgpu::ComputePipeline,
    average_pipe: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    histogram: wgpu::Buffer,
    state: wgpu::Buffer,
    params: wgpu::Buffer,
}

impl AutoExposure {
    pub fn new(gpu: &Gpu) -> AutoExposure {
        gpu.scoped(|| Self::build(gpu))
    }

    fn build(gpu: &Gpu) -> AutoExposure {
        let d = &gpu.device;
        let cs = wgpu::ShaderStages::COMPUTE;
        let layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("exposure"),
            entries: &[
                util::layout::texture(0, cs, wgpu::TextureViewDimension::D2, false),
                util::layout::storage(1, cs, false),
                util::layout::uniform(2, cs, false),
                util::layout::storage(3, cs, false),
            ],
        });
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("exposure"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let module = gpu.shader("post.exposure", WGSL);
        let mk = |entry| {
            d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: Some(&pl),
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        let histogram = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("exposure.histogram"),
            size: 256 * 4,
            usage: wgpu::BufferUsages::STORAGE,
            mapped_at_creation: false,
        });
        let state = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("exposure.state"),
            size: 16,
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_DST
                | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        gpu.queue
            .write_buffer(&state, 0, bytemuck::cast_slice(&[1.0f32, 0.0, 0.0, 0.0]));
        let params = util::uniform_buffer(
            gpu,
            "exposure.params",
            std::mem::size_of::<ExposureParams>(),
        );
        AutoExposure {
            histogram_pipe: mk("cs_histogram"),
            average_pipe: mk("cs_average"),
            layout,
            histogram,
            state,
            params,
        }
    }

    /// `[exposure multiplier, adapted EV100, target EV100, 0]`, read by the tonemapper.
    pub fn buffer(&self) -> &wgpu::Buffer {
        &self.state
    }

    /// Record the histogram of `hdr` (`(w, h)` pixels: its size; any colour format read as
    /// float) and the adaptation of the exposure in [`AutoExposure::buffer`], or
    /// [`TextureError`] (recording nothing).
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        hdr: &wgpu::TextureView,
        size: (u32, u32),
        s: &ExposureSettings,
        dt: f32,
        first: bool,
    ) -> Result<(), TextureError> {
        let check = Check::new(gpu, crate::frame::names::EXPOSURE);
        let input = Accepts::Float {
            filtered: false,
            srgb: true,
        };
        check.input("HDR input", hdr, input)?;
        check.size("HDR input", hdr, size)?;
        gpu.scoped(|| self.encode(gpu, encoder, hdr, size, s, dt, first));
        Ok(())
    }

    /// [`AutoExposure::record`] without the checks, for the renderer's own targets.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn encode(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        hdr: &wgpu::TextureView,
        (w, h): (u32, u32),
        s: &ExposureSettings,
        dt: f32,
        first: bool,
    ) {
        // The histogram spans the EV range: log2 L = EV100 − 3.
        let min_log = s.min_ev - 3.0;
        let range = (s.max_ev - s.min_ev).max(1.0);
        let p = ExposureParams {
            a: [min_log, 1.0 / range, range, dt.max(0.0)],
            b: [
                s.speed_up,
                s.speed_down,
                s.compensation,
                if first { 1.0 } else { 0.0 },
            ],
            c: [s.min_ev, s.max_ev, STRIDE as f32, 0.0],
        };
        gpu.queue
            .write_buffer(&self.params, 0, bytemuck::bytes_of(&p));
        let bg = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("exposure"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(hdr),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: self.histogram.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: self.params.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: self.state.as_entire_binding(),
                },
            ],
        });
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("post.exposure"),
            timestamp_writes: None,
        });
        pass.set_bind_group(0, &bg, &[]);
        pass.set_pipeline(&self.histogram_pipe);
        let (sw, sh) = (w.div_ceil(STRIDE), h.div_ceil(STRIDE));
        pass.dispatch_workgroups(sw.div_ceil(16), sh.div_ceil(16), 1);
        pass.set_pipeline(&self.average_pipe);
        pass.dispatch_workgroups(1, 1, 1);
    }
}

/// EV100 to the exposure multiplier of a saturation-based sensor (Lagarde & de Rousiers 2014,
/// "Moving Frostbite to PBR"): 1 / (1.2 · 2^EV100).
pub fn ev100_to_exposure(ev100: f32) -> f32 {
    1.0 / (1.2 * 2f32.powf(ev100))
}
