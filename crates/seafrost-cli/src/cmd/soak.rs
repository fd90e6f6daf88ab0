//! `seafrost bench --soak`: render many frames with every effect on, changing settings along
//! the way, and fail if memory grows. See docs/RELIABILITY.md, "Memory and soak".
//!
//! The frames run in cycles of six phases: all effects on; bloom and sun shafts off (Hable);
//! camera and object blur and eye adaptation off, no grade (Reinhard); a 1.5× larger image,
//! frost off, one point shadow; a half-size image, no sun shafts, no point shadows; all on
//! again. The warm-up (the first third of the cycles, at least two) plays the scene's clip from
//! 0 and each later stretch as long replays it. The last phase of each cycle is measured at
//! every frame and its least values are the cycle's sample: the anonymous resident set and the
//! live C heap, both after trimming the heap ([`trim_heap`], [`heap_in_use`]), the file-backed
//! resident set (printed only), and wgpu's allocator report (`Device::generate_allocator_report`,
//! Vulkan/DX12/Metal; the GL backend has none). The run fails when a later sample is more than
//! [`LIMIT`] above the sample that ends the warm-up, or on any wgpu validation error. Why each
//! of these: docs/RELIABILITY.md, "The soak". For the RSS and the heap, "a later sample" is its
//! floor from then on ([`floors`]): the process's resident set also holds what the driver and the allocator
//! free a little later (one sample of a 300-frame run on lavapipe stood 5.2 % up and the next
//! 0.2 %), while a leak raises every later sample. wgpu's own report is exact and its largest
//! sample counts.

use super::common;
use crate::error::{CliError, CliResult};
use seafrost::render::settings::Tonemapper;
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::scene_file::Loaded;
use std::path::Path;

/// Largest growth after the warm-up (a fraction of the sample that ends it).
pub const LIMIT: f64 = 0.05;
/// Phases per cycle.
const PHASES: u32 = 6;
/// Fewest cycles of warm-up; a longer run warms up for its first third.
const WARMUP_CYCLES: u32 = 2;
/// Fewest cycles: the warm-up plus one to compare.
const MIN_CYCLES: u32 = WARMUP_CYCLES + 1;

/// Cycles of warm-up in a run of `cycles`: a third of them, at least [`WARMUP_CYCLES`].
/// Each state (settings, renderer, camera position) compiles its shader variants the first
/// time it is drawn, so memory settles over several cycles.
pub fn warmup_cycles(cycles: u32) -> u32 {
    (cycles / 3).max(WARMUP_CYCLES)
}

/// What the soak runs.
pub struct SoakArgs<'a> {
    pub scene: Option<&'a Path>,
    pub assets: &'a common::AssetArgs,
    pub size: (u32, u32),
    pub frames: u32,
    pub fps: f32,
}

/// Frames per phase for a run of `frames`: about a dozen cycles, 2..=50 frames a phase.
pub fn phase_frames(frames: u32) -> u32 {
    (frames / (PHASES * 12)).clamp(2, 50)
}

/// Memory at the end of one cycle.
#[derive(Clone, Copy, Debug)]
struct Sample {
    frame: u32,
    /// Anonymous resident set (checked).
    rss: u64,
    /// File-backed resident set (printed only).
    rss_file: u64,
    /// Live C-heap bytes ([`heap_in_use`]).
    heap: Option<u64>,
    /// wgpu's allocator report: (allocated, reserved) bytes.
    alloc: Option<(u64, u64)>,
}

/// The growth of `values` after the first (the baseline): `(largest − baseline) / baseline`,
/// with the index of the largest. 0 when nothing follows the baseline or it is 0.
pub fn growth(values: &[u64]) -> (f64, usize) {
    let Some((&base, rest)) = values.split_first() else {
        return (0.0, 0);
    };
    let (i, &max) = rest
        .iter()
        .enumerate()
        .max_by_key(|(_, v)| **v)
        .map(|(i, v)| (i + 1, v))
        .unwrap_or((0, &base));
    if base == 0 || max <= base {
        return (0.0, i);
    }
    ((max - base) as f64 / base as f64, i)
}

