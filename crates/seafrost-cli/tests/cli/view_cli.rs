//! `seafrost view` from the outside: bad input, no display, and a real window under Xvfb.
//!
//! The window test needs `xvfb-run` (Debian/Ubuntu package `xvfb`). Without it, it prints that
//! it was skipped and why, and passes. It renders with whatever `WGPU_BACKEND` the suite runs
//! under (lavapipe presents to X11 surfaces; llvmpipe GL does too).

use crate::support::{out_dir, seafrost};
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn assert_exit(o: &Output, code: i32, stderr_has: &str, what: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "{what}: stderr:\n{err}");
    assert!(
        err.contains(stderr_has),
        "{what}: expected '{stderr_has}' in stderr:\n{err}"
    );
    assert!(!err.contains("panicked"), "{what} panicked:\n{err}");
}

#[test]
fn bad_scene_exits_2() {
    let dir = out_dir("view_bad_scene");
    let missing = dir.join("no-such-scene.toml");
    let o = seafrost()
        .arg("view")
        .arg(&missing)
        .output()
        .expect("run seafrost");
    assert_exit(&o, 2, "no-such-scene.toml", "view with a missing scene");

    let broken = dir.join("broken.toml");
    std::fs::write(&broken, "[[objects]\nname = \n").unwrap();
    let o = seafrost()
        .arg("view")
        .arg(&broken)
        .output()
        .expect("run seafrost");
    assert_exit(&o, 2, "broken.toml", "view with a broken scene");
}

#[test]
fn bad_flags_exit_2() {
    let o = seafrost()
        .args(["view", "@courtyard", "--frames", "0"])
        .output()
        .unwrap();
    assert_exit(&o, 2, "--frames", "view --frames 0");
    let o = seafrost()
        .args(["view", "@courtyard", "--width", "0"])
        .output()
        .unwrap();
    assert_exit(&o, 2, "--width", "view --width 0");
    let o = seafrost()
        .args([
            "view",
            "@courtyard",
            "--frames",
            "1",
            "--screenshot",
            "x.jpg",
        ])
        .output()
        .unwrap();
    assert_exit(&o, 2, "png", "view --screenshot x.jpg");
}

/// With no display at all, one clear line and exit 1 (before any GPU work).
#[cfg(target_os = "linux")]
#[test]
fn no_display_exits_1() {
    let o = seafrost()
        .args(["view", "@courtyard", "--frames", "1"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .expect("run seafrost");
    assert_exit(&o, 1, "cannot open a window", "view without a display");
    let err = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("seafrost: error"))
        .collect();
    assert_eq!(lines.len(), 1, "one error line expected:\n{err}");
}

pub(crate) fn on_path(exe: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join(exe).is_file()))
}

