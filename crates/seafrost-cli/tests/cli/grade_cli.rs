//! `seafrost grade` from the outside: exit codes, outputs, EXR input, `.cube` export/apply.

use crate::support::seafrost;
use std::path::{Path, PathBuf};
use std::process::Output;

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("grade_cli")
        .join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn looks() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../looks")
}

fn run(args: &[&str]) -> Output {
    let o = seafrost()
        .arg("grade")
        .args(args)
        .output()
        .expect("run seafrost");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !err.contains("panicked"),
        "seafrost grade {args:?} panicked:\n{err}"
    );
    o
}

fn assert_exit(args: &[&str], code: i32, stderr_has: &str) -> String {
    let o = run(args);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(
        o.status.code(),
        Some(code),
        "seafrost grade {args:?}: stderr:\n{err}"
    );
    assert!(
        err.contains(stderr_has),
        "seafrost grade {args:?}: expected '{stderr_has}' in stderr:\n{err}"
    );
    err
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A 64×48 RGB gradient with noise, as PNG.
fn write_test_png(path: &Path) -> Vec<u8> {
    let (w, h) = (64u32, 48u32);
    let mut px = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let n = ((x * 7919 + y * 104_729) % 37) as u8;
            px.extend_from_slice(&[(x * 4) as u8, (y * 5) as u8, 128u8.wrapping_add(n)]);
        }
    }
    image::save_buffer(path, &px, w, h, image::ExtendedColorType::Rgb8).unwrap();
    px
}

fn read_png(path: &Path) -> image::RgbaImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgba8()
}

#[test]
fn grades_a_png() {
    let d = dir("png");
    let input = d.join("in.png");
    let src = write_test_png(&input);
    let out = d.join("out.png");
    let _ = std::fs::remove_file(&out);
    assert_exit(
        &[
            s(&input),
            "--look",
            s(&looks().join("night.toml")),
            "--out",
            s(&out),
        ],
        0,
        "",
    );
    let img = read_png(&out);
    assert_eq!(img.dimensions(), (64, 48));
    let changed = img
        .pixels()
        .zip(src.chunks_exact(3))
        .filter(|(p, q)| p.0[..3] != **q)
        .count();
    assert!(
        changed > 64 * 48 / 2,
        "the night look changed only {changed} pixels"
    );
    // The identity look writes the input back bit for bit.
    let id = d.join("identity.toml");
    std::fs::write(&id, "# nothing\n").unwrap();
    let same = d.join("same.png");
    assert_exit(&[s(&input), "--look", s(&id), "--out", s(&same)], 0, "");
    let img = read_png(&same);
    assert!(
        img.pixels()
            .zip(src.chunks_exact(3))
            .all(|(p, q)| p.0[..3] == *q && p.0[3] == 255)
    );
}

#[test]
fn grades_exr_input_and_writes_exr() {
    use exr::prelude::*;
    let d = dir("exr");
    let input = d.join("hdr.exr");
    // Linear HDR: a ramp up to 8.
    write_rgb_file(&input, 32, 16, |x, y| {
        (x as f32 / 4.0, y as f32 / 2.0, 0.18)
    })
    .unwrap();
    let out = d.join("graded.png");
    assert_exit(
        &[
            s(&input),
            "--look",
            s(&looks().join("day.toml")),
            "--out",
            s(&out),
        ],
        0,
        "",
    );
    let img = read_png(&out);
    assert_eq!(img.dimensions(), (32, 16));
    // Tonemapped: black stays dark, 8.0 is bright, nothing is NaN-black in the middle.
    assert!(img.get_pixel(0, 0).0[0] < 40);
    assert!(img.get_pixel(31, 15).0[0] > 200);
    // Other tonemapper and exposure flags.
    assert_exit(
        &[
            s(&input),
            "--look",
            s(&looks().join("day.toml")),
            "--tonemapper",
            "hable",
            "--exposure",
            "-1",
            "--out",
            s(&out),
        ],
        0,
        "",
    );
    // EXR output.
    let exr_out = d.join("graded.exr");
    assert_exit(
        &[
            s(&input),
            "--look",
            s(&looks().join("crysis.toml")),
            "--out",
            s(&exr_out),
        ],
        0,
        "",
    );
    let back = read_first_rgba_layer_from_file(
        &exr_out,
        |res, _| vec![[0f32; 4]; res.width() * res.height()],
        |px: &mut Vec<[f32; 4]>, pos, (r, g, b, a): (f32, f32, f32, f32)| {
            px[pos.y() * 32 + pos.x()] = [r, g, b, a]
        },
    )
    .unwrap();
    let px = &back.layer_data.channel_data.pixels;
    assert_eq!(px.len(), 32 * 16);
    assert!(
        px.iter()
            .all(|p| p.iter().all(|v| v.is_finite() && *v >= 0.0 && *v <= 1.0))
    );
}

