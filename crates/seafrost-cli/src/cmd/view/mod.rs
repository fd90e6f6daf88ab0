//! `seafrost view`: a window with the renderer's output, a fly camera, a settings panel for every
//! subsystem and a stats overlay.
//!
//! Each frame: input → clock and camera → egui pass (the panel edits `renderer.settings`, the sun
//! and the camera directly) → re-create or resize the renderer when needed → `Renderer::render`
//! → blit its output to the surface → egui on top → present.
//!
//! `--frames N [--screenshot PATH.png]` (for tests) renders N presented frames with a fixed
//! 1/30 s step, writes the last composited frame (scene + panel, exactly what the window got)
//! and exits.

mod blit;
mod fly;
mod fonts;
mod panel;
mod schema_ui;
mod upkeep;

use super::common;
use super::faults::{self, Faults};
use crate::error::{CliError, CliResult};
use blit::Blit;
use fly::FlyCamera;
use panel::{Clock, PanelState, Timings, ViewerOptions};
use seafrost::gpu::Gpu;
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::scene::{CameraPose, Scene};
use seafrost::scene_file::Loaded;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

#[derive(clap::Args, Debug)]
pub struct ViewArgs {
    /// Scene file (TOML). Without it, the embedded island. `@courtyard` is a built-in test scene.
    pub scene: Option<PathBuf>,
    /// Initial window width, in logical pixels.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1280)]
    pub width: u32,
    /// Initial window height, in logical pixels.
    #[arg(long, allow_negative_numbers = true, default_value_t = 720)]
    pub height: u32,
    /// Scene time to start at, in seconds.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub time: f32,
    /// Testing: render this many frames (1/30 s apart) and exit.
    #[arg(long, hide = true)]
    pub frames: Option<u64>,
    /// Testing: write the last window contents (scene and panel) to this PNG. Needs --frames.
    #[arg(long, hide = true, requires = "frames")]
    pub screenshot: Option<PathBuf>,
    #[command(flatten)]
    pub assets: common::AssetArgs,
}

pub fn run(a: &ViewArgs) -> CliResult {
    common::check_size(a.width, a.height)?;
    if let Some(n) = a.frames
        && (n == 0 || n > 1_000_000)
    {
        return Err(CliError::input_msg(format!(
            "--frames must be in 1..=1000000, got {n}"
        )));
    }
    if let Some(p) = &a.screenshot
        && common::out_kind(p)? != common::OutKind::Png
    {
        return Err(CliError::input_msg(format!(
            "{}: --screenshot must end in .png",
            p.display()
        )));
    }
    common::check_time(a.time, 30.0)?;
    let scene = common::load_scene(a.scene.as_deref(), &a.assets)?;
    let event_loop = EventLoop::new().map_err(|e| {
        CliError::runtime_msg(format!(
            "cannot open a window: {} (is there a display? DISPLAY or WAYLAND_DISPLAY must point to one)",
            os_error_text(&e.to_string())
        ))
    })?;
    // GL (EGL) needs the display before any surface exists.
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
        Box::new(event_loop.owned_display_handle()),
    ));
    let mut app = App {
        args: Options {
            width: a.width,
            height: a.height,
            frames: a.frames,
            screenshot: a.screenshot.clone(),
        },
        start_time: a.time,
        scene: Some(scene),
        instance: Some(instance),
        viewer: None,
        result: Ok(()),
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| CliError::runtime_msg(format!("window event loop failed: {e}")))?;
    // Release GPU resources while the display connection still exists.
    app.viewer = None;
    app.result
}

/// winit's OS errors start with "os error at FILE.rs:LINE: "; keep only what they say.
fn os_error_text(msg: &str) -> &str {
    match (msg.strip_prefix("os error at "), msg.find(".rs:")) {
        (Some(_), Some(i)) => msg[i..].split_once(": ").map_or(msg, |(_, rest)| rest),
        _ => msg,
    }
}

struct Options {
    width: u32,
    height: u32,
    frames: Option<u64>,
    screenshot: Option<PathBuf>,
}

