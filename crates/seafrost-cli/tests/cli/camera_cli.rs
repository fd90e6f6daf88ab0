//! `--camera X,Y,Z --look-at X,Y,Z` on `render` and `bench`: a fixed pose instead of the
//! scene's flight. A still with the flags is the same image, byte for byte, as a render of the
//! scene file whose camera is that one pose; malformed values exit 2 naming the flag.

use crate::support::{assert_exit, out_dir, seafrost};
use std::path::Path;

/// A small scene (ground, a post, a ball, a lamp; no sea, so that it renders quickly) with
/// the `[camera]` keys given.
fn scene_with_keys(keys: &str) -> String {
    format!(
        r#"
name = "pose"

[sun]
time_of_day = 16.0

[camera]
fov_y_deg = 55.0
duration = 10.0
keys = [{keys}]

[sea]
enabled = false

[[meshes]]
name = "ground"
plane = {{ size = 40.0 }}

[[meshes]]
name = "post"
cylinder = {{ radius = 0.3, height = 3.0, segments = 12 }}

[[meshes]]
name = "ball"
sphere = {{ radius = 1.0 }}

[[materials]]
name = "sand"
base_color = [0.7, 0.6, 0.45]
roughness = 0.9

[[materials]]
name = "paint"
model = "blinn_phong"
base_color = [0.6, 0.1, 0.08]
roughness = 0.35

[[objects]]
name = "ground"
mesh = "ground"
material = "sand"

[[objects]]
name = "post"
mesh = "post"
material = "paint"
translation = [2.0, 0.0, -1.0]

[[objects]]
name = "ball"
mesh = "ball"
material = "paint"
translation = [-2.0, 1.0, 1.0]

[[lights]]
name = "lamp"
position = [0.0, 2.5, 2.0]
intensity = 20.0
radius = 8.0
"#
    )
}

