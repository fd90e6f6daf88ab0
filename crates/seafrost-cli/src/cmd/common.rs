//! Pieces shared by the commands: scene loading, GPU setup, size and count checks, writing
//! files and standard output so that a failed write is an error.
//!
//! Every limit checked here is declared in [`seafrost::limits`].

use crate::error::{CliError, CliResult};
use anyhow::Context;
use seafrost::gpu::{Gpu, GpuError};
use seafrost::limits::{self, AssetDir, PathPolicy};
use seafrost::scene::SceneError;
use seafrost::scene_file::Loaded;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Largest image side the commands accept (the renderer also checks the adapter's limit).
pub const MAX_SIDE: u32 = limits::MAX_IMAGE_SIDE;

/// Where the files a scene names may be ([`seafrost::limits::resolve`]).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct AssetArgs {
    /// Let paths in the scene (textures, glTF files and their URIs, looks) reach anywhere
    /// inside DIR, not only inside the scene file's folder.
    #[arg(long, value_name = "DIR")]
    pub asset_root: Option<PathBuf>,
    /// Let paths in the scene be absolute or leave the scene's folder.
    #[arg(long)]
    pub allow_any_path: bool,
}

impl AssetArgs {
    /// Where the paths of the scene file at `scene` are resolved.
    fn asset_dir(&self, scene: &Path) -> CliResult<AssetDir> {
        let dir = match scene.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let policy = if self.allow_any_path {
            PathPolicy::Anywhere
        } else {
            PathPolicy::Confined
        };
        let Some(root) = &self.asset_root else {
            return Ok(AssetDir::new(&dir, policy));
        };
        // Compare real paths, so that `--asset-root .` covers `scenes/x.toml`.
        let real = |p: &Path, what: &str| {
            p.canonicalize()
                .map_err(|e| CliError::input_msg(format!("{what} {}: {e}", p.display())))
        };
        let (root, dir) = (
            real(root, "--asset-root")?,
            real(&dir, "the scene's folder")?,
        );
        if !dir.starts_with(&root) {
            return Err(CliError::input_msg(format!(
                "--asset-root {} does not hold the scene file's folder {}",
                root.display(),
                dir.display()
            )));
        }
        Ok(AssetDir { dir, root, policy })
    }
}

/// The embedded island, a built-in test scene (`@courtyard`), or a TOML scene file, with the
/// render settings it gives (the defaults for the test scenes).
pub fn load_scene(path: Option<&Path>, assets: &AssetArgs) -> CliResult<Loaded> {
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
        Some(p) => {
            seafrost::scene_file::load_scene_with(p, &assets.asset_dir(p)?).map_err(|e| match e {
                SceneError::Io { .. }
                | SceneError::Parse { .. }
                | SceneError::Gltf { .. }
                | SceneError::Invalid(_) => CliError::input(e),
            })
        }
    }
}

/// The `[grade]` looks of the scene file at `path` (for a hot reload of its looks), with the
/// errors [`load_scene`] gives for them.
pub fn load_grade(
    path: &Path,
    assets: &AssetArgs,
) -> CliResult<Option<seafrost::post::grade::LookSchedule>> {
    seafrost::scene_file::load_grade_with(path, &assets.asset_dir(path)?).map_err(|e| match e {
        SceneError::Io { .. }
        | SceneError::Parse { .. }
        | SceneError::Gltf { .. }
        | SceneError::Invalid(_) => CliError::input(e),
    })
}

/// `--aa MODE`: anti-aliasing, `off`, `fxaa` or `taa` (the planned `smaa` is refused as not
/// built yet). clap reports a bad value as a usage error (exit 2).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct AaArgs {
    /// Anti-aliasing: off, fxaa or taa (replaces the scene's `[render] antialiasing`).
    #[arg(long, value_name = "MODE", value_parser = parse_aa)]
    pub aa: Option<seafrost::post::fxaa::Antialiasing>,
}

fn parse_aa(s: &str) -> Result<seafrost::post::fxaa::Antialiasing, String> {
    seafrost::post::fxaa::Antialiasing::parse(s)
}

