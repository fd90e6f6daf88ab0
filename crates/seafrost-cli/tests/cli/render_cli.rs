//! `seafrost render` and `seafrost bench` from the outside: exit codes and outputs.

use crate::support::{out_dir, seafrost};

fn assert_exit(args: &[&str], code: i32, stderr_has: &str) {
    let o = seafrost().args(args).output().expect("run seafrost");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(
        o.status.code(),
        Some(code),
        "seafrost {args:?}: stderr:\n{err}"
    );
    assert!(
        err.contains(stderr_has),
        "seafrost {args:?}: expected '{stderr_has}' in stderr:\n{err}"
    );
    assert!(
        !err.contains("panicked"),
        "seafrost {args:?} panicked:\n{err}"
    );
}

#[test]
fn absurd_sizes_are_bad_input() {
    let out = out_dir("sizes").join("x.png");
    let out = out.to_str().unwrap();
    assert_exit(&["render", "--width", "0", "--out", out], 2, "--width");
    assert_exit(&["render", "--width", "100000", "--out", out], 2, "--width");
    assert_exit(&["render", "--height", "0", "--out", out], 2, "--height");
    assert_exit(&["bench", "--width", "100000"], 2, "--width");
    assert_exit(&["render", "--width", "-5", "--out", out], 2, "");
}

#[test]
fn bad_flags_are_bad_input() {
    let out = out_dir("flags");
    let png = out.join("x.png");
    let png = png.to_str().unwrap();
    assert_exit(
        &["render", "--out", out.join("x.jpg").to_str().unwrap()],
        2,
        ".png or .exr",
    );
    assert_exit(&["render", "--frames", "0", "--out", png], 2, "--frames");
    assert_exit(&["render", "--fps", "0", "--out", png], 2, "--fps");
    assert_exit(&["render", "--time", "NaN", "--out", png], 2, "--time");
    assert_exit(&["render", "--bogus"], 2, "");
    assert_exit(&["bench", "--frames", "0"], 2, "--frames");
}

#[test]
fn missing_scene_file_is_bad_input() {
    let out = out_dir("missing").join("x.png");
    assert_exit(
        &[
            "render",
            "/nonexistent/scene.toml",
            "--out",
            out.to_str().unwrap(),
        ],
        2,
        "scene.toml",
    );
}

#[test]
fn renders_png_sequence_and_exr() {
    // A sequence into a folder that does not exist yet: it is created.
    let dir = out_dir("seq").join("new").join("folder");
    let _ = std::fs::remove_dir_all(&dir);
    let png = dir.join("court.png");
    let o = seafrost()
        .args([
            "render",
            "@courtyard",
            "--width",
            "96",
            "--height",
            "64",
            "--frames",
            "2",
            "--warmup",
            "0",
            "--out",
        ])
        .arg(&png)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for i in 0..2 {
        let p = dir.join(format!("court.{i:04}.png"));
        let img = image::open(&p)
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
            .to_rgba8();
        assert_eq!(img.dimensions(), (96, 64));
        // Not a blank frame: some variance across pixels.
        let lum: Vec<f32> = img.pixels().map(|p| p[1] as f32).collect();
        let mean = lum.iter().sum::<f32>() / lum.len() as f32;
        let var = lum.iter().map(|l| (l - mean).powi(2)).sum::<f32>() / lum.len() as f32;
        assert!(var > 10.0, "frame {i} looks blank (variance {var})");
    }
    let exr = dir.join("court.exr");
    let o = seafrost()
        .args([
            "render",
            "@courtyard",
            "--width",
            "64",
            "--height",
            "32",
            "--warmup",
            "0",
            "--out",
        ])
        .arg(&exr)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = exr::prelude::read_first_rgba_layer_from_file(
        &exr,
        |res, _| vec![[0f32; 4]; res.width() * res.height()],
        |px: &mut Vec<[f32; 4]>, pos, (r, g, b, a): (f32, f32, f32, f32)| {
            px[pos.y() * 64 + pos.x()] = [r, g, b, a]
        },
    )
    .expect("readable EXR");
    let px = &img.layer_data.channel_data.pixels;
    assert!(px.iter().all(|p| p.iter().all(|v| v.is_finite())));
    assert!(px.iter().any(|p| p[0] > 0.0), "EXR is black");
}

