//! `seafrost render`: offline frames to PNG (tonemapped, 8-bit) or EXR (linear HDR).

use super::common::{self, OutKind};
use crate::error::{CliError, CliResult};
use seafrost::gpu::Gpu;
use seafrost::limits;
use seafrost::render::{FrameInput, RenderError, Renderer, Supersampled};
use seafrost::scene::Scene;
use seafrost::scene_file::Loaded;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// Scene file (TOML). Without it, the embedded island. `@courtyard` is a built-in test scene.
    pub scene: Option<PathBuf>,
    #[arg(long, allow_negative_numbers = true, default_value_t = 1280)]
    pub width: u32,
    #[arg(long, allow_negative_numbers = true, default_value_t = 720)]
    pub height: u32,
    /// Scene time of the first frame, in seconds.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub time: f32,
    /// Number of frames to render.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
    pub frames: u64,
    /// Frames per second of the sequence (also the frame delta for motion).
    #[arg(long, allow_negative_numbers = true, default_value_t = 30.0)]
    pub fps: f32,
    /// Hold the camera at its start while the scene animates.
    #[arg(long)]
    pub static_camera: bool,
    /// Frames rendered before the first written one, so that eye adaptation settles.
    #[arg(long, allow_negative_numbers = true, default_value_t = 8)]
    pub warmup: u32,
    /// Output path, `.png` or `.exr`. Sequences write STEM.0000.ext, STEM.0001.ext, ...
    #[arg(long)]
    pub out: PathBuf,
    /// Motion blur ground truth: render each frame as K sharp sub-frames spread over the
    /// shutter interval (`camera_blur.shutter` × the frame delta, centred on the frame time),
    /// with camera and object blur off, average them in HDR, then bloom, expose and tonemap
    /// as usual. K in 1..=4096.
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    pub motion_reference: Option<u32>,
    /// Ground truth for anti-aliasing: render at N× the width and height and box-filter each
    /// N×N block down (in linear display light; `.exr`: the mean of the HDR), then grade at
    /// the requested size. Settings in pixels scale with N; anti-aliasing is off. N in 1..=4.
    #[arg(
        long,
        value_name = "N",
        allow_negative_numbers = true,
        default_value_t = 1
    )]
    pub supersample: u32,
    /// Copies of the scene's props, as `bench --props` (`seafrost::scene::props`).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
    pub props: u32,
    #[command(flatten)]
    pub pose: common::PoseArgs,
    #[command(flatten)]
    pub aa: common::AaArgs,
    #[command(flatten)]
    pub assets: common::AssetArgs,
}

/// The renderer at the requested size, or at N× with its filter.
enum Frames {
    Plain(Box<Renderer>),
    Super(Box<Supersampled>),
}

impl Frames {
    fn renderer(&self) -> &Renderer {
        match self {
            Frames::Plain(r) => r,
            Frames::Super(s) => &s.renderer,
        }
    }
    fn render(&mut self, gpu: &Gpu, scene: &Scene, input: &FrameInput) -> Result<(), RenderError> {
        match self {
            Frames::Plain(r) => r.render(gpu, scene, input),
            Frames::Super(s) => s.render(gpu, scene, input),
        }
    }
    fn render_motion_reference(
        &mut self,
        gpu: &Gpu,
        scene: &Scene,
        subframes: &[FrameInput],
    ) -> Result<(), RenderError> {
        match self {
            Frames::Plain(r) => r.render_motion_reference(gpu, scene, subframes),
            Frames::Super(s) => s.render_motion_reference(gpu, scene, subframes),
        }
    }
    fn output(&self) -> &wgpu::Texture {
        match self {
            Frames::Plain(r) => r.output(),
            Frames::Super(s) => s.output(),
        }
    }
    /// Linear HDR at the requested size, exposure not applied.
    fn hdr_pixels(&self, gpu: &Gpu) -> Result<Vec<[f32; 4]>, seafrost::gpu::GpuError> {
        match self {
            Frames::Plain(r) => seafrost::gpu::readback::read_rgba_f32(gpu, r.hdr()),
            Frames::Super(s) => s.hdr_pixels(gpu),
        }
    }
}

/// `--supersample N`: N in range, `--aa` not asked for with it, and the N× image within
/// [`limits::MAX_RENDER_PIXELS`] and [`limits::MAX_IMAGE_SIDE`].
fn check_supersample(a: &RenderArgs) -> CliResult<()> {
    let n = a.supersample;
    let max = limits::MAX_SUPERSAMPLE;
    common::check_count("supersample", n.into(), 1, max.into())?;
    if n > 1
        && a.aa
            .aa
            .is_some_and(|m| m != seafrost::post::fxaa::Antialiasing::Off)
    {
        return Err(CliError::input_msg(format!(
            "--aa with --supersample {n}: the supersampled image is the ground truth, rendered \
             without anti-aliasing"
        )));
    }
    let (w, h) = (
        u64::from(a.width) * u64::from(n),
        u64::from(a.height) * u64::from(n),
    );
    let (w, h) = (
        u32::try_from(w).unwrap_or(u32::MAX),
        u32::try_from(h).unwrap_or(u32::MAX),
    );
    limits::check_image(w, h, limits::MAX_RENDER_PIXELS)
        .map_err(|m| CliError::input_msg(format!("--supersample {n}: the {n}× image {w}x{h}: {m}")))
}

