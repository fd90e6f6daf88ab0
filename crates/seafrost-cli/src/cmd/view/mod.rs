//! `seafrost view`: a window with the renderer's output, a fly camera, a settings panel for every
//! subsystem and a stats overlay.
//!
//! Each frame (`frame.rs`): input → hot reload → clock and camera → egui pass (the panel edits
//! `renderer.settings`, the sun and the camera directly) → the render scale → re-create or resize
//! the renderer when needed → `Renderer::render` (unless the picture is settled) → blit its
//! output to the surface (split for a look comparison) → egui on top → present.
//!
//! What makes it an artist's tool:
//! - motion at a nominal frame rate, never the wall clock's (`motion.rs`);
//! - an adaptive render scale that holds a target frame rate while anything moves and refines
//!   to full resolution when all is still (`adaptive.rs`);
//! - hot reload of the scene, its looks and LUTs (`reload.rs`);
//! - looks side by side and scopes (`split.rs`, `scopes_view.rs`);
//! - capture, recording and camera bookmarks (`capture.rs`, `bookmark.rs`).
//!
//! `--time T --pause --frames N --screenshot PATH.png` renders N presented frames with a fixed
//! 1/30 s step, writes the 3D view of the last (without the panels, at full resolution) and
//! exits: what tests and scripts use.

mod adaptive;
mod blit;
mod bookmark;
mod capture;
mod drop;
mod fly;
mod fonts;
mod frame;
mod motion;
mod panel;
mod reload;
mod schema_ui;
mod scopes_view;
mod split;
mod tools;
mod ui;
mod upkeep;

use super::common;
use super::faults::{self, Faults};
use crate::error::{CliError, CliResult};
use blit::Blit;
use fly::FlyCamera;
use panel::{Clock, ViewerOptions};
use seafrost::gpu::Gpu;
use seafrost::render::{RenderSettings, Renderer};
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
    /// Start with the clock paused.
    #[arg(long)]
    pub pause: bool,
    /// Render every frame at the full render scale (no adaptive scale while moving).
    #[arg(long)]
    pub no_adaptive: bool,
    /// Render this many frames (the clock in 1/30 s steps) and exit.
    #[arg(long)]
    pub frames: Option<u64>,
    /// Write the 3D view of the last frame (without the panels, at full resolution) to this
    /// PNG. Needs --frames.
    #[arg(long, requires = "frames")]
    pub screenshot: Option<PathBuf>,
    /// Open with looks side by side: `ungraded` (before/after grading), or a look file or one
    /// of the project's looks (day.toml, sunset.toml, night.toml, crysis.toml) as look B.
    #[arg(long, value_name = "LOOK")]
    pub compare: Option<String>,
    /// Open with the scopes window (luma histogram, RGB parade, vectorscope).
    #[arg(long)]
    pub scopes: bool,
    /// Testing: write the last window contents (scene and panel) to this PNG. Needs --frames.
    #[arg(long, hide = true, requires = "frames")]
    pub window_screenshot: Option<PathBuf>,
    /// Testing: a --frames run goes on past N frames until this many hot reloads were handled
    /// (then 3 more frames), and fails if they do not come within a minute.
    #[arg(long, hide = true, requires = "frames", default_value_t = 0)]
    pub expect_reloads: u32,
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
    for (flag, p) in [
        ("--screenshot", &a.screenshot),
        ("--window-screenshot", &a.window_screenshot),
    ] {
        if let Some(p) = p
            && common::out_kind(p)? != common::OutKind::Png
        {
            return Err(CliError::input_msg(format!(
                "{}: {flag} must end in .png",
                p.display()
            )));
        }
    }
    common::check_time(a.time, 30.0)?;
    // The comparison look is read now, so that a bad one is bad input (exit 2) before a window.
    let mut tools = tools::Tools::default();
    if let Some(c) = &a.compare {
        if c == "ungraded" {
            tools.split.compare = split::Compare::Ungraded;
        } else {
            tools
                .split
                .load_look_b(c)
                .map_err(|e| CliError::input_msg(format!("--compare: {e}")))?;
        }
    }
    tools.show_scopes = a.scopes;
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
            window_screenshot: a.window_screenshot.clone(),
            expect_reloads: a.expect_reloads,
            pause: a.pause,
            adaptive: !a.no_adaptive,
        },
        tools: Some(tools),
        start_time: a.time,
        scene: Some(scene),
        source: Source {
            path: a
                .scene
                .clone()
                .filter(|p| !p.to_string_lossy().starts_with('@')),
            assets: a.assets.clone(),
        },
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
    window_screenshot: Option<PathBuf>,
    expect_reloads: u32,
    pause: bool,
    adaptive: bool,
}

/// Where the scene came from: its file (None for a built-in scene), for hot reload.
struct Source {
    path: Option<PathBuf>,
    assets: common::AssetArgs,
}

