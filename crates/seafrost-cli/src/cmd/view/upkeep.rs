//! Keeping the viewer on the GPU: making its device, surface and renderer, re-making them after
//! a device loss, re-creating a lost surface, re-configuring after a resize, and rebuilding the
//! renderer when settings it was made with change.
//!
//! A lost device does not come back (wgpu: every call on it fails or does nothing). Where
//! `render` and `bench` stop with exit 1, the viewer makes a new device from the same instance,
//! a new surface for the same window and a new renderer for the same scene and settings, and
//! goes on. egui is re-made too: its textures lived on the old device.

use super::{Blit, CliError, CliResult, Options, Viewer, common, fonts};
use seafrost::gpu::Gpu;
use seafrost::render::{RenderSettings, Renderer};
use seafrost::scene::Scene;
use std::sync::Arc;
use winit::window::Window;

/// How many device losses one viewer session recovers from before it gives up (exit 1): a
/// device that keeps getting lost is not going to work.
const MAX_DEVICE_LOSSES: u32 = 8;

/// What the viewer holds on the GPU.
pub(super) struct GpuParts {
    pub gpu: Gpu,
    pub surface: wgpu::Surface<'static>,
    pub config: wgpu::SurfaceConfiguration,
    pub renderer: Renderer,
    pub blit: Blit,
    pub egui_renderer: egui_wgpu::Renderer,
}

impl GpuParts {
    /// A device that presents to `window`, its surface (not configured yet) and a renderer of
    /// `scene` at the window's size.
    pub fn new(
        instance: wgpu::Instance,
        window: &Arc<Window>,
        scene: &Scene,
        settings: RenderSettings,
        options: &super::ViewerOptions,
    ) -> CliResult<GpuParts> {
        let surface = instance.create_surface(window.clone()).map_err(|e| {
            CliError::runtime_msg(format!("cannot create a GPU surface for the window: {e}"))
        })?;
        let gpu = Gpu::with_instance(instance, Some(&surface)).map_err(common::gpu_error)?;
        let caps = surface.get_capabilities(&gpu.adapter);
        let format = super::pick_format(&caps.formats).ok_or_else(|| {
            CliError::runtime_msg(format!(
                "the GPU adapter '{}' cannot present to this window",
                gpu.info.name
            ))
        })?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            color_space: Default::default(),
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: super::present_mode(options.vsync),
            desired_maximum_frame_latency: 2,
            alpha_mode: wgpu::CompositeAlphaMode::Auto,
            view_formats: vec![],
        };
        let max = gpu.limits.max_texture_dimension_2d.min(common::MAX_SIDE);
        let rsize = super::render_size((config.width, config.height), options.render_scale, max);
        let renderer = Renderer::new(&gpu, scene, rsize, settings).map_err(common::render_error)?;
        let mut blit = Blit::new(&gpu, format);
        blit.set_source(&gpu, renderer.output());
        let egui_renderer =
            egui_wgpu::Renderer::new(&gpu.device, format, egui_wgpu::RendererOptions::default());
        Ok(GpuParts {
            gpu,
            surface,
            config,
            renderer,
            blit,
            egui_renderer,
        })
    }
}

/// A fresh egui context (with our fonts) and its winit state for `window`.
pub(super) fn egui_for(window: &Window, gpu: &Gpu) -> (egui::Context, egui_winit::State) {
    let ctx = egui::Context::default();
    fonts::install(&ctx);
    let state = egui_winit::State::new(
        ctx.clone(),
        egui::ViewportId::ROOT,
        window,
        Some(window.scale_factor() as f32),
        window.theme(),
        Some(gpu.limits.max_texture_dimension_2d as usize),
    );
    (ctx, state)
}

impl Viewer {
    pub(super) fn configure(&mut self) {
        let size = self.window.inner_size();
        self.config.width = size.width.max(1);
        self.config.height = size.height.max(1);
        self.config.present_mode = super::present_mode(self.options.vsync);
        self.surface.configure(&self.gpu.device, &self.config);
        self.reconfigure = false;
    }

    /// The surface was lost: make a new one for the same window.
    pub(super) fn recreate_surface(&mut self) -> CliResult<()> {
        log::warn!("the window's surface was lost; re-creating it");
        self.surface = self
            .gpu
            .instance
            .create_surface(self.window.clone())
            .map_err(|e| {
                CliError::runtime_msg(format!("cannot re-create the window's GPU surface: {e}"))
            })?;
        self.reconfigure = true;
        Ok(())
    }