struct App {
    args: Options,
    start_time: f32,
    /// Moved into the viewer once the window exists.
    scene: Option<Loaded>,
    instance: Option<wgpu::Instance>,
    viewer: Option<Viewer>,
    result: CliResult,
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: CliError) {
        if self.result.is_ok() {
            self.result = Err(e);
        }
        event_loop.exit();
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.viewer.is_some() {
            return;
        }
        let (Some(scene), Some(instance)) = (self.scene.take(), self.instance.take()) else {
            return;
        };
        match Viewer::new(event_loop, instance, scene, &self.args, self.start_time) {
            Ok(v) => {
                v.window.request_redraw();
                self.viewer = Some(v);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(v) = self.viewer.as_mut() else {
            return;
        };
        match v.event(event, &self.args) {
            Ok(Flow::Continue) => {}
            Ok(Flow::Exit) => event_loop.exit(),
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let Some(v) = self.viewer.as_ref() else {
            return;
        };
        let size = v.window.inner_size();
        if size.width == 0 || size.height == 0 {
            // Minimised: poll slowly until the window is back.
            event_loop.set_control_flow(ControlFlow::WaitUntil(
                Instant::now() + Duration::from_millis(100),
            ));
        } else {
            event_loop.set_control_flow(ControlFlow::Poll);
        }
        v.window.request_redraw();
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        self.viewer = None;
    }
}

enum Flow {
    Continue,
    Exit,
}

/// Smoothed frame timings for the overlay.
#[derive(Default)]
struct Smoothed {
    frame_ms: Option<f64>,
    cpu_ms: Option<f64>,
    gpu_ms: Option<f64>,
}

fn ema(old: Option<f64>, new: f64) -> Option<f64> {
    Some(match old {
        Some(o) => o + (new - o) * 0.1,
        None => new,
    })
}

struct Viewer {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// The surface needs `configure` before the next frame (resize, Outdated, vsync toggle).
    reconfigure: bool,
    gpu: Gpu,
    adapter_label: String,
    scene: Scene,
    renderer: Renderer,
    /// Shadow-map resolutions the renderer was created with (changing them re-creates it).
    made_with: (u32, u32),
    /// Water settings the renderer was created with: a running water keeps the settings it was
    /// made with, so a change from the panel re-creates the renderer too.
    water_made_with: seafrost::water::WaterSettings,
    initial_settings: RenderSettings,
    last_valid: RenderSettings,
    blit: Blit,
    egui_ctx: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    fly: FlyCamera,
    clock: Clock,
    options: ViewerOptions,
    /// The pose of the last rendered frame (the next frame's `prev_camera`).
    last_pose: Option<CameraPose>,
    cursor: Option<(f64, f64)>,
    last_frame: Instant,
    timings: Smoothed,
    frame_index: u64,
    presented: u64,
    /// Redraws in a row that presented nothing (a --frames run gives up after many).
    idle_redraws: u64,
    message: Option<String>,
    /// Device losses recovered from so far.
    device_losses: u32,
    /// Test hooks (`SEAFROST_FAULTS`, see `cmd::faults`).
    faults: Faults,
    /// Calls of `redraw`, whether they presented or not.
    redraw_calls: u64,
}

/// The surface format to use: plain 8-bit unorm first (the output's encoded values copy through
/// unchanged), then an 8-bit sRGB format (the blit decodes), then whatever is offered.
fn pick_format(formats: &[wgpu::TextureFormat]) -> Option<wgpu::TextureFormat> {
    use wgpu::TextureFormat as F;
    [
        F::Bgra8Unorm,
        F::Rgba8Unorm,
        F::Bgra8UnormSrgb,
        F::Rgba8UnormSrgb,
    ]
    .into_iter()
    .find(|f| formats.contains(f))
    .or_else(|| formats.first().copied())
}

fn present_mode(vsync: bool) -> wgpu::PresentMode {
    if vsync {
        wgpu::PresentMode::AutoVsync
    } else {
        wgpu::PresentMode::AutoNoVsync
    }
}

/// Renderer size for a window of `size` physical pixels at `scale`, within the device limit.
fn render_size(size: (u32, u32), scale: f32, max: u32) -> (u32, u32) {
    let s = |v: u32| ((v as f32 * scale).round() as u32).clamp(1, max.max(1));
    (s(size.0), s(size.1))
}

impl Viewer {
    fn new(
        event_loop: &ActiveEventLoop,
        instance: wgpu::Instance,
        loaded: Loaded,
        args: &Options,
        start_time: f32,
    ) -> CliResult<Viewer> {
        let Loaded { scene, settings } = loaded;
        let attrs = Window::default_attributes()
            .with_title(format!("seafrost — {}", scene.name))
            .with_inner_size(winit::dpi::LogicalSize::new(
                args.width as f64,
                args.height as f64,
            ));
        let window = Arc::new(event_loop.create_window(attrs).map_err(|e| {
            CliError::runtime_msg(format!(
                "cannot create a window: {}",
                os_error_text(&e.to_string())
            ))
        })?);
        let options = ViewerOptions::default();
        let upkeep::GpuParts {
            gpu,
            surface,
            config,
            renderer,
            blit,
            egui_renderer,
        } = upkeep::GpuParts::new(instance, &window, &scene, settings.clone(), &options)?;
        let (egui_ctx, egui_state) = upkeep::egui_for(&window, &gpu);
        let summary = gpu.summary();
        let adapter_label = format!("{} ({})", summary.name, summary.backend);
        let made_with = (
            settings.shadows.cascade_resolution,
            settings.shadows.point_resolution,
        );
        Ok(Viewer {
            window,
            surface,
            config,
            reconfigure: true,
            gpu,
            adapter_label,
            scene,
            renderer,
            made_with,
            water_made_with: settings.water.clone(),
            initial_settings: settings.clone(),
            last_valid: settings,
            blit,
            egui_ctx,
            egui_state,
            egui_renderer,
            fly: FlyCamera::new(),
            clock: Clock::new(start_time),
            options,
            last_pose: None,
            cursor: None,
            last_frame: Instant::now(),
            timings: Smoothed::default(),
            frame_index: 0,
            presented: 0,
            idle_redraws: 0,
            message: None,
            device_losses: 0,
            faults: Faults::from_env()?,
            redraw_calls: 0,
        })
    }

    fn event(&mut self, event: WindowEvent, args: &Options) -> CliResult<Flow> {
        let response = self.egui_state.on_window_event(&self.window, &event);
        let current = self
            .last_pose
            .unwrap_or_else(|| self.scene.camera_at(self.clock.time));
        match event {
            WindowEvent::CloseRequested | WindowEvent::Destroyed => return Ok(Flow::Exit),
            WindowEvent::Resized(_) | WindowEvent::ScaleFactorChanged { .. } => {
                self.reconfigure = true
            }
            WindowEvent::Focused(false) => self.fly.release_all(),
            WindowEvent::KeyboardInput {
                event:
                    KeyEvent {
                        physical_key: PhysicalKey::Code(code),
                        state,
                        repeat,
                        ..
                    },
                ..
            } => {
                let pressed = state == ElementState::Pressed;
                if code == KeyCode::Escape && pressed {
                    return Ok(Flow::Exit);
                }
                let egui_has_it = response.consumed || self.egui_ctx.egui_wants_keyboard_input();
                if !pressed {
                    // Releases always reach the camera, so that no key stays held.
                    self.fly.key(code, false, &current);
                } else if !egui_has_it && !repeat {
                    if code == KeyCode::Space {
                        self.clock.paused = !self.clock.paused;
                    } else {
                        self.fly.key(code, true, &current);
                    }
                }
            }
            WindowEvent::MouseInput {
                button: MouseButton::Right,
                state,
                ..
            } => {
                let pressed = state == ElementState::Pressed;
                self.fly
                    .set_looking(pressed && !self.egui_ctx.is_pointer_over_egui());
            }
            WindowEvent::CursorMoved { position, .. } => {
                if let Some((x, y)) = self.cursor
                    && self.fly.is_looking()
                {
                    self.fly
                        .look((position.x - x) as f32, (position.y - y) as f32, &current);
                }
                self.cursor = Some((position.x, position.y));
            }
            WindowEvent::CursorLeft { .. } => self.cursor = None,
            WindowEvent::MouseWheel { delta, .. }
                if !response.consumed && !self.egui_ctx.is_pointer_over_egui() =>
            {
                let lines = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                self.fly.scroll(lines);
            }
            WindowEvent::RedrawRequested => {
                let drawn = match self.redraw(args) {
                    Ok(drawn) => drawn,
                    // A lost device is re-made, and the viewer goes on.
                    Err(e) => match self.gpu.lost() {
                        Some(why) => {
                            self.recover_device(&why)?;
                            false
                        }
                        None => return Err(e),
                    },
                };
                if drawn {
                    self.presented += 1;
                    self.idle_redraws = 0;
                } else {
                    self.idle_redraws += 1;
                }
                if let Some(n) = args.frames {
                    if self.presented >= n {
                        return Ok(Flow::Exit);
                    }
                    if self.idle_redraws > 2000 {
                        return Err(CliError::runtime_msg(format!(
                            "the window presented {} of {n} frames and then stopped (minimised or never shown?)",
                            self.presented
                        )));
                    }
                }
            }
            _ => {}
        }
        Ok(Flow::Continue)
    }

    /// One frame. Returns whether it reached the window.
    fn redraw(&mut self, args: &Options) -> CliResult<bool> {
        let cpu_start = Instant::now();
        let wall_dt = if args.frames.is_some() {
            1.0 / 30.0
        } else {
            (cpu_start - self.last_frame).as_secs_f32()
        };
        let frame_ms = (cpu_start - self.last_frame).as_secs_f64() * 1e3;
        self.last_frame = cpu_start;
        let call = self.redraw_calls;
        self.redraw_calls += 1;
        self.inject_faults(call, args);
        let size = match self.faults.zero_size_at {
            Some(z) if (z..z + faults::ZERO_SIZE_REDRAWS).contains(&call) => Default::default(),
            _ => self.window.inner_size(),
        };
        if size.width == 0 || size.height == 0 {
            return Ok(false); // minimised: never configure a 0-sized surface
        }
        if self.reconfigure || self.config.width != size.width || self.config.height != size.height
        {
            self.configure();
        }

        // ---- clock and camera
        let scene_dt = self.clock.advance(wall_dt);
        self.fly.update(wall_dt);
        let cut = std::mem::take(&mut self.clock.jumped) || self.last_pose.is_none();
        let pose_now = |v: &Viewer| {
            if v.fly.follow_path {
                v.scene.camera_at(v.clock.time)
            } else {
                v.fly.pose()
            }
        };
        let pose_before_ui = pose_now(self);

        // ---- UI
        let raw = self.egui_state.take_egui_input(&self.window);
        let stats_timings = Timings {
            frame_ms: self.timings.frame_ms.unwrap_or(frame_ms),
            cpu_ms: self.timings.cpu_ms.unwrap_or(0.0),
            gpu_ms: self.timings.gpu_ms,
        };
        let max_texture = self.gpu.limits.max_texture_dimension_2d;
        let old_options = self.options.clone();
        let mut full = {
            let Viewer {
                renderer,
                initial_settings,
                scene,
                fly,
                clock,
                options,
                message,
                adapter_label,
                egui_ctx,
                ..
            } = self;
            let rsize = renderer.size();
            let stats = renderer.stats.clone();
            let gpu_times = renderer.gpu_times.clone();
            let gpu_available = !gpu_times.is_empty();
            let scene_name = scene.name.clone();
            // The scene's look at the current hour: where a live grade edit starts from.
            let scheduled_look = renderer
                .settings
                .grade
                .looks
                .as_ref()
                .map(|l| l.sample(scene.sun.hour_at(clock.time)));
            let Scene { sun, camera, .. } = scene;
            egui_ctx.run_ui(raw, |ui| {
                egui::Panel::left("settings")
                    .default_size(340.0)
                    .resizable(true)
                    .show(ui, |ui| {
                        let mut p = PanelState {
                            settings: &mut renderer.settings,
                            initial: initial_settings,
                            sun,
                            camera,
                            fly,
                            current_pose: pose_before_ui,
                            clock,
                            viewer: options,
                            max_texture,
                            message: message.as_deref(),
                            scene_name: &scene_name,
                            scheduled_look: scheduled_look.as_ref(),
                        };
                        panel::settings_panel(ui, &mut p);
                    });
                if options.show_stats {
                    // Translucent, so that the scene shows through on small windows.
                    let frame =
                        egui::Frame::window(ui.style()).fill(egui::Color32::from_black_alpha(150));
                    egui::Window::new("Stats")
                        .anchor(egui::Align2::RIGHT_TOP, [-8.0, 8.0])
                        .frame(frame)
                        .resizable(false)
                        .collapsible(true)
                        .show(ui.ctx(), |ui| {
                            let t = Timings {
                                gpu_ms: if gpu_available {
                                    stats_timings.gpu_ms
                                } else {
                                    None
                                },
                                ..stats_timings
                            };
                            panel::stats_ui(ui, adapter_label, rsize, &t, &stats, &gpu_times);
                        });
                }
            })
        };
        self.egui_state
            .handle_platform_output(&self.window, full.platform_output);
        // Upload new egui textures now; free the old ones after painting. The delta counts as
        // handled from here on, whatever happens later in the frame.
        let mut textures = std::mem::take(&mut full.textures_delta);
        for (id, deltas) in &textures.set {
            for delta in deltas {
                self.egui_renderer
                    .update_texture(&self.gpu.device, &self.gpu.queue, *id, delta);
            }
        }
        let to_free: Vec<egui::TextureId> = textures.free.iter().copied().collect();
        textures.clear();

        // ---- apply what the panel changed
        if self.options.vsync != old_options.vsync {
            self.reconfigure = true;
        }
        if let Err(e) = self.renderer.settings.validate() {
            // The panel's ranges should make this impossible; never hand the renderer a bad value.
            self.message = Some(format!("reverted an invalid setting: {e}"));
            self.renderer.settings = self.last_valid.clone();
        }
        let max = self
            .gpu
            .limits
            .max_texture_dimension_2d
            .min(common::MAX_SIDE);
        let rsize = render_size(
            (self.config.width, self.config.height),
            self.options.render_scale,
            max,
        );
        let sh = &self.renderer.settings.shadows;
        let wanted = (sh.cascade_resolution, sh.point_resolution);
        // Water changes wait for the pointer's release (not every step of a slider drag).
        let water_changed = self.renderer.settings.water != self.water_made_with
            && !self.egui_ctx.input(|i| i.pointer.any_down());
        if wanted != self.made_with || water_changed {
            self.recreate_renderer(rsize)?;
        } else if rsize != self.renderer.size() {
            self.renderer
                .resize(&self.gpu, rsize)
                .map_err(common::render_error)?;
            self.blit.set_source(&self.gpu, self.renderer.output());
        }
        self.last_valid = self.renderer.settings.clone();

        // ---- render the scene
        let pose = pose_now(self);
        let prev = if cut {
            pose
        } else {
            self.last_pose.unwrap_or(pose)
        };
        let input = FrameInput {
            time: self.clock.time,
            dt: scene_dt,
            camera: pose,
            prev_camera: prev,
            frame_index: self.frame_index,
        };
        self.renderer
            .render(&self.gpu, &self.scene, &input)
            .map_err(common::render_error)?;
        self.last_pose = Some(pose);
        self.frame_index += 1;

        // ---- composite onto the window
        if self.reconfigure {
            self.configure();
        }
        // Acquiring can block until the GPU frees a swapchain image; that wait is not CPU work.
        let acquire_start = Instant::now();
        let acquired = match self.faults.surface_fault(call) {
            Some(fault) => fault,
            None => self.surface.get_current_texture(),
        };
        let acquire_wait = acquire_start.elapsed();
        let frame = match acquired {
            wgpu::CurrentSurfaceTexture::Success(t) => t,
            wgpu::CurrentSurfaceTexture::Suboptimal(t) => {
                self.reconfigure = true;
                t
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                self.free_egui_textures(&to_free);
                return Ok(false);
            }
            wgpu::CurrentSurfaceTexture::Outdated => {
                self.reconfigure = true;
                self.free_egui_textures(&to_free);
                return Ok(false);
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                self.recreate_surface()?;
                self.free_egui_textures(&to_free);
                return Ok(false);
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                self.message = Some("the surface reported a validation error; retrying".into());
                self.reconfigure = true;
                self.free_egui_textures(&to_free);
                return Ok(false);
            }
        };
        let ppp = full.pixels_per_point;
        let jobs = self.egui_ctx.tessellate(full.shapes, ppp);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [self.config.width, self.config.height],
            pixels_per_point: ppp,
        };
        let mut encoder = self
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("view.composite"),
            });
        let extra = self.egui_renderer.update_buffers(
            &self.gpu.device,
            &self.gpu.queue,
            &mut encoder,
            &jobs,
            &screen,
        );
        let target = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        self.composite(&mut encoder, &target, &jobs, &screen);
        // The last frame of a --screenshot run goes to an offscreen copy as well.
        let last = args.frames.is_some_and(|n| self.presented + 1 >= n);
        let shot = match (&args.screenshot, last) {
            (Some(_), true) => {
                let tex = self.gpu.device.create_texture(&wgpu::TextureDescriptor {
                    label: Some("view.screenshot"),
                    size: wgpu::Extent3d {
                        width: self.config.width,
                        height: self.config.height,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: self.config.format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                    view_formats: &[],
                });
                let view = tex.create_view(&wgpu::TextureViewDescriptor::default());
                self.composite(&mut encoder, &view, &jobs, &screen);
                Some(tex)
            }
            _ => None,
        };
        self.gpu
            .queue
            .submit(extra.into_iter().chain([encoder.finish()]));
        let cpu_ms = cpu_start
            .elapsed()
            .saturating_sub(acquire_wait)
            .as_secs_f64()
            * 1e3;
        self.window.pre_present_notify();
        self.gpu.queue.present(frame);
        self.free_egui_textures(&to_free);

        if let (Some(tex), Some(path)) = (shot, &args.screenshot) {
            self.write_screenshot(&tex, path)?;
        }
        self.check_gpu(args)?;

        // ---- timings for the overlay
        self.timings.frame_ms = ema(self.timings.frame_ms, frame_ms);
        self.timings.cpu_ms = ema(self.timings.cpu_ms, cpu_ms);
        if let Some(g) = panel::total_gpu_ms(&self.renderer.gpu_times) {
            self.timings.gpu_ms = ema(self.timings.gpu_ms, g);
        }
        Ok(true)
    }

    /// Blit the renderer's output over `target`, then draw egui on top.
    fn composite(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        jobs: &[egui::ClippedPrimitive],
        screen: &egui_wgpu::ScreenDescriptor,
    ) {
        let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("view.composite"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let mut pass = pass.forget_lifetime();
        self.blit.draw(&mut pass);
        self.egui_renderer.render(&mut pass, jobs, screen);
    }

    /// Free the textures egui no longer needs (after painting).
    fn free_egui_textures(&mut self, ids: &[egui::TextureId]) {
        for id in ids {
            self.egui_renderer.free_texture(id);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefers_plain_unorm_surfaces() {
        use wgpu::TextureFormat as F;
        assert_eq!(
            pick_format(&[F::Rgba16Float, F::Bgra8UnormSrgb, F::Bgra8Unorm]),
            Some(F::Bgra8Unorm)
        );
        assert_eq!(pick_format(&[F::Rgba8UnormSrgb]), Some(F::Rgba8UnormSrgb));
        assert_eq!(pick_format(&[F::Rgb10a2Unorm]), Some(F::Rgb10a2Unorm));
        assert_eq!(pick_format(&[]), None);
    }

    #[test]
    fn os_errors_lose_their_source_location() {
        assert_eq!(
            os_error_text("os error at /x/src/linux/mod.rs:765: neither DISPLAY is set."),
            "neither DISPLAY is set."
        );
        assert_eq!(os_error_text("something else"), "something else");
    }

    #[test]
    fn render_size_scales_and_clamps() {
        assert_eq!(render_size((1280, 720), 1.0, 16384), (1280, 720));
        assert_eq!(render_size((1280, 720), 0.5, 16384), (640, 360));
        assert_eq!(render_size((1, 1), 0.25, 16384), (1, 1));
        assert_eq!(render_size((20000, 100), 1.0, 8192), (8192, 100));
    }
}
