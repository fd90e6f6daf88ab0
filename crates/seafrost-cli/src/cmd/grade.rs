//! `seafrost grade`: grade any image with a look on the GPU, bake a look into a `.cube` 3D
//! LUT, or apply a `.cube` file.
//!
//! ```text
//! seafrost grade INPUT --look LOOK.toml --out OUTPUT        # grade (PNG, JPEG, EXR in)
//! seafrost grade --look LOOK.toml --export-cube FILE.cube   # bake steps 2-8 [--cube-size 33]
//! seafrost grade INPUT --lut FILE.cube --out OUTPUT         # apply a .cube (trilinear)
//! ```
//!
//! * EXR input is linear scene colour: it is tonemapped first with the renderer's tonemapper
//!   (`--tonemapper`, `--exposure` in stops), as a render would be.
//! * PNG output is 8-bit, rounded to nearest on the CPU from the pass's float output. EXR
//!   output holds the graded display values decoded back to linear with the sRGB curve, so a
//!   viewer that applies sRGB shows the same picture as the PNG (the tonemapper is not undone).
//! * Bad input (a missing or corrupt image, a bad look, a bad `.cube`, bad flags) exits 2 with
//!   a message; a GPU failure exits 1.

use super::common::{self, OutKind};
use crate::error::{CliError, CliResult};
use seafrost::gpu::Gpu;
use seafrost::limits;
use seafrost::post::grade::input::{self, GradeInput as Input, InputError, Pixels};
use seafrost::post::grade::{Cube, GradePass, Look, LookLut, cpu, stream};
use seafrost::post::tonemap::srgb_decode;
use seafrost::render::Tonemapper;
use std::path::{Path, PathBuf};

/// The renderer's tonemappers, for EXR input.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum TonemapArg {
    AcesFitted,
    Hable,
    Reinhard,
}

impl From<TonemapArg> for Tonemapper {
    fn from(t: TonemapArg) -> Tonemapper {
        match t {
            TonemapArg::AcesFitted => Tonemapper::AcesFitted,
            TonemapArg::Hable => Tonemapper::Hable,
            TonemapArg::Reinhard => Tonemapper::Reinhard,
        }
    }
}

#[derive(clap::Args, Debug)]
pub struct GradeArgs {
    /// Image to grade: PNG, JPEG, or OpenEXR (linear; tonemapped first).
    pub input: Option<PathBuf>,
    /// Look file (TOML; see docs/GRADING.md).
    #[arg(long)]
    pub look: Option<PathBuf>,
    /// A `.cube` LUT to apply (after the look's operations, when both are given).
    #[arg(long)]
    pub lut: Option<PathBuf>,
    /// Output image: `.png` (8-bit, rounded to nearest) or `.exr`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Bake the look's point-wise operations (levels to photo filter, and its LUT) into an
    /// Adobe/Resolve `.cube` 3D LUT.
    #[arg(long)]
    pub export_cube: Option<PathBuf>,
    /// Entries per side of the exported cube, 2..=256.
    #[arg(long, default_value_t = 33)]
    pub cube_size: u32,
    /// Frame index, which picks the grain pattern.
    #[arg(long, default_value_t = 0)]
    pub frame: u32,
    /// Tonemapper for EXR input.
    #[arg(long, value_enum, default_value_t = TonemapArg::AcesFitted)]
    pub tonemapper: TonemapArg,
    /// Exposure for EXR input, in stops (the colour is scaled by 2^exposure), -20..=20.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub exposure: f32,
    /// Let the look's `[lut]` file be absolute or leave the look file's folder.
    #[arg(long)]
    pub allow_any_path: bool,
    /// Where to grade: `auto` streams an 8-bit PNG into a PNG on the CPU (the CPU twin, in
    /// bands on every core) and uses the GPU for everything else; `cpu` and `gpu` force one.
    #[arg(long, value_enum, default_value_t = DeviceArg::Auto)]
    pub device: DeviceArg,
}

/// `--device`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeviceArg {
    Auto,
    Cpu,
    Gpu,
}

