//! `--aa MODE` on `render` and `bench`, and `render --supersample N`: bad input exits 2 with
//! a message naming the flag; a supersampled render has the requested size.

use crate::support::{assert_exit, out_dir, seafrost};

#[test]
fn bad_aa_and_supersample_are_bad_input() {
    let png = out_dir("aa_bad").join("x.png");
    let png = png.to_str().unwrap();
    let r = |extra: &[&'static str]| {
        let mut v = vec!["render", "@courtyard", "--out", png];
        v.extend_from_slice(extra);
        v
    };
    assert_exit(
        &r(&["--aa", "smaa"]),
        2,
        &["--aa", "\"smaa\" is not built yet"],
    );
    assert_exit(&r(&["--aa", "msaa"]), 2, &["--aa", "unknown mode \"msaa\""]);
    assert_exit(
        &["bench", "@courtyard", "--aa", "smaa"],
        2,
        &["not built yet"],
    );
    assert_exit(
        &r(&["--supersample", "0"]),
        2,
        &["--supersample must be in 1..=4, got 0"],
    );
    assert_exit(
        &r(&["--supersample", "5"]),
        2,
        &["--supersample must be in 1..=4, got 5"],
    );
    assert_exit(&r(&["--supersample", "-1"]), 2, &["--supersample"]);
    assert_exit(
        &r(&["--supersample", "4", "--width", "3840", "--height", "2160"]),
        2,
        &["--supersample 4: the 4× image 15360x8640"],
    );
    assert_exit(
        &r(&["--supersample", "2", "--aa", "fxaa"]),
        2,
        &["--aa with --supersample 2"],
    );
    assert_exit(
        &r(&["--supersample", "2", "--aa", "taa"]),
        2,
        &["--aa with --supersample 2"],
    );
}

/// `--supersample 2`, `--aa fxaa` and `--aa taa` render images of the requested size; the
/// bench lists `post.fxaa` with `--aa fxaa` and `post.taa` with `--aa taa` (and neither
/// without).
#[test]
fn supersample_and_fxaa_render() {
    let dir = out_dir("aa_ok");
    for (name, extra) in [
        ("ss.png", ["--supersample", "2"]),
        ("fxaa.png", ["--aa", "fxaa"]),
        ("taa.png", ["--aa", "taa"]),
    ] {
        let p = dir.join(name);
        let o = seafrost()
            .args([
                "render",
                "@courtyard",
                "--width",
                "48",
                "--height",
                "32",
                "--warmup",
                "0",
            ])
            .args(extra)
            .arg("--out")
            .arg(&p)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let img = image::open(&p).unwrap().to_rgba8();
        assert_eq!(img.dimensions(), (48, 32), "{name}");
    }
    let exr = dir.join("ss.exr");
    let o = seafrost()
        .args([
            "render",
            "@courtyard",
            "--width",
            "32",
            "--height",
            "16",
            "--warmup",
            "0",
        ])
        .args(["--supersample", "3", "--out"])
        .arg(&exr)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bench = |aa: &str, pass: &str| {
        let o = seafrost()
            .args([
                "bench",
                "@courtyard",
                "--width",
                "48",
                "--height",
                "32",
                "--frames",
                "2",
            ])
            .args(["--warmup", "0", "--json", "--aa", aa])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v["passes"]
            .as_array()
            .unwrap()
            .iter()
            .any(|p| p["name"] == pass && p["frames_run"] == 2)
    };
    assert!(
        bench("fxaa", "post.fxaa"),
        "post.fxaa is not in the bench with --aa fxaa"
    );
    assert!(
        bench("taa", "post.taa"),
        "post.taa is not in the bench with --aa taa"
    );
    assert!(!bench("off", "post.fxaa"), "post.fxaa ran with --aa off");
    assert!(!bench("off", "post.taa"), "post.taa ran with --aa off");
}