/// Each sample's floor from then on: `out[k]` = the least of `values[k..]` (the baseline,
/// first, is kept). A leak raises the floor; memory that is freed again by a later sample does
/// not.
pub fn floors(values: &[u64]) -> Vec<u64> {
    let mut out = values.to_vec();
    for k in (1..out.len().saturating_sub(1)).rev() {
        out[k] = out[k].min(out[k + 1]);
    }
    out
}

/// `Err` with a message when `values` (baseline first) grow more than `limit`.
pub fn check_growth(what: &str, frames: &[u32], values: &[u64], limit: f64) -> Result<f64, String> {
    let (g, i) = growth(values);
    if g > limit {
        return Err(format!(
            "{what} grew {:.1} % after the warm-up: {} at frame {} -> {} at frame {} (limit {:.0} %)",
            g * 100.0,
            mb(values[0]),
            frames[0],
            mb(values[i]),
            frames[i],
            limit * 100.0
        ));
    }
    Ok(g)
}

fn mb(bytes: u64) -> String {
    format!("{:.1} MB", bytes as f64 / 1e6)
}

/// Hand the C heap's free pages back to the kernel (glibc's `malloc_trim(0)`), so that the
/// next RSS sample counts memory in use rather than what the allocator keeps in its arenas
/// after the driver freed it (each thread's arena keeps freed pages until trimmed). A no-op
/// off glibc.
pub fn trim_heap() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim only walks glibc's own arenas; it takes no pointers from us.
    unsafe {
        libc::malloc_trim(0);
    }
}

/// Bytes the C heap has handed out and not had back (glibc's `mallinfo2`: `uordblks` in the
/// arenas plus `hblkhd` in large `mmap`ed blocks), summed over every thread's arena: the live
/// allocations of Rust, wgpu and the driver, with no fragmentation or freed-but-kept pages.
/// `None` off glibc.
pub fn heap_in_use() -> Option<u64> {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        // SAFETY: mallinfo2 returns a struct by value and takes no arguments.
        let m = unsafe { libc::mallinfo2() };
        Some((m.uordblks + m.hblkhd) as u64)
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        None
    }
}

/// This process's resident set in bytes, `(anonymous, file-backed)`, from the `RssAnon` and
/// `RssFile` lines of `/proc/self/status` (Linux 4.5+).
pub fn rss_bytes() -> Option<(u64, u64)> {
    parse_rss(&std::fs::read_to_string("/proc/self/status").ok()?)
}

/// The `RssAnon` and `RssFile` fields (kB) of a `/proc/<pid>/status` text, in bytes.
pub fn parse_rss(status: &str) -> Option<(u64, u64)> {
    let field = |name: &str| -> Option<u64> {
        let line = status.lines().find(|l| l.starts_with(name))?;
        let kb: u64 = line[name.len()..]
            .trim()
            .trim_end_matches("kB")
            .trim()
            .parse()
            .ok()?;
        Some(kb * 1024)
    };
    Some((field("RssAnon:")?, field("RssFile:")?))
}

/// Every effect on, as far as the scene has it.
fn all_on(mut s: RenderSettings) -> RenderSettings {
    s.bloom.enabled = true;
    s.sun_shafts.enabled = true;
    s.camera_blur.enabled = true;
    s.object_blur.enabled = true;
    s.exposure.auto = true;
    s.frost.enabled = true;
    s.water.enabled = true;
    s.grade.enabled = true;
    s.antialiasing.mode = seafrost::post::fxaa::Antialiasing::Fxaa;
    s
}