pub fn run(a: &GradeArgs) -> CliResult {
    check_args(a)?;
    let look = build_look(a)?;
    if let Some(path) = &a.export_cube {
        export_cube(&look, a, path)?;
    }
    if let (Some(input), Some(out)) = (&a.input, &a.out) {
        let kind = common::out_kind(out)?;
        let bytes = limits::read_file(input, limits::FileKind::Image)
            .map_err(|e| CliError::input_msg(format!("reading {}: {e}", input.display())))?;
        if kind == OutKind::Png && a.device != DeviceArg::Gpu && stream::probe_png(&bytes).is_ok() {
            return grade_png_stream(&bytes, input, out, &look, a.frame);
        }
        let img = decode_input(&bytes, input, a)?;
        let graded = if a.device == DeviceArg::Cpu {
            cpu::grade_image(
                &cpu::Image::new(img.width, img.height, img_pixels(&img)),
                &look,
                a.frame,
            )
            .pixels
        } else {
            let gpu = common::gpu()?;
            grade_on_gpu(&gpu, &img, &look, a.frame, kind)?
        };
        write_output(out, kind, &img, &graded)?;
    }
    Ok(())
}

/// The input's pixels as float RGBA (8-bit as v/255).
fn img_pixels(img: &Input) -> Vec<[f32; 4]> {
    match &img.pixels {
        Pixels::Rgba8(b) => cpu::Image::from_rgba8(img.width, img.height, b).pixels,
        Pixels::Float(p) => p.clone(),
    }
}

/// PNG in, PNG out, on the CPU in bands ([`stream::grade_png`]), written like every output.
fn grade_png_stream(bytes: &[u8], input: &Path, out: &Path, look: &Look, frame: u32) -> CliResult {
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    common::write_file_with(out, |f| {
        stream::grade_png(bytes, f, look, frame, threads)
            .map(|_| ())
            .map_err(|e| match e {
                stream::StreamError::Output(m) => {
                    CliError::runtime_msg(format!("writing {}: {m}", out.display()))
                }
                e => CliError::input_msg(format!("{}: {e}", input.display())),
            })
    })
}

fn check_args(a: &GradeArgs) -> CliResult {
    match (&a.input, &a.out) {
        (Some(_), None) => {
            return Err(CliError::input_msg(
                "grading INPUT needs --out FILE (.png or .exr)",
            ));
        }
        (None, Some(_)) => return Err(CliError::input_msg("--out needs an INPUT image to grade")),
        (None, None) if a.export_cube.is_none() => {
            return Err(CliError::input_msg(
                "nothing to do: give INPUT --look LOOK.toml --out OUT, INPUT --lut FILE.cube --out OUT, \
                 or --look LOOK.toml --export-cube FILE.cube",
            ));
        }
        _ => {}
    }
    if a.look.is_none() && a.lut.is_none() {
        return Err(CliError::input_msg(
            "give --look LOOK.toml or --lut FILE.cube (or both)",
        ));
    }
    if !(2..=256).contains(&a.cube_size) {
        return Err(CliError::input_msg(format!(
            "--cube-size must be in 2..=256, got {}",
            a.cube_size
        )));
    }
    if !(a.exposure.is_finite() && (-20.0..=20.0).contains(&a.exposure)) {
        return Err(CliError::input_msg(format!(
            "--exposure must be in -20..=20 stops, got {}",
            a.exposure
        )));
    }
    if let Some(p) = &a.export_cube
        && p.extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref()
            != Some("cube")
    {
        return Err(CliError::input_msg(format!(
            "{}: --export-cube must end in .cube",
            p.display()
        )));
    }
    Ok(())
}