struct App {
    args: Options,
    start_time: f32,
    /// Moved into the viewer once the window exists.
    scene: Option<Loaded>,
    source: Source,
    /// Moved into the viewer once the window exists.
    tools: Option<tools::Tools>,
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
        let tools = self.tools.take().unwrap_or_default();
        match Viewer::new(
            event_loop,
            instance,
            scene,
            (&self.args, self.start_time),
            &self.source,
            tools,
        ) {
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
    /// The second blit: the split view's B side.
    blit_b: Blit,
    /// The vsync the surface was configured with.
    vsync_configured: bool,
    /// The sun and the split mode of the last frame (a change is motion).
    last_sun: seafrost::scene::Sun,
    last_compare: split::Compare,
    adaptive: adaptive::AdaptiveScale,
    /// Whether the last frame rendered (false: it held the settled picture).
    rendered_last: bool,
    /// The scene's file (None for a built-in scene) and its asset policy, for hot reload.
    scene_path: Option<PathBuf>,
    assets: common::AssetArgs,
    reloader: Option<reload::Reloader>,
    /// Hot reloads handled (applied or failed).
    reloads: u32,
    /// Presented frames when the expected reloads were all handled.
    reloads_done_at: Option<u64>,
    tools: tools::Tools,
    recording: Option<capture::Recording>,
    /// Work asked for by a key (F12), done in the next frame.
    pending: Vec<tools::Action>,
    /// The next frame renders at full scale and is saved.
    capture_pending: bool,
    scopes: scopes_view::ScopesView,
    /// (frame ms, render size, held) of each frame of a --frames run.
    frame_log: Vec<(f64, (u32, u32), bool)>,
    started: Instant,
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
        (args, start_time): (&Options, f32),
        source: &Source,
        tools: tools::Tools,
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
        let options = ViewerOptions {
            nominal_fps: scene.camera.fps,
            adaptive: args.adaptive,
            ..ViewerOptions::default()
        };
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
        let blit_b = Blit::new(&gpu, config.format);
        // Hot reload: a scene that cannot be watched still opens, and says so.
        let (reloader, message) = match &source.path {
            Some(p) => match reload::Reloader::new(p) {
                Ok(r) => (Some(r), None),
                Err(e) => (None, Some(format!("{e}; hot reload is off"))),
            },
            None => (None, None),
        };
        let mut clock = Clock::new(start_time);
        clock.paused = args.pause;
        let scene_sun = scene.sun.clone();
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
            clock,
            vsync_configured: options.vsync,
            options,
            last_pose: None,
            cursor: None,
            last_frame: Instant::now(),
            timings: Smoothed::default(),
            frame_index: 0,
            presented: 0,
            idle_redraws: 0,
            message,
            device_losses: 0,
            faults: Faults::from_env()?,
            redraw_calls: 0,
            blit_b,
            last_sun: scene_sun,
            last_compare: split::Compare::Off,
            adaptive: adaptive::AdaptiveScale::default(),
            rendered_last: false,
            scene_path: source.path.clone(),
            assets: source.assets.clone(),
            reloader,
            reloads: 0,
            reloads_done_at: None,
            tools,
            recording: None,
            pending: Vec::new(),
            capture_pending: false,
            scopes: scopes_view::ScopesView::new(),
            frame_log: Vec::new(),
            started: Instant::now(),
        })
    }

    /// Whether the frame about to be drawn is the last of a --frames run (the one saved).
    fn is_last(&self, args: &Options) -> bool {
        let Some(n) = args.frames else { return false };
        let next = self.presented + 1;
        if next < n {
            return false;
        }
        args.expect_reloads == 0 || self.reloads_done_at.is_some_and(|at| next >= at + 3)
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
                    } else if code == KeyCode::F12 {
                        self.pending.push(tools::Action::Capture);
                    } else if code == KeyCode::KeyC {
                        self.pending.push(tools::Action::DropCrate);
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
                    if drawn && self.presented == 1 {
                        eprintln!("seafrost: view: first frame presented");
                    }
                    if self.reloads >= args.expect_reloads && self.reloads_done_at.is_none() {
                        self.reloads_done_at = Some(self.presented);
                    }
                    let reloads_done = self
                        .reloads_done_at
                        .is_some_and(|at| args.expect_reloads == 0 || self.presented >= at + 3);
                    if self.presented >= n && reloads_done {
                        if let Some(s) = self.frame_summary(20) {
                            eprintln!("seafrost: {s}");
                        }
                        return Ok(Flow::Exit);
                    }
                    if !reloads_done && self.started.elapsed() > Duration::from_secs(60) {
                        return Err(CliError::runtime_msg(format!(
                            "--expect-reloads {}: only {} hot reloads came within a minute",
                            args.expect_reloads, self.reloads
                        )));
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