impl AaArgs {
    /// Apply `--aa` to the scene's settings.
    pub fn apply(&self, s: &mut seafrost::render::RenderSettings) {
        if let Some(m) = self.aa {
            s.antialiasing.mode = m;
        }
    }
}

/// `--camera X,Y,Z --look-at X,Y,Z`: a fixed camera pose instead of the scene's flight. Both
/// or neither (clap refuses one alone, exit 2); each is three finite numbers within
/// [`limits::MAX_COORDINATE`] of the origin, and the two must differ ([`PoseArgs::apply`]).
/// Looking straight up or down is allowed: the view then takes +z as its up
/// ([`seafrost::scene::CameraPose::view`]).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct PoseArgs {
    /// Hold the camera at X,Y,Z (metres) instead of flying the scene's camera path; needs
    /// --look-at. E.g. `--camera 120,-2.5,30 --look-at 110,-4,20` (`--camera=-5,2,3` for a
    /// leading minus sign).
    #[arg(
        long,
        value_name = "X,Y,Z",
        value_parser = parse_camera,
        requires = "look_at",
        allow_hyphen_values = true
    )]
    pub camera: Option<glam::Vec3>,
    /// The point the fixed camera looks at, X,Y,Z (metres); needs --camera.
    #[arg(
        long,
        value_name = "X,Y,Z",
        value_parser = parse_look_at,
        requires = "camera",
        allow_hyphen_values = true
    )]
    pub look_at: Option<glam::Vec3>,
}

fn parse_camera(s: &str) -> Result<glam::Vec3, String> {
    parse_point(s)
}

fn parse_look_at(s: &str) -> Result<glam::Vec3, String> {
    parse_point(s)
}

/// Three finite numbers `X,Y,Z` (spaces around them allowed) within ±[`limits::MAX_COORDINATE`].
pub fn parse_point(s: &str) -> Result<glam::Vec3, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!(
            "expected 3 numbers X,Y,Z separated by commas, got {} value{}",
            parts.len(),
            if parts.len() == 1 { "" } else { "s" }
        ));
    }
    let mut v = [0.0f32; 3];
    for (i, (p, out)) in parts.iter().zip(v.iter_mut()).enumerate() {
        let axis = ["X", "Y", "Z"][i];
        let x: f32 = p
            .parse()
            .map_err(|_| format!("{axis} = '{p}' is not a number"))?;
        if !x.is_finite() {
            return Err(format!("{axis} = {p} is not finite"));
        }
        let max = limits::MAX_COORDINATE;
        if x.abs() > max {
            return Err(format!("{axis} = {p} is more than {max} m from the origin"));
        }
        *out = x;
    }
    Ok(glam::Vec3::from(v))
}

impl PoseArgs {
    /// The fixed pose asked for, if any: position and target, which must differ.
    pub fn pose(&self) -> CliResult<Option<(glam::Vec3, glam::Vec3)>> {
        match (self.camera, self.look_at) {
            (Some(p), Some(t)) => {
                if p.distance(t) < 1e-4 {
                    return Err(CliError::input_msg(format!(
                        "--camera {p} and --look-at {t}: the camera must not be at the point \
                         it looks at"
                    )));
                }
                Ok(Some((p, t)))
            }
            (None, None) => Ok(None),
            // clap's `requires` refuses these before we get here.
            (Some(_), None) => Err(CliError::input_msg("--camera needs --look-at")),
            (None, Some(_)) => Err(CliError::input_msg("--look-at needs --camera")),
        }
    }

