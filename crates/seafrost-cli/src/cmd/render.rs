//! `seafrost render`: offline frames to PNG (tonemapped, 8-bit) or EXR (linear HDR).

use super::common::{self, OutKind};
use crate::error::{CliError, CliResult};
use seafrost::limits;
use seafrost::render::{FrameInput, Renderer};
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
    #[command(flatten)]
    pub assets: common::AssetArgs,
}

pub fn run(a: &RenderArgs) -> CliResult {
    common::check_size(a.width, a.height)?;
    let kind = common::out_kind(&a.out)?;
    common::check_count("frames", a.frames, 1, limits::MAX_FRAMES)?;
    common::check_count("warmup", a.warmup.into(), 0, limits::MAX_WARMUP.into())?;
    common::check_time(a.time, a.fps)?;
    if let Some(k) = a.motion_reference {
        common::check_count(
            "motion-reference",
            k.into(),
            1,
            limits::MAX_MOTION_REFERENCE.into(),
        )?;
    }
    let Loaded { scene, settings } = common::load_scene(a.scene.as_deref(), &a.assets)?;
    // The output folder, before any rendering (a sequence into a new folder just works).
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| {
            CliError::runtime_msg(format!("creating the output folder {}: {e}", dir.display()))
        })?;
    }
    let gpu = common::gpu()?;
    let mut renderer =
        Renderer::new(&gpu, &scene, (a.width, a.height), settings).map_err(common::render_error)?;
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
                let shutter = renderer.settings.camera_blur.shutter;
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
                let exposure = renderer.current_exposure(&gpu).map_err(common::gpu_error)?;
                let mut px = seafrost::gpu::readback::read_rgba_f32(&gpu, renderer.hdr())
                    .map_err(common::gpu_error)?;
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
