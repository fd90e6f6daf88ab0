//! Pieces shared by the commands: scene loading, GPU setup, size checks, image writing.

use crate::error::{CliError, CliResult};
use anyhow::Context;
use seafrost::gpu::{Gpu, GpuError};
use seafrost::scene::SceneError;
use seafrost::scene_file::Loaded;
use std::path::{Path, PathBuf};

/// Largest image side the commands accept (the renderer also checks the adapter's limit).
pub const MAX_SIDE: u32 = 16384;

/// The embedded island, a built-in test scene (`@courtyard`), or a TOML scene file, with the
/// render settings it gives (the defaults for the test scenes).
pub fn load_scene(path: Option<&Path>) -> CliResult<Loaded> {
    let test_scene = |scene| Loaded {
        scene,
        settings: Default::default(),
    };
    match path {
        None => Ok(seafrost::scene_file::island::island()),
        Some(p) if p.to_str() == Some("@island") => Ok(seafrost::scene_file::island::island()),
        Some(p) if p.to_str() == Some("@courtyard") => {
            Ok(test_scene(seafrost::testbed::courtyard(9)))
        }
        Some(p) if p.to_str() == Some("@harbour") => Ok(test_scene(seafrost::testbed::harbour())),
        Some(p) => seafrost::scene_file::load_scene(p).map_err(|e| match e {
            SceneError::Io { .. }
            | SceneError::Parse { .. }
            | SceneError::Gltf { .. }
            | SceneError::Invalid(_) => CliError::input(e),
        }),
    }
}

/// A headless GPU, or exit 1 with one line saying what to install.
pub fn gpu() -> CliResult<Gpu> {
    Gpu::headless().map_err(gpu_error)
}

pub fn gpu_error(e: GpuError) -> CliError {
    CliError::runtime(e)
}

pub fn render_error(e: seafrost::render::RenderError) -> CliError {
    use seafrost::render::RenderError as R;
    match e {
        R::Size(..) | R::Settings(_) | R::Scene(_) | R::UnknownPass(_) => CliError::input(e),
        R::Gpu(g) => gpu_error(g),
    }
}

/// Validate a requested image size.
pub fn check_size(w: u32, h: u32) -> CliResult<()> {
    if w == 0 || h == 0 || w > MAX_SIDE || h > MAX_SIDE {
        return Err(CliError::input_msg(format!(
            "--width/--height must be in 1..={MAX_SIDE}, got {w}x{h}"
        )));
    }
    Ok(())
}

/// `STEM.0001.ext` for frame 1 of a sequence, or the path itself for a single frame.
pub fn sequence_path(out: &Path, index: u64, count: u64) -> PathBuf {
    if count <= 1 {
        return out.to_path_buf();
    }
    let stem = out.file_stem().and_then(|s| s.to_str()).unwrap_or("frame");
    let ext = out.extension().and_then(|s| s.to_str()).unwrap_or("png");
    out.with_file_name(format!("{stem}.{index:04}.{ext}"))
}

/// What to write, judged by the file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutKind {
    Png,
    Exr,
}

pub fn out_kind(out: &Path) -> CliResult<OutKind> {
    match out
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
    {
        Some(e) if e == "png" => Ok(OutKind::Png),
        Some(e) if e == "exr" => Ok(OutKind::Exr),
        _ => Err(CliError::input_msg(format!(
            "{}: output must end in .png or .exr",
            out.display()
        ))),
    }
}

/// Write RGBA8 pixels as PNG.
pub fn write_png(path: &Path, w: u32, h: u32, rgba: &[u8]) -> CliResult<()> {
    image::save_buffer(path, rgba, w, h, image::ExtendedColorType::Rgba8)
        .with_context(|| format!("writing {}", path.display()))
        .map_err(CliError::runtime)
}

/// Write linear RGBA float pixels as a float32 OpenEXR (scanline, ZIP compression).
pub fn write_exr(path: &Path, w: u32, h: u32, rgba: &[[f32; 4]]) -> CliResult<()> {
    use exr::prelude::*;
    let get = |p: Vec2<usize>| {
        let c = rgba[p.y() * w as usize + p.x()];
        (c[0], c[1], c[2], c[3])
    };
    let layer = Layer::new(
        (w as usize, h as usize),
        LayerAttributes::named("rgba"),
        Encoding::SMALL_LOSSLESS,
        SpecificChannels::rgba(get),
    );
    Image::from_layer(layer)
        .write()
        .to_file(path)
        .with_context(|| format!("writing {}", path.display()))
        .map_err(CliError::runtime)
}
