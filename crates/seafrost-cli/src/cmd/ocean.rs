//! `seafrost ocean`: simulate the CPU ocean (seafrost-ocean) and write each frame as a
//! float32 OpenEXR.
//!
//! Channels R, G, B = displacement x, height, displacement z in metres; A = the Jacobian J
//! (J < 1 compressed, J < 0 folded: foam). Pixel column i is world x = i·L/N and row j is
//! world z = j·L/N (row 0 is the first scanline, at the top of the data window, as in
//! OpenEXR), over one periodic patch. Scanline blocks, ZIP (16 lines) lossless compression,
//! one layer, data window (0,0)–(N−1,N−1), pixel aspect 1; the simulation parameters are
//! stored as custom header attributes (`seafrost.*`). With F > 1 frames the files are
//! `STEM.0000.exr`, `STEM.0001.exr`, … at times T, T+DT, …

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::ValueEnum;
use exr::prelude::*;
use seafrost_ocean::{
    Cutoff, Ocean, OceanError, OceanFrame, OceanParams, PHILLIPS_PM_AMPLITUDE, Spectrum, Spreading,
};

use crate::error::{CliError, CliResult};

/// Largest frame count accepted.
const MAX_FRAMES: u32 = 100_000;

/// The spectrum family.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SpectrumArg {
    /// Tessendorf's Phillips spectrum
    Phillips,
    /// JONSWAP (fetch-limited, deep water)
    Jonswap,
    /// TMA (JONSWAP with finite-depth attenuation; needs --depth)
    Tma,
}

/// The directional spreading of JONSWAP/TMA.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SpreadingArg {
    /// Donelan–Banner sech² (default)
    DonelanBanner,
    /// Mitsuyasu cos-2s (uses --swell)
    Mitsuyasu,
    /// Hasselmann cos-2s (uses --swell)
    Hasselmann,
    /// (2/π)·cos²θ, downwind half only
    PositiveCos2,
}

/// Simulate the CPU ocean and write displacement/J as float32 OpenEXR.
#[derive(clap::Args, Debug)]
pub struct OceanArgs {
    /// Grid size N (a power of two, 16..=1024)
    #[arg(long, default_value_t = 64, allow_negative_numbers = true)]
    pub size: usize,
    /// Patch size L in metres
    #[arg(long, default_value_t = 128.0, allow_negative_numbers = true)]
    pub patch: f64,
    /// Wind speed V in m/s (0 = flat sea)
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub wind_speed: f64,
    /// Wind direction "X,Z" (any non-zero length)
    #[arg(long, default_value = "1,0", allow_hyphen_values = true)]
    pub wind_dir: String,
    /// Choppiness λ of the horizontal displacement (0 = height field only)
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub choppiness: f64,
    /// Spectrum
    #[arg(long, value_enum, default_value_t = SpectrumArg::Phillips)]
    pub spectrum: SpectrumArg,
    /// Small-wave cutoff l in metres: the spectrum is multiplied by exp(-k²l²); 0 = off.
    /// Default: L/(π·N), a third of a texel
    #[arg(long, allow_negative_numbers = true)]
    pub cutoff: Option<f64>,
    /// Water depth D in metres (default: deep water); required by --spectrum tma
    #[arg(long, allow_negative_numbers = true)]
    pub depth: Option<f64>,
    /// Random seed of the wave amplitudes
    #[arg(long, default_value_t = 0, allow_negative_numbers = true)]
    pub seed: u64,
    /// Time T of the first frame, seconds
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub time: f64,
    /// Number of frames F
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub frames: u32,
    /// Time step DT between frames, seconds [default: 1/30]
    #[arg(long, default_value_t = 1.0 / 30.0, hide_default_value = true, allow_negative_numbers = true)]
    pub dt: f64,
    /// Loop period in seconds: frequencies are rounded so the animation repeats
    #[arg(long, allow_negative_numbers = true)]
    pub loop_period: Option<f64>,
    /// JONSWAP/TMA fetch in metres
    #[arg(long, default_value_t = 100_000.0, allow_negative_numbers = true)]
    pub fetch: f64,
    /// JONSWAP/TMA peak enhancement γ (≥ 1)
    #[arg(long, default_value_t = 3.3, allow_negative_numbers = true)]
    pub gamma: f64,
    /// JONSWAP/TMA directional spreading
    #[arg(long, value_enum, default_value_t = SpreadingArg::DonelanBanner)]
    pub spreading: SpreadingArg,
    /// Horvath's swell ξ ≥ 0 for the cos-2s spreadings
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub swell: f64,
    /// Phillips amplitude A [default: 0.00175, which gives the Pierson–Moskowitz wave height
    /// H_s = 0.21·V²/g]
    #[arg(
        long,
        default_value_t = PHILLIPS_PM_AMPLITUDE,
        hide_default_value = true,
        allow_negative_numbers = true
    )]
    pub amplitude: f64,
    /// Phillips: factor in [0, 1] for waves against the wind (1 = none suppressed)
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub against_wind: f64,
    /// Worker threads (default: all cores); the output does not depend on it
    #[arg(long, allow_negative_numbers = true)]
    pub threads: Option<usize>,
    /// Output path, PATH.exr (with --frames > 1: PATH.0000.exr, PATH.0001.exr, ...)
    #[arg(long)]
    pub out: PathBuf,
}