    /// The device was lost (`why`): make a new device, surface, renderer and egui, keeping the
    /// scene, the settings, the camera and the clock, and go on.
    pub(super) fn recover_device(&mut self, why: &str) -> CliResult<()> {
        self.device_losses += 1;
        if self.device_losses > MAX_DEVICE_LOSSES {
            return Err(common::gpu_error(seafrost::gpu::GpuError::Lost(format!(
                "{why} (lost {} times in this session; giving up)",
                self.device_losses
            ))));
        }
        eprintln!("seafrost: the GPU device was lost ({why}); re-creating it");
        let instance = self.gpu.instance.clone();
        let settings = self.renderer.settings.clone();
        let parts = GpuParts::new(instance, &self.window, &self.scene, settings, &self.options)?;
        // Old surface first: one window has one swapchain at a time.
        self.surface = parts.surface;
        self.config = parts.config;
        self.renderer = parts.renderer;
        self.blit = parts.blit;
        self.egui_renderer = parts.egui_renderer;
        self.gpu = parts.gpu;
        // Everything else that lived on the old device: the split view's pass and texture, the
        // scopes, the B-side blit, and a recording in progress (its renderer).
        self.blit_b = Blit::new(&self.gpu, self.config.format);
        self.tools.split.drop_gpu();
        self.scopes = super::scopes_view::ScopesView::new();
        if self.recording.take().is_some() {
            self.tools.last_written = Some("the recording stopped: the GPU device was lost".into());
        }
        let (ctx, state) = egui_for(&self.window, &self.gpu);
        self.egui_ctx = ctx;
        self.egui_state = state;
        self.made_with = (
            self.renderer.settings.shadows.cascade_resolution,
            self.renderer.settings.shadows.point_resolution,
        );
        self.water_made_with = self.renderer.settings.water.clone();
        self.reconfigure = true;
        self.message = Some(format!("the GPU device was lost ({why}) and re-created"));
        let summary = self.gpu.summary();
        self.adapter_label = format!("{} ({})", summary.name, summary.backend);
        Ok(())
    }

    /// Build a new renderer (shadow-map resolutions or water settings changed). On failure, keep
    /// the old one and go back to the resolutions and water settings it has.
    pub(super) fn recreate_renderer(&mut self, size: (u32, u32)) -> CliResult<()> {
        let settings = self.renderer.settings.clone();
        match Renderer::new(&self.gpu, &self.scene, size, settings.clone()) {
            Ok(r) => {
                log::info!(
                    "re-created the renderer for shadow maps {}² (sun) and {}² (points)",
                    settings.shadows.cascade_resolution,
                    settings.shadows.point_resolution
                );
                self.renderer = r;
                self.made_with = (
                    settings.shadows.cascade_resolution,
                    settings.shadows.point_resolution,
                );
                self.water_made_with = settings.water.clone();
                self.blit.set_source(&self.gpu, self.renderer.output());
                self.message = None;
            }
            Err(e) => {
                self.message = Some(format!("could not re-create the renderer: {e}"));
                self.renderer.settings.shadows.cascade_resolution = self.made_with.0;
                self.renderer.settings.shadows.point_resolution = self.made_with.1;
                self.renderer.settings.water = self.water_made_with.clone();
                if size != self.renderer.size() {
                    self.renderer
                        .resize(&self.gpu, size)
                        .map_err(common::render_error)?;
                    self.blit.set_source(&self.gpu, self.renderer.output());
                }
            }
        }
        Ok(())
    }

    /// A lost device is an error here (the redraw's caller recovers from it, see
    /// [`Viewer::recover_device`]); validation errors end a --frames run (they are bugs, and
    /// tests should see them) and are shown in the panel otherwise.
    pub(super) fn check_gpu(&mut self, args: &Options) -> CliResult<()> {
        let errors = self.gpu.take_errors();
        self.gpu.check_lost().map_err(common::gpu_error)?;
        if errors.is_empty() {
            return Ok(());
        }
        if args.frames.is_some() {
            return Err(common::gpu_error(seafrost::gpu::GpuError::Validation(
                errors.join("\n"),
            )));
        }
        self.message = Some(format!(
            "GPU validation error (a bug): {}",
            errors.join("; ")
        ));
        Ok(())
    }

    pub(super) fn write_screenshot(
        &self,
        tex: &wgpu::Texture,
        path: &std::path::Path,
    ) -> CliResult<()> {
        use wgpu::TextureFormat as F;
        let mut px =
            seafrost::gpu::readback::read_texture(&self.gpu, tex, 0).map_err(common::gpu_error)?;
        match tex.format() {
            F::Rgba8Unorm | F::Rgba8UnormSrgb => {}
            F::Bgra8Unorm | F::Bgra8UnormSrgb => px.chunks_exact_mut(4).for_each(|p| p.swap(0, 2)),
            f => {
                return Err(CliError::runtime_msg(format!(
                    "cannot write a screenshot of a {f:?} surface"
                )));
            }
        }
        px.chunks_exact_mut(4).for_each(|p| p[3] = 255);
        common::write_png(path, tex.width(), tex.height(), &px)
    }
    /// Apply the `SEAFROST_FAULTS` test hooks due at redraw `call`.
    pub(super) fn inject_faults(&mut self, call: u64, args: &Options) {
        self.faults.before_frame(&self.gpu, call);
        if self.faults.resize_storm
            && let Some((w, h)) = super::faults::storm_size(call, (args.width, args.height))
        {
            let _ = if call < super::faults::STORM_REDRAWS {
                self.window
                    .request_inner_size(winit::dpi::PhysicalSize::new(w, h))
            } else {
                // Back to the size asked for on the command line (logical pixels).
                self.window
                    .request_inner_size(winit::dpi::LogicalSize::new(w, h))
            };
        }
    }
}
