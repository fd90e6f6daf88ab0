//! The viewer as artists use it, driven headlessly under Xvfb (`seafrost view --time T --pause
//! --frames N --screenshot OUT.png`): its paused 3D view against `seafrost render`, hot reload of
//! a look, and a broken look that keeps the last good picture.
//!
//! Each test needs `xvfb-run` (Debian/Ubuntu package `xvfb`); without it, it says it was skipped
//! and passes, as the other window tests do.

use super::view_cli::{on_path, output_within};
use std::io::BufRead;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

fn out_dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn xvfb() -> Option<Command> {
    if !on_path("xvfb-run") {
        eprintln!("skipped: `xvfb-run` is not on PATH (Debian/Ubuntu: apt-get install xvfb)");
        return None;
    }
    let mut c = Command::new("xvfb-run");
    c.args(["-a", "-s", "-screen 0 1280x720x24"])
        .arg(env!("CARGO_BIN_EXE_seafrost"));
    Some(c)
}

fn rgb(path: &Path) -> (u32, u32, Vec<u8>) {
    let img = image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8();
    (img.width(), img.height(), img.into_raw())
}

/// Mean FLIP error of `test` against `reference`, and the fraction of pixels over 0.1.
fn flip_stats(reference: &Path, test: &Path) -> (f32, f32) {
    let (w, h, r) = rgb(reference);
    let (tw, th, t) = rgb(test);
    assert_eq!(
        (w, h),
        (tw, th),
        "{} vs {}",
        reference.display(),
        test.display()
    );
    let map = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, &r),
        nv_flip::FlipImageRgb8::with_data(w, h, &t),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    let v = map.to_vec();
    let over = v.iter().filter(|&&e| e > 0.1).count() as f32 / v.len() as f32;
    (v.iter().sum::<f32>() / v.len() as f32, over)
}

/// Mean chroma (max − min channel) of an image, 0..255: 0 for a grey picture.
fn mean_chroma(path: &Path) -> f64 {
    let (_, _, px) = rgb(path);
    let n = px.len() / 3;
    px.chunks_exact(3)
        .map(|p| f64::from(p.iter().max().unwrap() - p.iter().min().unwrap()))
        .sum::<f64>()
        / n as f64
}

/// A small scene of coloured boxes on a ground, graded by `look.toml` beside it.
fn write_scene(dir: &Path, look: &str) -> PathBuf {
    let scene = dir.join("boxes.toml");
    std::fs::write(
        &scene,
        r#"name = "boxes"

[sun]
time_of_day = 14.0
hours_per_second = 0.0

[camera]
fov_y_deg = 50.0
near = 0.1
far = 200.0
duration = 10.0
keys = [
  { position = [0.0, 3.0, 9.0], target = [0.0, 0.8, 0.0] },
  { position = [4.0, 3.0, 8.0], target = [0.0, 0.8, 0.0] },
]

[sea]
enabled = false

[render]
exposure = { auto = false }

[grade]
look = "look.toml"

[[meshes]]
name = "ground"
box = { size = [20.0, 0.2, 20.0] }

[[meshes]]
name = "cube"
box = { size = [1.5, 1.5, 1.5] }

[[materials]]
name = "grass"
base_color = [0.2, 0.5, 0.15]

[[materials]]
name = "red"
base_color = [0.8, 0.05, 0.03]

[[materials]]
name = "blue"
base_color = [0.05, 0.15, 0.8]

[[objects]]
name = "ground"
mesh = "ground"
material = "grass"
translation = [0.0, -0.1, 0.0]

[[objects]]
name = "a"
mesh = "cube"
material = "red"
translation = [-1.2, 0.75, 0.0]

[[objects]]
name = "b"
mesh = "cube"
material = "blue"
translation = [1.2, 0.75, 0.0]
"#,
    )
    .unwrap();
    std::fs::write(dir.join("look.toml"), look).unwrap();
    scene
}

const WARM_LOOK: &str = "[adjust]\nsaturation = 1.3\ncontrast = 1.1\n";

