//! `seafrost bench`: render headless and report per-pass GPU time, draw calls, triangles and
//! how many frames each pass ran, plus CPU time per stage. Medians over the measured frames.
//! `--soak` runs the memory soak instead ([`super::soak`]).

use super::common;
use crate::error::{CliError, CliResult};
use seafrost::render::{FrameInput, Renderer};
use seafrost::scene_file::Loaded;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Scene file (TOML). Without it, the embedded island. `@courtyard` is a built-in test scene.
    pub scene: Option<PathBuf>,
    /// Image width [default: 1280; 64 with --soak].
    #[arg(long, allow_negative_numbers = true)]
    pub width: Option<u32>,
    /// Image height [default: 720; 36 with --soak].
    #[arg(long, allow_negative_numbers = true)]
    pub height: Option<u32>,
    /// Measured frames (after `--warmup` unmeasured ones) [default: 30; 10000 with --soak].
    #[arg(long, allow_negative_numbers = true)]
    pub frames: Option<u32>,
    #[arg(long, allow_negative_numbers = true, default_value_t = 3)]
    pub warmup: u32,
    /// Scene time of the first frame.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub time: f32,
    #[arg(long, allow_negative_numbers = true, default_value_t = 30.0)]
    pub fps: f32,
    /// Hold the camera at its start while the scene animates.
    #[arg(long)]
    pub static_camera: bool,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Memory soak: every effect on, settings changing along the way; fail (exit 1) if the RSS
    /// or wgpu's allocator report grows more than 5 % after the warm-up, or on a validation
    /// error (docs/RELIABILITY.md).
    #[arg(long, conflicts_with_all = ["json", "warmup", "static_camera", "time", "camera", "look_at"])]
    pub soak: bool,
    /// Copies of the scene's props: `--props 4` draws every still, free-standing object 4 times,
    /// turned about the scene's centre (`seafrost::scene::props`), for the scaling study of
    /// docs/PERFORMANCE.md.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
    pub props: u32,
    #[command(flatten)]
    pub pose: common::PoseArgs,
    #[command(flatten)]
    pub aa: common::AaArgs,
    #[command(flatten)]
    pub assets: common::AssetArgs,
}

/// `writeln!` into a `String` (which cannot fail).
macro_rules! outln {
    ($o:ident, $($t:tt)*) => {{
        use std::fmt::Write;
        let _ = writeln!($o, $($t)*);
    }};
}

fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

#[derive(Default)]
struct PassAcc {
    gpu: Vec<f64>,
    draws: Vec<f64>,
    tris: Vec<f64>,
    frames_run: u32,
    order: usize,
}