/// The look from --look, with the --lut appended.
fn build_look(a: &GradeArgs) -> CliResult<Look> {
    let mut look = match &a.look {
        Some(p) => {
            let policy = if a.allow_any_path {
                seafrost::limits::PathPolicy::Anywhere
            } else {
                seafrost::limits::PathPolicy::Confined
            };
            let dir = p.parent().unwrap_or(Path::new("."));
            let assets = seafrost::limits::AssetDir::new(dir, policy);
            Look::load_in(p, &assets).map_err(|e| CliError::input(anyhow::anyhow!("{e}")))?
        }
        None => Look::default(),
    };
    if let Some(p) = &a.lut {
        if look.lut.is_some() {
            return Err(CliError::input_msg(format!(
                "{}: the look already carries a LUT ([lut]); --lut would be a second one",
                a.look.as_deref().unwrap_or(Path::new("")).display()
            )));
        }
        let cube = Cube::load(p).map_err(|e| CliError::input(anyhow::anyhow!("{e}")))?;
        look.lut = Some(LookLut {
            file: p.clone(),
            ..LookLut::from_cube(cube)
        });
    }
    Ok(look)
}

fn export_cube(look: &Look, a: &GradeArgs, path: &Path) -> CliResult {
    let skipped = look.non_pointwise();
    if !skipped.is_empty() {
        eprintln!(
            "seafrost: warning: the look uses {}, which {} not point-wise; the .cube leaves {} out",
            skipped.join(" and "),
            if skipped.len() == 1 { "is" } else { "are" },
            if skipped.len() == 1 { "it" } else { "them" },
        );
    }
    let title = a
        .look
        .as_deref()
        .or(a.lut.as_deref())
        .and_then(|p| p.file_stem())
        .map(|s| format!("seafrost {}", s.to_string_lossy()));
    let cube = cpu::bake_cube(look, a.cube_size as usize, title);
    cube.save(path)
        .map_err(|e| CliError::runtime(anyhow::anyhow!("{e}")))?;
    let n = a.cube_size;
    eprintln!("seafrost: wrote {} ({n}x{n}x{n})", path.display());
    Ok(())
}

/// Read the input image: a regular file within [`limits::FileKind::Image`]'s size limit,
/// decoded by [`input::decode`], which checks the declared size against
/// [`limits::MAX_GRADE_PIXELS`] from the header, before any pixel is decoded (a 524 KB EXR
/// may declare 65536² pixels).
fn decode_input(bytes: &[u8], path: &Path, a: &GradeArgs) -> CliResult<Input> {
    let p = path.display();
    input::decode(bytes, a.tonemapper.into(), a.exposure).map_err(|e| match e {
        InputError::Exr(e) => {
            CliError::input(anyhow::Error::new(e).context(format!("reading OpenEXR {p}")))
        }
        InputError::Format(e) => {
            CliError::input(anyhow::Error::new(e).context(format!("reading {p}")))
        }
        InputError::Decode(e) => CliError::input(
            anyhow::Error::new(e).context(format!("decoding {p} (PNG, JPEG or OpenEXR expected)")),
        ),
        InputError::Size(m) => CliError::input_msg(format!("{p}: {m}")),
    })
}

/// Grade on the GPU; the result is display-referred float RGBA.
/// The pass's target: f32 where the adapter renders to it (then the PNG rounds on the CPU),
/// else Rgba8Unorm for PNG (whose writes round to nearest: tested on lavapipe and llvmpipe)
/// or Rgba16Float for EXR (wgpu's GL backend cannot render to Rgba32Float).
/// Images whose f32 readback would exceed the adapter's buffer limit take the smaller format.
fn target_format(gpu: &Gpu, kind: OutKind, (w, h): (u32, u32)) -> CliResult<wgpu::TextureFormat> {
    let fits = |bpp: u64| {
        let row = (w as u64 * bpp).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as u64)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as u64;
        row * h as u64 <= gpu.limits.max_buffer_size
    };
    let f32_ok = gpu
        .adapter
        .get_texture_format_features(wgpu::TextureFormat::Rgba32Float)
        .allowed_usages
        .contains(wgpu::TextureUsages::RENDER_ATTACHMENT);
    let (format, bpp) = match kind {
        _ if f32_ok && fits(16) => (wgpu::TextureFormat::Rgba32Float, 16),
        OutKind::Png => (wgpu::TextureFormat::Rgba8Unorm, 4),
        OutKind::Exr => (wgpu::TextureFormat::Rgba16Float, 8),
    };
    if !fits(bpp) {
        return Err(CliError::input_msg(format!(
            "{w}x{h} is too large to read back within this adapter's buffer limit of {} MiB",
            gpu.limits.max_buffer_size >> 20
        )));
    }
    Ok(format)
}