/// The settings of `phase` (see the module doc). None needs a new renderer: re-creating one
/// costs lavapipe a few MB that it never gives back (docs/RELIABILITY.md), which is not what
/// this soak is after.
fn phase_settings(base: &RenderSettings, phase: u32) -> RenderSettings {
    let mut s = base.clone();
    match phase {
        1 => {
            s.bloom.enabled = false;
            s.sun_shafts.enabled = false;
            s.tonemapper = Tonemapper::Hable;
        }
        2 => {
            s.camera_blur.enabled = false;
            s.object_blur.enabled = false;
            s.exposure.auto = false;
            s.grade.enabled = false;
            s.antialiasing.mode = seafrost::post::fxaa::Antialiasing::Off;
            s.tonemapper = Tonemapper::Reinhard;
        }
        3 => {
            s.frost.enabled = false;
            s.shadows.max_point_shadows = s.shadows.max_point_shadows.min(1);
        }
        4 => {
            s.sun_shafts.enabled = false;
            s.shadows.max_point_shadows = 0;
        }
        _ => {}
    }
    s
}

pub fn run(a: &SoakArgs) -> CliResult {
    let phase_len = phase_frames(a.frames);
    let cycle = phase_len * PHASES;
    if a.frames / cycle < MIN_CYCLES {
        return Err(CliError::input_msg(format!(
            "--soak needs --frames >= {} ({MIN_CYCLES} cycles of {PHASES} phases), got {}",
            MIN_CYCLES * PHASES * phase_frames(0),
            a.frames
        )));
    }
    let Loaded { scene, settings } = common::load_scene(a.scene, a.assets)?;
    let base = all_on(settings);
    base.validate().map_err(CliError::input_msg)?;
    let gpu = common::gpu()?;
    let adapter = gpu.summary();
    let warmup = warmup_cycles(a.frames / cycle);
    let big = (a.size.0 + a.size.0 / 2, a.size.1 + a.size.1 / 2);
    let small = ((a.size.0 / 2).max(1), (a.size.1 / 2).max(1));
    println!(
        "soak: {}, {}x{}, {} frames on {} ({}); cycles of {PHASES} phases x {phase_len} frames, \
         warm-up {} frames, limit +{:.0} %",
        scene.name,
        a.size.0,
        a.size.1,
        a.frames,
        adapter.name,
        adapter.backend,
        warmup * cycle,
        LIMIT * 100.0
    );
    if gpu.device.generate_allocator_report().is_none() {
        println!(
            "soak: the {} backend gives no wgpu allocator report; RSS only",
            adapter.backend
        );
    }
    let mut r = Renderer::new(&gpu, &scene, a.size, base.clone()).map_err(common::render_error)?;
    let mut samples: Vec<Sample> = Vec::new();
    let mut least: Option<(u64, u64, Option<u64>)> = None;
    // A test hook: `SEAFROST_SOAK_TEST_LEAK=BYTES` holds BYTES more of heap every frame, a
    // leak the soak must catch (`soak_cli.rs`).
    let test_leak = match std::env::var("SEAFROST_SOAK_TEST_LEAK") {
        Ok(v) => v.parse::<usize>().map_err(|_| {
            CliError::input_msg(format!(
                "SEAFROST_SOAK_TEST_LEAK: {v:?} is not a byte count"
            ))
        })?,
        Err(_) => 0,
    };
    let mut held: Vec<Vec<u8>> = Vec::new();
    for i in 0..a.frames {
        if i % phase_len == 0 {
            let phase = (i / phase_len) % PHASES;
            r.settings = phase_settings(&base, phase);
            let size = match phase {
                3 => big,
                4 => small,
                _ => a.size,
            };
            r.resize(&gpu, size).map_err(common::render_error)?;
        }
        // The warm-up plays the scene's clip from 0 (time and camera) and every later stretch
        // of the warm-up's length replays it, so memory after the warm-up is compared between
        // states the warm-up has drawn. With the clock running on, the camera reaches views
        // not seen in the warm-up, whose first draws compile shader variants for good (on
        // lavapipe the live heap of one run stepped up 8.6 MB at frame 280, 9.3 s into the
        // island's path, and stayed flat for the next 900 frames). The jump back at each
        // replay runs the simulations' restarts (wake replay, particles, floating bodies), so
        // a leak in them shows too.
        let clip = (i % (warmup * cycle)) as u64;
        let input = FrameInput::from_scene(&scene, 0.0, clip, a.fps, false);
        r.render(&gpu, &scene, &input)
            .map_err(common::render_error)?;
        r.finish_timings(&gpu);
        if test_leak > 0 {
            held.push(vec![1; test_leak]);
        }
        gpu.check_errors()
            .map_err(|e| CliError::runtime_msg(format!("soak failed at frame {}: {e}", i + 1)))?;
        // The last phase of a cycle (back on the starting settings) is measured at every
        // frame, and its least value kept: some frames end with a few MB still held that the
        // driver frees a frame later (on GL the live heap of one 300-frame run stood 265.9 MB
        // at most frames and 5 MB more at about one frame in five), while a leak raises every
        // frame's.
        if (i % cycle) / phase_len == PHASES - 1 {
            trim_heap();
            let (anon, file) = rss_bytes().ok_or_else(|| {
                CliError::runtime_msg(
                    "soak: cannot read RssAnon/RssFile from /proc/self/status (Linux only)",
                )
            })?;
            let heap = heap_in_use();
            least = Some(match least {
                None => (anon, file, heap),
                Some((a0, f0, h0)) => (
                    a0.min(anon),
                    f0.min(file),
                    h0.zip(heap).map(|(x, y)| x.min(y)),
                ),
            });
        }
        if (i + 1) % cycle == 0 {
            let rep = gpu.device.generate_allocator_report();
            let (rss, rss_file, heap) = least.take().expect("the last phase was measured");
            let s = Sample {
                frame: i + 1,
                rss,
                rss_file,
                heap,
                alloc: rep.map(|r| (r.total_allocated_bytes, r.total_reserved_bytes)),
            };
            let n = samples.len() as u32 + 1;
            let tag = if n < warmup {
                "  warm-up".to_string()
            } else if n == warmup {
                "  baseline".to_string()
            } else {
                let b = samples[warmup as usize - 1].rss;
                format!(
                    "  rss anon {:+.1} %",
                    (s.rss as f64 - b as f64) / b as f64 * 100.0
                )
            };
            let alloc = s
                .alloc
                .map(|(al, re)| format!("wgpu allocated {} reserved {}", mb(al), mb(re)))
                .unwrap_or_else(|| "wgpu allocator report n/a".into());
            println!(
                "frame {:>6}  rss anon {:>9} file {:>9}  heap {:>9}  {alloc}{tag}",
                s.frame,
                mb(s.rss),
                mb(s.rss_file),
                s.heap.map(mb).unwrap_or_else(|| "n/a".into())
            );
            samples.push(s);
        }
    }
    let after = &samples[warmup as usize - 1..];
    let frames: Vec<u32> = after.iter().map(|s| s.frame).collect();
    let mut failures = Vec::new();
    let mut report = Vec::new();
    let mut check = |what: &str, values: Vec<u64>| match check_growth(what, &frames, &values, LIMIT)
    {
        Ok(g) => report.push(format!("{what} {:+.1} %", g * 100.0)),
        Err(e) => failures.push(e),
    };
    let rss: Vec<u64> = after.iter().map(|s| s.rss).collect();
    check("rss anon (floor)", floors(&rss));
    if after.iter().all(|s| s.heap.is_some()) {
        let heap: Vec<u64> = after.iter().filter_map(|s| s.heap).collect();
        check("heap in use (floor)", floors(&heap));
    }
    if after.iter().all(|s| s.alloc.is_some()) {
        check(
            "wgpu allocated",
            after.iter().filter_map(|s| s.alloc).map(|a| a.0).collect(),
        );
        check(
            "wgpu reserved",
            after.iter().filter_map(|s| s.alloc).map(|a| a.1).collect(),
        );
    }
    if !failures.is_empty() {
        return Err(CliError::runtime_msg(format!(
            "soak failed: {}",
            failures.join("; ")
        )));
    }
    println!(
        "soak: pass: largest growth after the warm-up: {} (limit +{:.0} %), no validation errors",
        report.join(", "),
        LIMIT * 100.0
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_or_shrinking_memory_passes() {
        let frames = [600, 900, 1200, 1500];
        assert_eq!(growth(&[100, 100, 100, 100]).0, 0.0);
        assert_eq!(growth(&[100, 90, 80, 95]).0, 0.0);
        assert!(check_growth("rss", &frames, &[1000, 1010, 1040, 1049], LIMIT).is_ok());
        assert!(check_growth("rss", &frames, &[1000], LIMIT).is_ok());
    }

    #[test]
    fn growing_memory_fails() {
        // A synthetic leak of 1 % a cycle: more than 5 % after six cycles.
        let frames: Vec<u32> = (0..10).map(|i| 600 + 300 * i).collect();
        let values: Vec<u64> = (0..10).map(|i| 200_000_000 + 2_000_000 * i).collect();
        let (g, i) = growth(&values);
        assert!((g - 0.09).abs() < 1e-9, "{g}");
        assert_eq!(i, 9);
        let e = check_growth("rss", &frames, &values, LIMIT).unwrap_err();
        assert!(e.contains("rss grew 9.0 %"), "{e}");
        assert!(e.contains("frame 600") && e.contains("frame 3300"), "{e}");
        // For wgpu's report a growth that comes back down still counts: the largest sample is
        // compared.
        let spike = [100, 100, 120, 100];
        assert!(check_growth("wgpu allocated", &frames[..4], &spike, LIMIT).is_err());
        // For the RSS its floor is: a spike freed by the next sample passes, a step that
        // stays fails, and so does a rise at the last sample.
        assert_eq!(floors(&spike), vec![100, 100, 100, 100]);
        assert!(check_growth("rss (floor)", &frames[..4], &floors(&spike), LIMIT).is_ok());
        let step = [100, 100, 120, 118];
        assert!(check_growth("rss (floor)", &frames[..4], &floors(&step), LIMIT).is_err());
        let last = [100, 101, 100, 120];
        assert!(check_growth("rss (floor)", &frames[..4], &floors(&last), LIMIT).is_err());
        // A leak of 2 % a sample still fails through its floor.
        let leak: Vec<u64> = (0..10).map(|i| 200_000_000 + 4_000_000 * i).collect();
        assert!(check_growth("rss (floor)", &frames, &floors(&leak), LIMIT).is_err());
    }

    #[test]
    fn rss_is_read_from_the_status_fields() {
        let status = "Name:\tseafrost\nVmRSS:\t  377500 kB\nRssAnon:\t  300000 kB\n\
                      RssFile:\t   77000 kB\nRssShmem:\t     500 kB\n";
        assert_eq!(parse_rss(status), Some((300_000 * 1024, 77_000 * 1024)));
        assert_eq!(parse_rss("VmRSS:\t 1 kB\n"), None);
        assert_eq!(parse_rss("RssAnon:\t x kB\nRssFile:\t 1 kB\n"), None);
        // This process's own.
        let (anon, file) = rss_bytes().expect("Linux /proc/self/status");
        assert!(anon > 0 && file > 0);
    }

    #[test]
    fn phases_fit_the_run() {
        assert_eq!(phase_frames(10_000), 50);
        assert_eq!(phase_frames(300), 4);
        assert_eq!(phase_frames(10), 2);
        assert!(300 / (phase_frames(300) * PHASES) >= MIN_CYCLES);
        assert_eq!(warmup_cycles(3), 2);
        assert_eq!(warmup_cycles(12), 4);
        assert_eq!(warmup_cycles(33), 11);
    }
}