#[test]
fn export_cube_then_apply_it() {
    let d = dir("cube");
    let cube = d.join("warm.cube");
    let look = d.join("warm.toml");
    std::fs::write(
        &look,
        "[adjust]\ncontrast = 1.2\n[photo_filter]\ndensity = 0.5\n",
    )
    .unwrap();
    let err = assert_exit(
        &[
            "--look",
            s(&look),
            "--export-cube",
            s(&cube),
            "--cube-size",
            "17",
        ],
        0,
        "",
    );
    assert!(
        !err.contains("warning"),
        "a point-wise look needs no warning: {err}"
    );
    let text = std::fs::read_to_string(&cube).unwrap();
    assert!(text.contains("LUT_3D_SIZE 17"));
    let parsed = seafrost::post::grade::Cube::parse(&text).expect("the exported cube parses");
    assert_eq!(parsed.lut3d.unwrap().table.len(), 17 * 17 * 17);
    // Looks with sharpening or grain warn that the cube leaves them out.
    let err = assert_exit(
        &[
            "--look",
            s(&looks().join("crysis.toml")),
            "--export-cube",
            s(&cube),
        ],
        0,
        "warning",
    );
    assert!(err.contains("sharpen") && err.contains("grain"), "{err}");
    let text = std::fs::read_to_string(&cube).unwrap();
    assert!(text.contains("LUT_3D_SIZE 33"), "the default size is 33");
    // Apply the cube to an image.
    let input = d.join("in.png");
    write_test_png(&input);
    let via_cube = d.join("via_cube.png");
    assert_exit(
        &[s(&input), "--lut", s(&cube), "--out", s(&via_cube)],
        0,
        "",
    );
    // It agrees with grading by the look's point-wise part within the LUT's interpolation error.
    let pointwise = d.join("pointwise.toml");
    let mut l = seafrost::post::grade::Look::load(&looks().join("crysis.toml")).unwrap();
    l.sharpen = Default::default();
    l.grain = Default::default();
    std::fs::write(&pointwise, l.to_toml()).unwrap();
    let direct = d.join("direct.png");
    assert_exit(
        &[s(&input), "--look", s(&pointwise), "--out", s(&direct)],
        0,
        "",
    );
    let (a, b) = (read_png(&via_cube), read_png(&direct));
    let max = a
        .pixels()
        .zip(b.pixels())
        .map(|(p, q)| (0..3).map(|i| p.0[i].abs_diff(q.0[i])).max().unwrap())
        .max()
        .unwrap();
    assert!(max <= 3, "cube vs direct grade: max difference {max}/255");
}

#[test]
fn a_look_with_a_lut_and_resolve_shaper_cube() {
    let d = dir("shaper");
    let mut text = String::from(
        "# Resolve\nLUT_1D_SIZE 2\nLUT_1D_INPUT_RANGE 0 1\nLUT_3D_SIZE 2\nLUT_3D_INPUT_RANGE 0 1\n0 0 0\n1 1 1\n",
    );
    for b in 0..2 {
        for g in 0..2 {
            for r in 0..2 {
                text.push_str(&format!("{} {} {}\n", 1 - r, 1 - g, 1 - b));
            }
        }
    }
    std::fs::write(d.join("invert.cube"), text).unwrap();
    std::fs::write(d.join("look.toml"), "[lut]\nfile = \"invert.cube\"\n").unwrap();
    let input = d.join("in.png");
    let src = write_test_png(&input);
    let out = d.join("out.png");
    assert_exit(
        &[
            s(&input),
            "--look",
            s(&d.join("look.toml")),
            "--out",
            s(&out),
        ],
        0,
        "",
    );
    let img = read_png(&out);
    for (p, q) in img.pixels().zip(src.chunks_exact(3)) {
        for i in 0..3 {
            assert!(
                p.0[i].abs_diff(255 - q[i]) <= 1,
                "{:?} vs inverted {:?}",
                p.0,
                q
            );
        }
    }
    // A look that carries a LUT cannot take --lut too.
    assert_exit(
        &[
            s(&input),
            "--look",
            s(&d.join("look.toml")),
            "--lut",
            s(&d.join("invert.cube")),
            "--out",
            s(&out),
        ],
        2,
        "LUT",
    );
}