fn grade_on_gpu(
    gpu: &Gpu,
    img: &Input,
    look: &Look,
    frame: u32,
    kind: OutKind,
) -> CliResult<Vec<[f32; 4]>> {
    let limit = gpu.limits.max_texture_dimension_2d;
    if img.width > limit || img.height > limit {
        return Err(CliError::input_msg(format!(
            "{}x{} exceeds the adapter's texture limit of {limit}",
            img.width, img.height
        )));
    }
    let (w, h) = (img.width, img.height);
    let size = wgpu::Extent3d {
        width: w,
        height: h,
        depth_or_array_layers: 1,
    };
    let (format, bytes, bpp): (_, Vec<u8>, u32) = match &img.pixels {
        Pixels::Rgba8(b) => (wgpu::TextureFormat::Rgba8Unorm, b.clone(), 4),
        Pixels::Float(p) => (
            wgpu::TextureFormat::Rgba32Float,
            p.iter().flatten().flat_map(|v| v.to_le_bytes()).collect(),
            16,
        ),
    };
    let input = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("grade input"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    gpu.queue.write_texture(
        input.as_image_copy(),
        &bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(w * bpp),
            rows_per_image: Some(h),
        },
        size,
    );
    let out_format = target_format(gpu, kind, (w, h))?;
    let output = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("grade output"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: out_format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    // The target formats chosen above are all ones the pass takes: an error here is a bug.
    let mut pass = GradePass::new(gpu, out_format).map_err(CliError::runtime)?;
    let mut enc = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("grade"),
        });
    let recorded = pass
        .record(
            gpu,
            &mut enc,
            &input.create_view(&Default::default()),
            &output.create_view(&Default::default()),
            (w, h),
            look,
            frame,
        )
        .map_err(CliError::runtime)?;
    gpu.queue.submit([enc.finish()]);
    gpu.check_errors().map_err(common::gpu_error)?;
    if !recorded {
        // The identity look: the input, untouched.
        return Ok(match &img.pixels {
            Pixels::Rgba8(b) => cpu::Image::from_rgba8(w, h, b).pixels,
            Pixels::Float(p) => p.clone(),
        });
    }
    if out_format == wgpu::TextureFormat::Rgba8Unorm {
        let bytes = seafrost::gpu::readback::read_rgba8(gpu, &output).map_err(common::gpu_error)?;
        return Ok(cpu::Image::from_rgba8(w, h, &bytes).pixels);
    }
    seafrost::gpu::readback::read_rgba_f32(gpu, &output).map_err(common::gpu_error)
}

fn write_output(out: &Path, kind: OutKind, img: &Input, px: &[[f32; 4]]) -> CliResult {
    let (w, h) = (img.width, img.height);
    match kind {
        OutKind::Png => {
            if img.has_alpha {
                let bytes: Vec<u8> = px.iter().flat_map(|p| p.map(cpu::to_u8)).collect();
                common::write_png(out, w, h, &bytes)
            } else {
                let bytes: Vec<u8> = px
                    .iter()
                    .flat_map(|p| [p[0], p[1], p[2]].map(cpu::to_u8))
                    .collect();
                common::write_png_as(out, w, h, &bytes, image::ExtendedColorType::Rgb8)
            }
        }
        OutKind::Exr => {
            let lin: Vec<[f32; 4]> = px
                .iter()
                .map(|p| {
                    [
                        srgb_decode(p[0]),
                        srgb_decode(p[1]),
                        srgb_decode(p[2]),
                        p[3],
                    ]
                })
                .collect();
            common::write_exr(out, w, h, &lin)
        }
    }
}