/// `seafrost view SCENE --pause --frames N --screenshot OUT` at 640×360 (and the window with
/// its panel to `window`), after writing `change` into `look.toml` once the first frame is on
/// the screen (`--expect-reloads 1`: the run waits for the reload). Returns stderr.
fn view_with_reload(
    scene: &Path,
    shot: &Path,
    window: &Path,
    change: Option<&str>,
) -> Option<String> {
    let mut cmd = xvfb()?;
    cmd.args(["view"])
        .arg(scene)
        .args([
            "--width", "640", "--height", "360", "--time", "1", "--pause",
        ])
        .args(["--frames", "6", "--screenshot"])
        .arg(shot)
        .arg("--window-screenshot")
        .arg(window);
    if change.is_some() {
        cmd.args(["--expect-reloads", "1"]);
    }
    let Some(change) = change else {
        let o = output_within(cmd, Duration::from_secs(600));
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(0), "stderr:\n{err}");
        return Some(err);
    };
    let mut child = cmd
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    let (tx, rx) = mpsc::channel();
    let stderr = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut all = String::new();
        for line in std::io::BufReader::new(stderr)
            .lines()
            .map_while(Result::ok)
        {
            let _ = tx.send(line.clone());
            all.push_str(&line);
            all.push('\n');
        }
        all
    });
    let start = Instant::now();
    loop {
        match rx.recv_timeout(Duration::from_secs(1)) {
            Ok(l) if l.contains("first frame presented") => break,
            Ok(_) => {}
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        }
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no first frame within 5 minutes"
        );
    }
    // As an editor saves: a new file renamed over the old one.
    let look = scene.parent().unwrap().join("look.toml");
    let tmp = scene.parent().unwrap().join(".look.toml.new");
    std::fs::write(&tmp, change).unwrap();
    std::fs::rename(&tmp, &look).unwrap();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(600) {
            let _ = child.kill();
            panic!("view did not exit within 10 minutes");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let err = reader.join().unwrap();
    assert_eq!(status.code(), Some(0), "stderr:\n{err}");
    assert!(!err.contains("panicked"), "{err}");
    Some(err)
}

/// A paused viewer frame is what `seafrost render` renders at that time and size: the viewer's
/// motion follows the nominal frame rate (30 fps, as `render --fps 30`), not its wall clock.
///
/// `render --warmup 0`: a paused viewer has no history, so its eye adaptation starts at the
/// frame's own target, as `render`'s first frame does; with `render`'s default 8 warm-up frames
/// along the camera path the exposure differs by half an 8-bit level (mean FLIP 0.027).
/// Thresholds: the image tests' (mean FLIP 0.02, at most 0.2 % of the pixels over 0.1).
#[test]
fn a_paused_view_matches_render() {
    let Some(mut cmd) = xvfb() else { return };
    let d = out_dir("view_matches_render");
    let shot = d.join("view.png");
    cmd.args(["view", "@courtyard", "--width", "320", "--height", "180"])
        .args(["--time", "2.5", "--pause", "--frames", "10", "--screenshot"])
        .arg(&shot);
    let o = output_within(cmd, Duration::from_secs(600));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "stderr:\n{err}");
    let render = d.join("render.png");
    let o = Command::new(env!("CARGO_BIN_EXE_seafrost"))
        .args(["render", "@courtyard", "--width", "320", "--height", "180"])
        .args(["--time", "2.5", "--warmup", "0", "--out"])
        .arg(&render)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (e, over) = flip_stats(&render, &shot);
    eprintln!(
        "paused view vs render: mean FLIP {e:.4}, {:.3} % over 0.1",
        over * 100.0
    );
    assert!(
        e < 0.02 && over <= 0.002,
        "mean FLIP {e:.4}, {over} over 0.1"
    );
}

/// Rewriting the scene's look while the viewer runs changes the picture, without a restart:
/// the new look takes saturation to 0, so the 3D view turns grey.
#[test]
fn a_hot_reloaded_look_changes_the_view() {
    let d = out_dir("view_reload_look");
    let scene = write_scene(&d, WARM_LOOK);
    let (before, window) = (d.join("before.png"), d.join("window.png"));
    let Some(_) = view_with_reload(&scene, &before, &window, None) else {
        return;
    };
    let after = d.join("after.png");
    let err = view_with_reload(
        &scene,
        &after,
        &window,
        Some("[adjust]\nsaturation = 0.0\n"),
    )
    .unwrap();
    assert!(err.contains("seafrost: reloaded the looks of"), "{err}");
    let (cb, ca) = (mean_chroma(&before), mean_chroma(&after));
    eprintln!("mean chroma before {cb:.1}, after {ca:.1}");
    assert!(cb > 20.0, "the warm look is colourful: {cb:.1}");
    assert!(ca < 2.0, "after the reload the view is grey: {ca:.1}");
}