#[test]
fn bad_images_are_bad_input() {
    let d = dir("bad_images");
    let look = looks().join("day.toml");
    let out = d.join("out.png");
    assert_exit(
        &[
            s(&d.join("missing.png")),
            "--look",
            s(&look),
            "--out",
            s(&out),
        ],
        2,
        "missing.png",
    );
    let corrupt = d.join("corrupt.png");
    std::fs::write(&corrupt, b"\x89PNG\r\n\x1a\nthis is not a PNG").unwrap();
    assert_exit(
        &[s(&corrupt), "--look", s(&look), "--out", s(&out)],
        2,
        "corrupt.png",
    );
    let text = d.join("text.jpg");
    std::fs::write(&text, "hello").unwrap();
    assert_exit(
        &[s(&text), "--look", s(&look), "--out", s(&out)],
        2,
        "text.jpg",
    );
    let exr = d.join("bad.exr");
    std::fs::write(&exr, b"\x76\x2f\x31\x01garbage").unwrap();
    assert_exit(
        &[s(&exr), "--look", s(&look), "--out", s(&out)],
        2,
        "bad.exr",
    );
    let empty = d.join("empty.png");
    std::fs::write(&empty, b"").unwrap();
    assert_exit(
        &[s(&empty), "--look", s(&look), "--out", s(&out)],
        2,
        "empty.png",
    );
    // Truncated PNG: the first half of a good one.
    let good = d.join("good.png");
    write_test_png(&good);
    let bytes = std::fs::read(&good).unwrap();
    let trunc = d.join("truncated.png");
    std::fs::write(&trunc, &bytes[..bytes.len() / 2]).unwrap();
    assert_exit(
        &[s(&trunc), "--look", s(&look), "--out", s(&out)],
        2,
        "truncated.png",
    );
    // The stream found it half-way: no output and no temporary file are left.
    let half = d.join("half.png");
    let _ = std::fs::remove_file(&half);
    assert_exit(
        &[s(&trunc), "--look", s(&look), "--out", s(&half)],
        2,
        "truncated.png",
    );
    assert!(!half.exists());
    let leftovers: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    // Not a device.
    assert_exit(
        &[
            s(&good),
            "--look",
            s(&look),
            "--device",
            "tpu",
            "--out",
            s(&out),
        ],
        2,
        "invalid value 'tpu'",
    );
}

/// PNG to PNG streams on the CPU (`--device auto`, the default): the same pixels as the CPU
/// twin on the whole image (`--device cpu`), and within one 8-bit step of the GPU pass
/// (`--device gpu`; their float arithmetic rounds differently in a few values).
#[test]
fn the_cpu_stream_the_cpu_twin_and_the_gpu_agree() {
    let d = dir("devices");
    let input = d.join("in.png");
    write_test_png(&input);
    let look = looks().join("crysis.toml");
    let mut outs = vec![];
    for device in ["auto", "cpu", "gpu"] {
        let out = d.join(format!("{device}.png"));
        assert_exit(
            &[
                s(&input),
                "--look",
                s(&look),
                "--device",
                device,
                "--out",
                s(&out),
            ],
            0,
            "",
        );
        outs.push(read_png(&out));
    }
    assert_eq!(outs[0], outs[1], "the stream is not the CPU twin");
    let mut max = 0i32;
    let mut off = 0;
    for (a, b) in outs[0].pixels().zip(outs[2].pixels()) {
        for c in 0..3 {
            let diff = (a.0[c] as i32 - b.0[c] as i32).abs();
            max = max.max(diff);
            off += (diff > 0) as usize;
        }
    }
    assert!(max <= 1, "CPU and GPU differ by {max} steps");
    assert!(off * 1000 <= 64 * 48 * 3, "{off} values differ by one step");
}