fn render(scene: &Path, out: &Path, extra: &[&str]) {
    let mut args = vec![
        "render",
        scene.to_str().unwrap(),
        "--width",
        "96",
        "--height",
        "54",
        "--time",
        "3",
        "--warmup",
        "2",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = seafrost().args(&args).output().expect("run seafrost");
    assert!(
        o.status.success(),
        "seafrost {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn pixels(p: &Path) -> Vec<u8> {
    image::open(p)
        .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
        .into_rgba8()
        .into_raw()
}

#[test]
fn a_fixed_pose_is_the_scene_file_with_that_one_key() {
    let dir = out_dir("camera_pose");
    let flight = dir.join("flight.toml");
    let fixed = dir.join("fixed.toml");
    std::fs::write(
        &flight,
        scene_with_keys(
            "{ position = [12.0, 6.0, 14.0], target = [0.0, 1.0, 0.0] }, \
             { position = [-14.0, 9.0, 8.0], target = [0.0, 0.5, 0.0] }",
        ),
    )
    .unwrap();
    std::fs::write(
        &fixed,
        scene_with_keys("{ position = [-3.5, 1.25, 7.0], target = [1.0, 0.75, -2.0] }"),
    )
    .unwrap();
    let (a, b, c) = (
        dir.join("flags.png"),
        dir.join("fixed.png"),
        dir.join("flight.png"),
    );
    // Negative values after the flag, with spaces after the commas, and with `=`.
    render(
        &flight,
        &a,
        &["--camera", "-3.5, 1.25, 7", "--look-at=1,0.75,-2"],
    );
    render(&fixed, &b, &[]);
    render(&flight, &c, &[]);
    let (pa, pb, pc) = (pixels(&a), pixels(&b), pixels(&c));
    assert_eq!(pa.len(), 96 * 54 * 4);
    assert!(
        pa == pb,
        "--camera/--look-at differs from the scene file with that camera key"
    );
    assert!(pa != pc, "--camera/--look-at changed nothing");
    // A sequence with the flags holds the pose: two frames, the same camera (only the scene's
    // own motion, none here, could differ).
    let seq = dir.join("seq.png");
    render(
        &flight,
        &seq,
        &[
            "--camera=-3.5,1.25,7",
            "--look-at=1,0.75,-2",
            "--frames",
            "2",
        ],
    );
    assert!(pixels(&dir.join("seq.0000.png")) == pixels(&dir.join("seq.0001.png")));
}

#[test]
fn bench_takes_a_fixed_pose() {
    let o = seafrost()
        .args([
            "bench",
            "@courtyard",
            "--camera",
            "6,3,9",
            "--look-at",
            "0,1,0",
            "--width",
            "64",
            "--height",
            "36",
            "--frames",
            "1",
            "--warmup",
            "0",
            "--json",
        ])
        .output()
        .expect("run seafrost");
    assert!(
        o.status.success(),
        "bench --camera: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("bench --json");
    assert_eq!(v["frames"], 1);
}

#[test]
fn bad_poses_are_bad_input() {
    let png = out_dir("camera_bad").join("x.png");
    let png = png.to_str().unwrap();
    let r = |extra: &[&'static str]| {
        let mut v = vec!["render", "@courtyard", "--out", png];
        v.extend_from_slice(extra);
        v
    };
    let both = |cam: &'static str, at: &'static str| r(&["--camera", cam, "--look-at", at]);
    assert_exit(
        &both("1,2", "0,0,0"),
        2,
        &["--camera", "expected 3 numbers X,Y,Z", "got 2 values"],
    );
    assert_exit(&both("1,2,3,4", "0,0,0"), 2, &["--camera", "got 4 values"]);
    assert_exit(
        &both("1,2,x", "0,0,0"),
        2,
        &["--camera", "Z = 'x' is not a number"],
    );
    assert_exit(&both("", "0,0,0"), 2, &["--camera"]);
    assert_exit(
        &both("0,nan,0", "0,0,0"),
        2,
        &["--camera", "Y = nan is not finite"],
    );
    assert_exit(
        &both("1,2,3", "inf,0,0"),
        2,
        &["--look-at", "X = inf is not finite"],
    );
    assert_exit(
        &both("1e9,0,0", "0,0,0"),
        2,
        &["--camera", "from the origin"],
    );
    assert_exit(
        &both("1,2,3", "1,2,3"),
        2,
        &[
            "--camera",
            "--look-at",
            "must not be at the point it looks at",
        ],
    );
    // One without the other.
    assert_exit(&r(&["--camera", "1,2,3"]), 2, &["--look-at"]);
    assert_exit(&r(&["--look-at", "1,2,3"]), 2, &["--camera"]);
    // The same checks on bench, which also refuses them with --soak.
    assert_exit(
        &["bench", "@courtyard", "--camera", "1,2,3"],
        2,
        &["--look-at"],
    );
    assert_exit(
        &[
            "bench",
            "@courtyard",
            "--camera",
            "1,2,3",
            "--look-at",
            "1,2,3",
        ],
        2,
        &["must not be at the point it looks at"],
    );
    assert_exit(
        &["bench", "--soak", "--camera", "1,2,3", "--look-at", "0,0,0"],
        2,
        &["--camera"],
    );
}

/// Straight down and straight up are fine: the view takes +z as its up there.
#[test]
fn straight_up_and_down_render() {
    let dir = out_dir("camera_vertical");
    for (name, cam, at) in [("down", "0,20,0", "0,0,0"), ("up", "0,1,0", "0,30,0")] {
        let out = dir.join(format!("{name}.png"));
        let o = seafrost()
            .args([
                "render",
                "@courtyard",
                "--camera",
                cam,
                "--look-at",
                at,
                "--width",
                "64",
                "--height",
                "36",
                "--warmup",
                "0",
                "--out",
                out.to_str().unwrap(),
            ])
            .output()
            .expect("run seafrost");
        assert!(
            o.status.success(),
            "looking {name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let px = pixels(&out);
        assert!(
            px.chunks(4).any(|p| p[0] > 0 || p[1] > 0 || p[2] > 0),
            "looking {name}: a black image"
        );
    }
}