/// A look that stops parsing while the viewer runs: the viewer says where (file:line:column),
/// in the panel and on stderr, and keeps the last good picture.
#[test]
fn a_broken_look_keeps_the_last_good_picture() {
    let d = out_dir("view_broken_look");
    let scene = write_scene(&d, WARM_LOOK);
    let (good, good_window) = (d.join("good.png"), d.join("good_window.png"));
    let Some(_) = view_with_reload(&scene, &good, &good_window, None) else {
        return;
    };
    let (kept, window) = (d.join("kept.png"), d.join("window.png"));
    let err = view_with_reload(
        &scene,
        &kept,
        &window,
        Some("[adjust]\nsaturation = \"very\"\n"),
    )
    .unwrap();
    let look = d.join("look.toml");
    let place = format!("{}: line 2, column 14", look.display());
    assert!(
        err.contains("reload failed, kept the last good state") && err.contains(&place),
        "expected the error at {place}:\n{err}"
    );
    let (e, _) = flip_stats(&good, &kept);
    assert!(e < 0.005, "the last good picture stays: mean FLIP {e:.4}");
    // The panel shows the message in its warning colour (255, 120, 80), which the panel of a
    // run without an error does not contain.
    let warm = |p: &Path| {
        let (w, h, px) = rgb(p);
        let mut n = 0;
        for y in 0..h {
            for x in 0..(w / 2).min(300) {
                let i = ((y * w + x) * 3) as usize;
                let (r, g, b) = (px[i] as i32, px[i + 1] as i32, px[i + 2] as i32);
                if r > 200 && (90..160).contains(&g) && b < 120 {
                    n += 1;
                }
            }
        }
        n
    };
    let (with, without) = (warm(&window), warm(&good_window));
    assert!(
        with > 20 && without == 0,
        "warning-coloured pixels in the panel: {with} with the error, {without} without"
    );
}

/// `--compare ungraded --scopes`: left of the divider the graded frame (this look is grey),
/// right of it the same frame before grading (colourful), and the scopes window in the
/// bottom-right corner (dark, where the scene there is lit). A look that does not load is bad
/// input (exit 2) before any window opens.
#[test]
fn looks_side_by_side_and_scopes() {
    let d = out_dir("view_compare");
    let scene = write_scene(&d, "[adjust]\nsaturation = 0.0\n");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_seafrost"))
        .arg("view")
        .arg(&scene)
        .args(["--compare", "no-such-look.toml", "--frames", "1"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--compare") && err.contains("no-such-look.toml"),
        "{err}"
    );
    let Some(mut cmd) = xvfb() else { return };
    let window = d.join("window.png");
    cmd.arg("view")
        .arg(&scene)
        .args([
            "--width", "960", "--height", "540", "--time", "1", "--pause",
        ])
        .args(["--compare", "ungraded", "--scopes", "--frames", "6"])
        .arg("--window-screenshot")
        .arg(&window);
    let o = output_within(cmd, Duration::from_secs(600));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "stderr:\n{err}");
    assert!(!err.contains("validation"), "{err}");
    let (w, h, px) = rgb(&window);
    assert_eq!((w, h), (960, 540));
    let region = |x0: u32, x1: u32, y0: u32, y1: u32| -> (f64, f64) {
        let (mut chroma, mut dark, mut n) = (0.0, 0.0, 0.0);
        for y in y0..y1 {
            for x in x0..x1 {
                let i = ((y * w + x) * 3) as usize;
                let p = &px[i..i + 3];
                chroma += f64::from(p.iter().max().unwrap() - p.iter().min().unwrap());
                dark += f64::from(u8::from(p.iter().all(|&c| c < 40)));
                n += 1.0;
            }
        }
        (chroma / n, dark / n)
    };
    // The divider is at the middle (x = 480); the panel covers the left ~370 pixels.
    let (a, _) = region(400, 470, 200, 330);
    let (b, _) = region(490, 560, 200, 330);
    eprintln!("mean chroma: A {a:.1}, B {b:.1}");
    assert!(a < 3.0, "A (graded, saturation 0) is grey: {a:.1}");
    assert!(b > 15.0, "B (ungraded) is in colour: {b:.1}");
    let (_, dark) = region(w - 150, w - 40, h - 110, h - 30);
    assert!(
        dark > 0.6,
        "the scopes window covers the corner: {dark:.2} dark"
    );
}