#[test]
fn bench_json_has_the_documented_shape() {
    let o = seafrost()
        .args([
            "bench",
            "@courtyard",
            "--width",
            "96",
            "--height",
            "64",
            "--frames",
            "3",
            "--warmup",
            "1",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    for k in [
        "adapter", "width", "height", "frames", "frame_ms", "passes", "counters",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert!(v["frame_ms"].get("cpu_median").is_some() && v["frame_ms"].get("gpu_median").is_some());
    let passes = v["passes"].as_array().unwrap();
    let names: Vec<&str> = passes.iter().map(|p| p["name"].as_str().unwrap()).collect();
    for want in [
        "shadow.sun",
        "shadow.points",
        "scene.prepass",
        "scene.opaque",
        "sky",
        "post.bloom",
        "post.tonemap",
    ] {
        assert!(names.contains(&want), "missing pass {want} in {names:?}");
    }
    for p in passes {
        for k in ["name", "gpu_ms", "draw_calls", "triangles", "frames_run"] {
            assert!(p.get(k).is_some(), "pass lacks {k}: {p}");
        }
    }
    let opaque = passes.iter().find(|p| p["name"] == "scene.opaque").unwrap();
    assert_eq!(opaque["frames_run"], 3);
    // The floor, and every pass against it, when the adapter has timestamps.
    let timestamps = v["adapter"]["timestamps"].as_bool().unwrap();
    let floor = &v["floor"];
    assert_eq!(floor["gpu_ms"].is_f64(), timestamps, "{floor}");
    if timestamps {
        let floor_ms = floor["gpu_ms"].as_f64().unwrap();
        assert!(floor_ms > 0.0, "{floor}");
        let per_px = floor["ns_per_pixel"].as_f64().unwrap();
        assert!((per_px - floor_ms * 1e6 / (96.0 * 64.0)).abs() < 1e-6 * per_px.max(1.0));
        for p in passes.iter().filter(|p| p["gpu_ms"].is_f64()) {
            let ratio = p["floor_ratio"].as_f64().expect("a floor_ratio");
            let ms = p["gpu_ms"].as_f64().unwrap();
            assert!(
                (ratio - ms / floor_ms).abs() <= 1e-9 * ratio.max(1.0),
                "{p}"
            );
            assert!(p["ns_per_pixel"].is_f64(), "{p}");
        }
    }
    // 9 lights in the courtyard: when all are visible, 2 passes (7 and 2).
    assert!(v["counters"]["light_passes"].as_f64().unwrap() >= 2.0);
    // Per frame: the totals over the measured frames divided by their number.
    let frames = v["frames"].as_f64().expect("frames");
    for (k, total) in v["counters"].as_object().expect("counters") {
        let per = v["counters_per_frame"][k]
            .as_f64()
            .expect("a per-frame counter");
        assert!((per * frames - total.as_f64().unwrap()).abs() < 1e-6, "{k}");
    }
    // `--props 3`: two more copies of each prop, more objects drawn.
    assert_eq!(v["props"], 1);
    let o = seafrost()
        .args(["bench", "@courtyard", "--width", "32", "--height", "18"])
        .args(["--frames", "1", "--warmup", "0", "--json", "--props", "3"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let w: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    let (one, three) = (
        v["objects"].as_u64().unwrap(),
        w["objects"].as_u64().unwrap(),
    );
    assert!(
        three > one && (three - one) % 2 == 0,
        "{one} -> {three} objects"
    );
    let draws = |j: &serde_json::Value| {
        let p = j["passes"].as_array().unwrap();
        let o = p.iter().find(|p| p["name"] == "scene.opaque").unwrap();
        o["draw_calls"].as_f64().unwrap()
    };
    assert!(
        draws(&w) > draws(&v),
        "{} -> {} draws",
        draws(&v),
        draws(&w)
    );
}

#[test]
fn no_adapter_is_one_line_and_exit_1() {
    // dx12 never exists on Linux: the same path as a machine without any GPU driver.
    let o = seafrost()
        .env("WGPU_BACKEND", "dx12")
        .args(["render", "--out", "/tmp/never.png"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("seafrost:")).collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].contains("mesa-vulkan-drivers"), "{err}");
    assert!(!err.contains("panicked"));
}