    /// Replace the scene's camera path with the fixed pose, when one is asked for (the same
    /// scene as a file whose `[camera]` has that one key).
    pub fn apply(&self, scene: &mut seafrost::scene::Scene) -> CliResult<()> {
        if let Some((p, t)) = self.pose()? {
            scene.camera.path = seafrost::scene::CameraPath::fixed(p, t);
        }
        Ok(())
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

/// Validate a requested render size against [`limits::MAX_IMAGE_SIDE`] and
/// [`limits::MAX_RENDER_PIXELS`] (the renderer also checks the adapter's texture limit).
pub fn check_size(w: u32, h: u32) -> CliResult<()> {
    limits::check_image(w, h, limits::MAX_RENDER_PIXELS)
        .map_err(|m| CliError::input_msg(format!("--width/--height: {m}")))
}

/// Check a count flag against its limit: `--NAME must be in LO..=HI, got N`.
pub fn check_count(name: &str, n: u64, lo: u64, hi: u64) -> CliResult<()> {
    if n < lo || n > hi {
        return Err(CliError::input_msg(format!(
            "--{name} must be in {lo}..={hi}, got {n}"
        )));
    }
    Ok(())
}

/// Check `--time` (finite, within [`limits::MAX_TIME`] of zero) and `--fps` (in (0, 1000]).
pub fn check_time(time: f32, fps: f32) -> CliResult<()> {
    if !(time.is_finite() && time.abs() <= limits::MAX_TIME) {
        return Err(CliError::input_msg(format!(
            "--time must be finite and within ±{} s, got {time}",
            limits::MAX_TIME
        )));
    }
    if !(fps.is_finite() && fps > 0.0 && fps <= 1000.0) {
        return Err(CliError::input_msg(format!(
            "--fps must be in (0, 1000], got {fps}"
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

/// Write RGBA8 pixels as PNG ([`write_file`]).
pub fn write_png(path: &Path, w: u32, h: u32, rgba: &[u8]) -> CliResult<()> {
    write_png_as(path, w, h, rgba, image::ExtendedColorType::Rgba8)
}

/// Write 8-bit pixels of `color` as PNG ([`write_file`]).
pub fn write_png_as(
    path: &Path,
    w: u32,
    h: u32,
    px: &[u8],
    color: image::ExtendedColorType,
) -> CliResult<()> {
    use image::ImageEncoder;
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(px, w, h, color)
        .with_context(|| format!("encoding {}", path.display()))
        .map_err(CliError::runtime)?;
    write_file(path, &png)
}

/// Write a whole file so that a failure is an error and nothing is lost.
///
/// A new or regular file is written beside itself under a temporary name, synced, and renamed
/// over the target only once every byte is on the disk: a full disk fails the command (exit 1)
/// and leaves the old file, if any, as it was, with no partial file. Anything else (a device,
/// a FIFO) is written in place, and every write and the sync are checked.
pub fn write_file(path: &Path, bytes: &[u8]) -> CliResult<()> {
    write_file_with(path, |f| {
        f.write_all(bytes)
            .map_err(|e| CliError::runtime_msg(format!("writing {}: {e}", path.display())))
    })
}

/// [`write_file`] with the contents written by `fill` (a stream): an error from `fill` (bad
/// input found half-way, a failed write) removes the temporary file and is returned as it is.
pub fn write_file_with(
    path: &Path,
    fill: impl FnOnce(&mut std::fs::File) -> CliResult<()>,
) -> CliResult<()> {
    let fail =
        |e: std::io::Error| CliError::runtime_msg(format!("writing {}: {e}", path.display()));
    let target = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
    let regular = std::fs::metadata(&target).map_or(true, |m| m.is_file());
    let write = |p: &Path| -> CliResult<()> {
        let mut f = std::fs::File::create(p).map_err(fail)?;
        fill(&mut f)?;
        f.flush().map_err(fail)?;
        match f.sync_all() {
            // Devices and pipes may not sync; their writes were checked.
            Err(e) if !regular && e.kind() == std::io::ErrorKind::InvalidInput => Ok(()),
            r => r.map_err(fail),
        }
    };
    if !regular {
        return write(&target);
    }
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = target.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let done = write(&tmp).and_then(|()| std::fs::rename(&tmp, &target).map_err(fail));
    if done.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    done
}

/// Print to standard output; a failed write (`> /dev/full`, a closed pipe) is an error.
pub fn print_stdout(text: &str) -> CliResult<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| CliError::runtime_msg(format!("writing to standard output: {e}")))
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
    let mut data = std::io::Cursor::new(Vec::new());
    Image::from_layer(layer)
        .write()
        .to_buffered(&mut data)
        .with_context(|| format!("encoding {}", path.display()))
        .map_err(CliError::runtime)?;
    write_file(path, data.get_ref())
}