pub fn run(a: &BenchArgs) -> CliResult {
    let (w, h, frames) = if a.soak {
        (64, 36, 10_000)
    } else {
        (1280, 720, 30)
    };
    let (width, height) = (a.width.unwrap_or(w), a.height.unwrap_or(h));
    let frames = a.frames.unwrap_or(frames);
    common::check_size(width, height)?;
    let lim = seafrost::limits::MAX_BENCH_FRAMES;
    common::check_count("frames", frames.into(), 1, lim.into())?;
    common::check_count(
        "warmup",
        a.warmup.into(),
        0,
        seafrost::limits::MAX_WARMUP.into(),
    )?;
    common::check_time(a.time, a.fps)?;
    common::check_count("props", a.props.into(), 1, 64)?;
    a.pose.pose()?;
    if a.soak {
        return super::soak::run(&super::soak::SoakArgs {
            scene: a.scene.as_deref(),
            assets: &a.assets,
            size: (width, height),
            frames,
            fps: a.fps,
        });
    }
    let Loaded {
        mut scene,
        mut settings,
    } = common::load_scene(a.scene.as_deref(), &a.assets)?;
    a.pose.apply(&mut scene)?;
    seafrost::scene::props::multiply_props(&mut scene, a.props);
    a.aa.apply(&mut settings);
    let gpu = common::gpu()?;
    let mut renderer =
        Renderer::new(&gpu, &scene, (width, height), settings).map_err(common::render_error)?;
    let mut passes: BTreeMap<String, PassAcc> = BTreeMap::new();
    let mut cpu: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    let mut counters: BTreeMap<String, f64> = BTreeMap::new();
    // Frames in which each node of the schedule recorded nothing.
    let mut skipped: BTreeMap<String, u32> = seafrost::render::schedule::FRAME
        .iter()
        .map(|n| (n.name.to_string(), 0))
        .collect();
    let (mut cpu_frame, mut gpu_frame, mut wall_frame) = (Vec::new(), Vec::new(), Vec::new());
    // The floor: a full-screen pass that reads the HDR image once and writes it once
    // (`seafrost::gpu::floor`), measured in the same frames as the passes it is compared to.
    let floor = seafrost::gpu::floor::FloorPass::new(&gpu, (width, height));
    let mut floor_ms = Vec::new();
    let faults = super::faults::Faults::from_env()?;
    for i in 0..(a.warmup + frames) {
        faults.before_frame(&gpu, i as u64);
        let input = FrameInput::from_scene(&scene, a.time, i as u64, a.fps, a.static_camera);
        let start = Instant::now();
        renderer
            .render(&gpu, &scene, &input)
            .map_err(common::render_error)?;
        let cpu_ms = start.elapsed().as_secs_f64() * 1e3;
        renderer.finish_timings(&gpu);
        let wall_ms = start.elapsed().as_secs_f64() * 1e3;
        gpu.check_errors().map_err(common::gpu_error)?;
        if i < a.warmup {
            continue;
        }
        cpu_frame.push(cpu_ms);
        wall_frame.push(wall_ms);
        if let Some(ms) = floor.measure(&gpu) {
            floor_ms.push(ms);
        }
        gpu.check_errors().map_err(common::gpu_error)?;
        let stats = &renderer.stats;
        for p in &stats.passes {
            let n = passes.len();
            let acc = passes.entry(p.name.clone()).or_insert_with(|| PassAcc {
                order: n,
                ..Default::default()
            });
            acc.draws.push(p.draw_calls as f64);
            acc.tris.push(p.triangles as f64);
            if p.ran {
                acc.frames_run += 1;
            }
        }
        let mut gsum = 0.0;
        for (name, ms) in &renderer.gpu_times {
            if let Some(acc) = passes.get_mut(name) {
                acc.gpu.push(*ms);
            }
            gsum += ms;
        }
        if !renderer.gpu_times.is_empty() {
            gpu_frame.push(gsum);
        }
        for (name, ms) in &stats.cpu_ms {
            cpu.entry(name.clone()).or_default().push(*ms);
        }
        for (name, v) in &stats.counters {
            *counters.entry(name.clone()).or_default() += v;
        }
        for name in &stats.skipped {
            *skipped.entry(name.clone()).or_default() += 1;
        }
    }
    let mut rows: Vec<(String, PassAcc)> = passes.into_iter().collect();
    rows.sort_by_key(|r| r.1.order);
    let floor_median = median(&mut floor_ms);
    let pixels = width as f64 * height as f64;
    // A pass's GPU time as a multiple of the floor, and in ns per pixel of the frame.
    let ratio = |ms: Option<f64>| Some(ms? / floor_median.filter(|f| *f > 0.0)?);
    let per_pixel = |ms: Option<f64>| ms.map(|m| m * 1e6 / pixels);
    let adapter = gpu.summary();
    // The report is printed at once at the end, and a failed write is an error.
    let mut out = String::new();
    if a.json {
        let passes_json: Vec<serde_json::Value> = rows
            .iter_mut()
            .map(|(name, acc)| {
                let gpu_ms = median(&mut acc.gpu);
                serde_json::json!({
                    "name": name,
                    "gpu_ms": gpu_ms,
                    "floor_ratio": ratio(gpu_ms),
                    "ns_per_pixel": per_pixel(gpu_ms),
                    "draw_calls": median(&mut acc.draws).unwrap_or(0.0),
                    "triangles": median(&mut acc.tris).unwrap_or(0.0),
                    "frames_run": acc.frames_run,
                })
            })
            .collect();
        let cpu_json: serde_json::Map<String, serde_json::Value> = cpu
            .iter_mut()
            .map(|(k, v)| (k.clone(), serde_json::json!(median(v))))
            .collect();
        let report = serde_json::json!({
            "adapter": adapter,
            "scene": scene.name,
            "width": width,
            "height": height,
            "frames": frames,
            "props": a.props,
            "objects": scene.objects.len(),
            "frame_ms": {
                "cpu_median": median(&mut cpu_frame),
                "gpu_median": median(&mut gpu_frame),
                "wall_median": median(&mut wall_frame),
            },
            "floor": {
                "gpu_ms": floor_median,
                "ns_per_pixel": per_pixel(floor_median),
                "what": "a full-screen pass reading the HDR image once and writing it once",
            },
            "cpu_ms": cpu_json,
            "passes": passes_json,
            "counters": counters,
            "counters_per_frame": counters
                .iter()
                .map(|(k, v)| (k.clone(), v / frames.max(1) as f64))
                .collect::<BTreeMap<_, _>>(),
            "schedule": seafrost::render::schedule::FRAME.iter().map(|n| n.name).collect::<Vec<_>>(),
            "skipped_frames": skipped,
        });
        outln!(
            out,
            "{}",
            serde_json::to_string_pretty(&report).map_err(CliError::runtime)?
        );
    } else {
        outln!(
            out,
            "adapter: {} ({}, {}), timestamps: {}",
            adapter.name,
            adapter.backend,
            adapter.device_type,
            adapter.timestamps
        );
        outln!(
            out,
            "scene: {}, {}x{}, {} frames (+{} warm-up), {} objects (props x{})",
            scene.name,
            width,
            height,
            frames,
            a.warmup,
            scene.objects.len(),
            a.props
        );
        let f = |v: Option<f64>| v.map(|x| format!("{x:.3}")).unwrap_or_else(|| "n/a".into());
        outln!(
            out,
            "frame: cpu {} ms, gpu {} ms, wall (submit+wait) {} ms (medians)",
            f(median(&mut cpu_frame)),
            f(median(&mut gpu_frame)),
            f(median(&mut wall_frame))
        );
        outln!(
            out,
            "floor (read + write the HDR image once): gpu {} ms, {} ns/pixel",
            f(floor_median),
            f(per_pixel(floor_median))
        );
        let x = |v: Option<f64>| v.map(|x| format!("{x:.2}")).unwrap_or_else(|| "n/a".into());
        outln!(
            out,
            "{:<28} {:>10} {:>8} {:>8} {:>8} {:>12} {:>8}",
            "pass",
            "gpu ms",
            "x floor",
            "ns/px",
            "draws",
            "triangles",
            "frames"
        );
        for (name, acc) in rows.iter_mut() {
            let gpu_ms = median(&mut acc.gpu);
            outln!(
                out,
                "{:<28} {:>10} {:>8} {:>8} {:>8} {:>12} {:>8}",
                name,
                f(gpu_ms),
                x(ratio(gpu_ms)),
                x(per_pixel(gpu_ms)),
                median(&mut acc.draws).unwrap_or(0.0),
                median(&mut acc.tris).unwrap_or(0.0),
                acc.frames_run
            );
        }
        for (k, v) in cpu.iter_mut() {
            outln!(out, "cpu {:<24} {} ms", k, f(median(v)));
        }
        // Totals over the measured frames, and per frame (a live count such as
        // `particles_live` is read per frame; a sum over frames would mislead).
        for (k, v) in &counters {
            let per = v / frames.max(1) as f64;
            outln!(
                out,
                "counter {k}: {per} per frame ({v} over {frames} frames)"
            );
        }
        let never: Vec<&str> = skipped
            .iter()
            .filter(|(_, n)| **n as usize == frames as usize)
            .map(|(k, _)| k.as_str())
            .collect();
        if !never.is_empty() {
            outln!(
                out,
                "schedule nodes that recorded nothing: {}",
                never.join(", ")
            );
        }
    }
    common::print_stdout(&out)
}