/// The N× image within the device's largest texture.
fn check_device(gpu: &Gpu, a: &RenderArgs) -> CliResult<()> {
    let n = a.supersample;
    let max = gpu.limits.max_texture_dimension_2d;
    let (w, h) = (a.width * n, a.height * n);
    if n > 1 && (w > max || h > max) {
        return Err(CliError::input_msg(format!(
            "--supersample {n}: the {n}× image {w}x{h} is larger than this device's textures \
             ({max} per side)"
        )));
    }
    Ok(())
}

pub fn run(a: &RenderArgs) -> CliResult {
    common::check_size(a.width, a.height)?;
    let kind = common::out_kind(&a.out)?;
    common::check_count("frames", a.frames, 1, limits::MAX_FRAMES)?;
    common::check_count("warmup", a.warmup.into(), 0, limits::MAX_WARMUP.into())?;
    common::check_time(a.time, a.fps)?;
    common::check_count("props", a.props.into(), 1, 64)?;
    if let Some(k) = a.motion_reference {
        common::check_count(
            "motion-reference",
            k.into(),
            1,
            limits::MAX_MOTION_REFERENCE.into(),
        )?;
    }
    check_supersample(a)?;
    a.pose.pose()?;
    let Loaded {
        mut scene,
        mut settings,
    } = common::load_scene(a.scene.as_deref(), &a.assets)?;
    a.pose.apply(&mut scene)?;
    seafrost::scene::props::multiply_props(&mut scene, a.props);
    a.aa.apply(&mut settings);
    // The output folder, before any rendering (a sequence into a new folder just works).
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| {
            CliError::runtime_msg(format!("creating the output folder {}: {e}", dir.display()))
        })?;
    }
    let gpu = common::gpu()?;
    check_device(&gpu, a)?;
    let size = (a.width, a.height);
    let mut renderer = if a.supersample > 1 {
        Frames::Super(Box::new(
            Supersampled::new(&gpu, &scene, size, settings, a.supersample)
                .map_err(common::render_error)?,
        ))
    } else {
        Frames::Plain(Box::new(
            Renderer::new(&gpu, &scene, size, settings).map_err(common::render_error)?,
        ))
    };
    let faults = super::faults::Faults::from_env()?;
    // Warm-up frames: the eye adapts as it would have in a running game.
    for i in 0..a.warmup {
        faults.before_frame(&gpu, i as u64);
        let back = (a.warmup - i) as f32 / a.fps;
        let mut input = FrameInput::from_scene(&scene, a.time - back, 0, a.fps, a.static_camera);
        if a.static_camera {
            input.camera = scene.camera_at(a.time);
            input.prev_camera = input.camera;
        }
        renderer
            .render(&gpu, &scene, &input)
            .map_err(common::render_error)?;
    }
    let bar = if a.frames > 1 && std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        let b = indicatif::ProgressBar::new(a.frames);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} frames, {eta} left")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let (w, h) = (a.width, a.height);
    for i in 0..a.frames {
        faults.before_frame(&gpu, a.warmup as u64 + i);
        let input = FrameInput::from_scene(&scene, a.time, i, a.fps, a.static_camera);
        match a.motion_reference {
            Some(k) => {
                let camera_at = |t: f32| scene.camera_at(if a.static_camera { a.time } else { t });
                let shutter = renderer.renderer().settings.camera_blur.shutter;
                let subframes = seafrost::post::motion_blur::reference::subframes(
                    &input, k, shutter, camera_at,
                );
                renderer.render_motion_reference(&gpu, &scene, &subframes)
            }
            None => renderer.render(&gpu, &scene, &input),
        }
        .map_err(common::render_error)?;
        let path = common::sequence_path(&a.out, i, a.frames);
        match kind {
            OutKind::Png => {
                let px = seafrost::gpu::readback::read_rgba8(&gpu, renderer.output())
                    .map_err(common::gpu_error)?;
                common::write_png(&path, w, h, &px)?;
            }
            OutKind::Exr => {
                let exposure = renderer
                    .renderer()
                    .current_exposure(&gpu)
                    .map_err(common::gpu_error)?;
                let mut px = renderer.hdr_pixels(&gpu).map_err(common::gpu_error)?;
                for p in &mut px {
                    for c in &mut p[..3] {
                        *c *= exposure;
                    }
                    p[3] = 1.0;
                }
                common::write_exr(&path, w, h, &px)?;
            }
        }
        gpu.check_errors().map_err(common::gpu_error)?;
        if let Some(b) = &bar {
            b.inc(1);
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    Ok(())
}