/// Run `cmd`, killing it after `limit`.
pub(crate) fn output_within(mut cmd: Command, limit: Duration) -> Output {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    let start = Instant::now();
    loop {
        if child.try_wait().expect("wait").is_some() {
            return child.wait_with_output().expect("output");
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let o = child.wait_with_output().expect("output");
            panic!(
                "timed out after {limit:?}; stderr:\n{}",
                String::from_utf8_lossy(&o.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// Open a real window on a virtual X server, render frames with the panel and the overlay, and
/// check the screenshot holds both the panel and the scene.
///
/// `seafrost view @courtyard --frames N --window-screenshot PATH` under
/// `xvfb-run -s "-screen 0 1280x720x24"`, at 640×360 and 10 frames to keep the software
/// rasteriser's time down (the panel and overlay settle after 2–3 frames).
#[test]
fn window_renders_under_xvfb() {
    if !on_path("xvfb-run") {
        eprintln!(
            "skipped window_renders_under_xvfb: `xvfb-run` is not on PATH (Debian/Ubuntu: apt-get install xvfb)"
        );
        return;
    }
    let shot = out_dir("view_xvfb").join("view.png");
    let _ = std::fs::remove_file(&shot);
    let mut cmd = Command::new("xvfb-run");
    cmd.args(["-a", "-s", "-screen 0 1280x720x24"])
        .arg(env!("CARGO_BIN_EXE_seafrost"))
        .args([
            "view",
            "@courtyard",
            "--width",
            "640",
            "--height",
            "360",
            "--frames",
            "10",
            "--window-screenshot",
        ])
        .arg(&shot);
    let o = output_within(cmd, Duration::from_secs(600));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(
        o.status.code(),
        Some(0),
        "seafrost view under xvfb-run failed; stderr:\n{err}"
    );
    assert!(!err.contains("panicked"), "panicked:\n{err}");
    check_screenshot(&shot);
}

/// The viewer goes on through what a driver and a window system do to it
/// (`SEAFROST_FAULTS`, see `docs/RELIABILITY.md`): its device is destroyed at redraw 3 and
/// re-made; its surface reads as lost at redraw 6 and outdated at 8; the window reads 0×0 (as a
/// minimised window on Windows) for 30 redraws from 10; and for the first 24 redraws the window
/// is asked for a new size every time, from 1×1 to 1000×700, before going back to 640×360. It
/// must present all its frames, say once that it re-made the device, and end on a whole
/// 640×360 picture of the scene with its panel.
#[test]
fn window_survives_device_loss_lost_surfaces_and_resize_storms() {
    if !on_path("xvfb-run") {
        eprintln!("skipped: `xvfb-run` is not on PATH (Debian/Ubuntu: apt-get install xvfb)");
        return;
    }
    let shot = out_dir("view_faults").join("view.png");
    let _ = std::fs::remove_file(&shot);
    let mut cmd = Command::new("xvfb-run");
    cmd.args(["-a", "-s", "-screen 0 1280x720x24"])
        .env(
            "SEAFROST_FAULTS",
            "lose-device@3,lose-surface@6,outdated@8,zero-size@10,resize-storm",
        )
        .arg(env!("CARGO_BIN_EXE_seafrost"))
        .args(["view", "@courtyard", "--width", "640", "--height", "360"])
        .args(["--frames", "45", "--window-screenshot"])
        .arg(&shot);
    let o = output_within(cmd, Duration::from_secs(600));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "stderr:\n{err}");
    assert!(!err.contains("panicked"), "panicked:\n{err}");
    assert_eq!(
        err.matches("the GPU device was lost (the device was destroyed); re-creating it")
            .count(),
        1,
        "{err}"
    );
    assert!(!err.contains("validation"), "{err}");
    check_screenshot(&shot);
}

/// A malformed `SEAFROST_FAULTS` is bad input, like any other.
#[test]
fn malformed_faults_are_bad_input() {
    let o = Command::new(env!("CARGO_BIN_EXE_seafrost"))
        .env("SEAFROST_FAULTS", "lose-device@soon")
        .args(["render", "@courtyard", "--out", "/tmp/seafrost-never.png"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("SEAFROST_FAULTS: 'lose-device@soon'"), "{err}");
}

fn check_screenshot(path: &Path) {
    let len = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    assert!(len > 0, "{}: screenshot missing or empty", path.display());
    let img = image::open(path).expect("screenshot decodes").to_rgba8();
    assert_eq!(
        img.dimensions(),
        (640, 360),
        "screenshot size (window size at scale 1)"
    );
    // The panel is on the left (egui's dark grey); the scene to its right, below the overlay.
    let stats = |x0: u32, x1: u32, y0: u32, y1: u32| {
        let mut sum = [0f64; 3];
        let mut lum_min = 255f64;
        let mut lum_max = 0f64;
        let mut n = 0f64;
        for y in y0..y1 {
            for x in x0..x1 {
                let p = img.get_pixel(x, y).0;
                for c in 0..3 {
                    sum[c] += p[c] as f64;
                }
                let l = (p[0] as f64 + p[1] as f64 + p[2] as f64) / 3.0;
                lum_min = lum_min.min(l);
                lum_max = lum_max.max(l);
                n += 1.0;
            }
        }
        ([sum[0] / n, sum[1] / n, sum[2] / n], lum_max - lum_min)
    };
    let (panel_mean, panel_range) = stats(0, 250, 0, 360);
    let (scene_mean, scene_range) = stats(360, 640, 300, 360);
    // Panel: dark, with text (contrast).
    assert!(
        panel_mean.iter().all(|&c| c < 90.0),
        "panel region should be dark: {panel_mean:?}"
    );
    assert!(
        panel_range > 100.0,
        "panel region should contain text/widgets (range {panel_range})"
    );
    // Scene: the lit ground below the overlay, much brighter than the panel, not one flat colour.
    let scene_lum = scene_mean.iter().sum::<f64>() / 3.0;
    let panel_lum = panel_mean.iter().sum::<f64>() / 3.0;
    assert!(
        scene_lum > 60.0,
        "scene region should be lit: {scene_mean:?}"
    );
    assert!(
        scene_lum - panel_lum > 40.0,
        "scene region should differ from the panel: {scene_mean:?} vs {panel_mean:?}"
    );
    assert!(
        scene_range > 2.0,
        "scene region should not be one flat colour (range {scene_range})"
    );
}