/// The CLI flag of a library parameter name, for error messages.
fn flag_of(name: &str) -> &str {
    match name {
        "patch" => "--patch",
        "wind_speed" => "--wind-speed",
        "wind_dir" | "wind_dir.x" | "wind_dir.z" => "--wind-dir",
        "choppiness" => "--choppiness",
        "cutoff" => "--cutoff",
        "depth" => "--depth",
        "loop_period" => "--loop-period",
        "amplitude" => "--amplitude",
        "against_wind" => "--against-wind",
        "fetch" => "--fetch",
        "gamma" => "--gamma",
        "swell" => "--swell",
        other => other,
    }
}

fn describe(e: &OceanError) -> String {
    match e {
        OceanError::InvalidSize(n) => {
            format!("--size {n}: must be a power of two from 16 to 1024")
        }
        OceanError::InvalidParameter {
            name,
            value,
            requirement,
        } => format!("{} {value}: {requirement}", flag_of(name)),
        OceanError::InvalidThreads { got, max } => {
            format!("--threads {got}: must be from 1 to {max}")
        }
        OceanError::TmaNeedsDepth => "--spectrum tma needs a finite --depth (metres)".to_string(),
        other => other.to_string(),
    }
}

fn parse_wind_dir(s: &str) -> CliResult<[f64; 2]> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let bad = || CliError::input_msg(format!("--wind-dir {s:?}: expected X,Z (two numbers)"));
    if parts.len() != 2 {
        return Err(bad());
    }
    let x: f64 = parts[0].parse().map_err(|_| bad())?;
    let z: f64 = parts[1].parse().map_err(|_| bad())?;
    Ok([x, z])
}

/// Builds and validates the simulation parameters.
fn params(args: &OceanArgs) -> CliResult<OceanParams> {
    let spreading = match args.spreading {
        SpreadingArg::DonelanBanner => Spreading::DonelanBanner,
        SpreadingArg::Mitsuyasu => Spreading::Mitsuyasu { swell: args.swell },
        SpreadingArg::Hasselmann => Spreading::Hasselmann { swell: args.swell },
        SpreadingArg::PositiveCos2 => Spreading::PositiveCosSquared,
    };
    let spectrum = match args.spectrum {
        SpectrumArg::Phillips => Spectrum::Phillips {
            amplitude: args.amplitude,
            against_wind: args.against_wind,
        },
        SpectrumArg::Jonswap => Spectrum::Jonswap {
            fetch: args.fetch,
            gamma: args.gamma,
            spreading,
        },
        SpectrumArg::Tma => Spectrum::Tma {
            fetch: args.fetch,
            gamma: args.gamma,
            spreading,
        },
    };
    let threads = args.threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
            .min(seafrost_ocean::MAX_THREADS)
    });
    let cutoff = match args.cutoff {
        None => Cutoff::Auto,
        Some(0.0) => Cutoff::Off,
        Some(l) => Cutoff::Length(l),
    };
    let p = OceanParams {
        size: args.size,
        patch: args.patch,
        wind_speed: args.wind_speed,
        wind_dir: parse_wind_dir(&args.wind_dir)?,
        spectrum,
        choppiness: args.choppiness,
        cutoff,
        depth: args.depth,
        seed: args.seed,
        loop_period: args.loop_period,
        threads,
        ..OceanParams::default()
    };
    p.validate().map_err(|e| match e {
        OceanError::InvalidParameter {
            name, requirement, ..
        } if name.starts_with("wind_dir") => {
            CliError::input_msg(format!("--wind-dir {:?}: {requirement}", args.wind_dir))
        }
        e => CliError::input_msg(describe(&e)),
    })?;
    Ok(p)
}

/// The output file of frame `index` of `count`.
fn frame_path(out: &Path, index: u32, count: u32) -> PathBuf {
    if count == 1 {
        return out.to_path_buf();
    }
    let digits = (count - 1).to_string().len().max(4);
    let stem = out.with_extension("");
    let mut name = stem.into_os_string();
    name.push(format!(".{index:0digits$}.exr"));
    PathBuf::from(name)
}