#[test]
fn bad_looks_are_bad_input() {
    let d = dir("bad_looks");
    let input = d.join("in.png");
    write_test_png(&input);
    let out = d.join("out.png");
    let look = d.join("bad.toml");
    std::fs::write(&look, "[adjust]\ncontrast = 1.2\nsaturaton = 1.1\n").unwrap();
    let err = assert_exit(
        &[s(&input), "--look", s(&look), "--out", s(&out)],
        2,
        "line 3",
    );
    assert!(
        err.contains("bad.toml") && err.contains("saturaton"),
        "{err}"
    );
    std::fs::write(&look, "[levels]\ngamma = 50\n").unwrap();
    assert_exit(
        &[s(&input), "--look", s(&look), "--out", s(&out)],
        2,
        "line 2",
    );
    assert_exit(
        &["--look", s(&look), "--export-cube", s(&d.join("x.cube"))],
        2,
        "levels.gamma",
    );
    assert_exit(
        &[
            s(&input),
            "--look",
            s(&d.join("nope.toml")),
            "--out",
            s(&out),
        ],
        2,
        "nope.toml",
    );
}

#[test]
fn bad_cubes_are_bad_input() {
    let d = dir("bad_cubes");
    let input = d.join("in.png");
    write_test_png(&input);
    let out = d.join("out.png");
    for (name, text, has) in [
        ("size0.cube", "LUT_3D_SIZE 0\n".to_string(), "line 1"),
        ("size300.cube", "LUT_3D_SIZE 300\n".to_string(), "line 1"),
        (
            "short.cube",
            "LUT_3D_SIZE 2\n0 0 0\n1 0 0\n".to_string(),
            "truncated",
        ),
        (
            "nan.cube",
            "LUT_3D_SIZE 2\n0 0 0\n1 0 x\n".to_string(),
            "line 3",
        ),
        (
            "keyword.cube",
            "LUT_3D_SIZE 2\nLUT_IN_VIDEO_RANGE\n".to_string(),
            "line 2",
        ),
    ] {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        let err = assert_exit(&[s(&input), "--lut", s(&p), "--out", s(&out)], 2, has);
        assert!(err.contains(name), "{err}");
    }
    assert_exit(
        &[
            s(&input),
            "--lut",
            s(&d.join("missing.cube")),
            "--out",
            s(&out),
        ],
        2,
        "missing.cube",
    );
}

#[test]
fn bad_flags_are_bad_input() {
    let d = dir("flags");
    let input = d.join("in.png");
    write_test_png(&input);
    let look = looks().join("day.toml");
    let (i, l) = (s(&input), s(&look));
    assert_exit(&[], 2, "nothing to do");
    assert_exit(&[i, "--look", l], 2, "--out");
    assert_exit(&["--look", l, "--out", s(&d.join("x.png"))], 2, "INPUT");
    assert_exit(&[i, "--out", s(&d.join("x.png"))], 2, "--look");
    assert_exit(
        &[i, "--look", l, "--out", s(&d.join("x.jpg"))],
        2,
        ".png or .exr",
    );
    assert_exit(
        &[
            "--look",
            l,
            "--export-cube",
            s(&d.join("x.cube")),
            "--cube-size",
            "0",
        ],
        2,
        "--cube-size",
    );
    assert_exit(
        &[
            "--look",
            l,
            "--export-cube",
            s(&d.join("x.cube")),
            "--cube-size",
            "257",
        ],
        2,
        "--cube-size",
    );
    assert_exit(
        &["--look", l, "--export-cube", s(&d.join("x.txt"))],
        2,
        ".cube",
    );
    assert_exit(
        &[
            i,
            "--look",
            l,
            "--exposure",
            "nan",
            "--out",
            s(&d.join("x.png")),
        ],
        2,
        "--exposure",
    );
    assert_exit(
        &[
            i,
            "--look",
            l,
            "--tonemapper",
            "filmic",
            "--out",
            s(&d.join("x.png")),
        ],
        2,
        "",
    );
}