fn check_args(args: &OceanArgs) -> CliResult {
    let ext_ok = args
        .out
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("exr"));
    if !ext_ok {
        return Err(CliError::input_msg(format!(
            "--out {}: the output must be a .exr file",
            args.out.display()
        )));
    }
    if args.frames == 0 || args.frames > MAX_FRAMES {
        return Err(CliError::input_msg(format!(
            "--frames {}: must be from 1 to {MAX_FRAMES}",
            args.frames
        )));
    }
    // Within these, every frame's time is finite (--dt 1e308 made the sea NaN).
    if !(args.time.is_finite() && args.time.abs() <= 1.0e9) {
        return Err(CliError::input_msg(format!(
            "--time {}: must be a time in [-1e9, 1e9] s",
            args.time
        )));
    }
    if !(args.dt.is_finite() && args.dt > 0.0 && args.dt <= 3600.0) {
        return Err(CliError::input_msg(format!(
            "--dt {}: must be a time step in (0, 3600] s",
            args.dt
        )));
    }
    Ok(())
}

/// Writes one frame as a float32 RGBA OpenEXR.
fn write_exr(path: &Path, frame: &OceanFrame, p: &OceanParams) -> anyhow::Result<()> {
    use exr::meta::attribute::{AttributeValue, Text};
    let n = frame.size();
    let data = frame.displacement_j();
    let mut attrs = LayerAttributes::named("ocean");
    attrs.software_name = Some(Text::from("seafrost ocean"));
    attrs.comments = Some(Text::from(
        "R,G,B = displacement x, height, displacement z (m); A = Jacobian J. \
         Column i = world x i*L/N, row j = world z j*L/N; periodic patch of size L.",
    ));
    let f = |v: f64| AttributeValue::F32(v as f32);
    let put = |a: &mut LayerAttributes, k: &str, v: AttributeValue| {
        a.other.insert(Text::from(k), v);
    };
    put(&mut attrs, "seafrost.patch", f(p.patch));
    put(&mut attrs, "seafrost.time", f(frame.time()));
    put(&mut attrs, "seafrost.choppiness", f(p.choppiness));
    put(&mut attrs, "seafrost.windSpeed", f(p.wind_speed));
    put(
        &mut attrs,
        "seafrost.seed",
        AttributeValue::Text(Text::from(p.seed.to_string().as_str())),
    );
    let layer = Layer::new(
        (n, n),
        attrs,
        Encoding {
            compression: Compression::ZIP16,
            blocks: Blocks::ScanLines,
            line_order: LineOrder::Increasing,
        },
        SpecificChannels::rgba(|pos: Vec2<usize>| {
            let v = data[pos.y() * n + pos.x()];
            (v[0], v[1], v[2], v[3])
        }),
    );
    let image = Image::from_layer(layer);
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write()
        .to_buffered(&mut bytes)
        .with_context(|| format!("encoding {}", path.display()))?;
    super::common::write_file(path, bytes.get_ref()).map_err(|e| anyhow::anyhow!("{e}"))
}

pub fn run(args: &OceanArgs) -> CliResult {
    check_args(args)?;
    let p = params(args)?;
    let mut ocean = Ocean::new(p.clone()).map_err(|e| CliError::input_msg(describe(&e)))?;
    for i in 0..args.frames {
        let t = args.time + args.dt * i as f64;
        let frame = ocean.step(t);
        let path = frame_path(&args.out, i, args.frames);
        write_exr(&path, frame, &p).map_err(CliError::runtime)?;
        log::info!("wrote {} (t = {t} s)", path.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_names() {
        let out = Path::new("dir/ocean.exr");
        assert_eq!(frame_path(out, 0, 1), PathBuf::from("dir/ocean.exr"));
        assert_eq!(frame_path(out, 3, 10), PathBuf::from("dir/ocean.0003.exr"));
        assert_eq!(
            frame_path(out, 12345, 20000),
            PathBuf::from("dir/ocean.12345.exr")
        );
    }

    #[test]
    fn wind_dir_parsing() {
        assert_eq!(parse_wind_dir("1,0").ok(), Some([1.0, 0.0]));
        assert_eq!(parse_wind_dir(" -0.5 , 2 ").ok(), Some([-0.5, 2.0]));
        assert!(parse_wind_dir("1").is_err());
        assert!(parse_wind_dir("a,b").is_err());
        assert!(parse_wind_dir("1,2,3").is_err());
    }
}
