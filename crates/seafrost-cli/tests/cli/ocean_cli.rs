//! `seafrost ocean`: exit codes and the EXR it writes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn seafrost(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_seafrost"))
        .arg("ocean")
        .args(args)
        .output()
        .expect("run seafrost")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("seafrost-ocean-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

struct Exr {
    width: usize,
    height: usize,
    channels: Vec<String>,
    /// channel name → samples, row-major
    data: std::collections::HashMap<String, Vec<f32>>,
}

fn read_exr(path: &Path) -> Exr {
    use exr::prelude::*;
    let image = read_first_flat_layer_from_file(path).expect("readable EXR");
    let layer = &image.layer_data;
    let size = layer.size;
    let mut channels = Vec::new();
    let mut data = std::collections::HashMap::new();
    for ch in &layer.channel_data.list {
        let name = ch.name.to_string();
        let samples = match &ch.sample_data {
            FlatSamples::F32(v) => v.clone(),
            other => panic!("channel {name} is not f32: {other:?}"),
        };
        channels.push(name.clone());
        data.insert(name, samples);
    }
    Exr {
        width: size.width(),
        height: size.height(),
        channels,
        data,
    }
}

#[test]
fn writes_a_float32_rgba_exr_matching_the_simulation() {
    let dir = scratch("good");
    let out = dir.join("sea.exr");
    let o = seafrost(&[
        "--size",
        "32",
        "--patch",
        "80",
        "--wind-speed",
        "12",
        "--wind-dir",
        "1,0.5",
        "--choppiness",
        "0.9",
        "--seed",
        "7",
        "--time",
        "2.5",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        o.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let e = read_exr(&out);
    assert_eq!((e.width, e.height), (32, 32));
    let mut names = e.channels.clone();
    names.sort();
    assert_eq!(names, ["A", "B", "G", "R"]);
    // Pixel (i, j) is texel (i, j): compare with the library.
    let mut ocean = seafrost_ocean::Ocean::new(seafrost_ocean::OceanParams {
        size: 32,
        patch: 80.0,
        wind_speed: 12.0,
        wind_dir: [1.0, 0.5],
        choppiness: 0.9,
        seed: 7,
        ..seafrost_ocean::OceanParams::default()
    })
    .expect("valid");
    let f = ocean.step(2.5);
    for (k, ch) in ["R", "G", "B", "A"].iter().enumerate() {
        let samples = &e.data[*ch];
        for (i, texel) in f.displacement_j().iter().enumerate() {
            assert_eq!(samples[i], texel[k], "channel {ch} pixel {i}");
        }
    }
    assert!(e.data["G"].iter().any(|h| *h != 0.0));
    assert!(e.data["A"].iter().any(|j| *j != 1.0));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn frames_are_numbered() {
    let dir = scratch("frames");
    let out = dir.join("anim.exr");
    let o = seafrost(&[
        "--size",
        "16",
        "--spectrum",
        "jonswap",
        "--frames",
        "3",
        "--dt",
        "0.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        o.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!out.exists());
    let frames: Vec<Exr> = (0..3)
        .map(|i| read_exr(&dir.join(format!("anim.{i:04}.exr"))))
        .collect();
    assert!(!dir.join("anim.0003.exr").exists());
    assert_ne!(
        frames[0].data["G"], frames[1].data["G"],
        "frames should differ in time"
    );
    // Frame 2 is the simulation at T + 2·DT = 1.0.
    let single = dir.join("t1.exr");
    let o = seafrost(&[
        "--size",
        "16",
        "--spectrum",
        "jonswap",
        "--time",
        "1.0",
        "--out",
        single.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert_eq!(read_exr(&single).data["G"], frames[2].data["G"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn tma_with_depth_runs() {
    let dir = scratch("tma");
    let out = dir.join("tma.exr");
    let o = seafrost(&[
        "--size",
        "16",
        "--spectrum",
        "tma",
        "--depth",
        "6",
        "--spreading",
        "mitsuyasu",
        "--swell",
        "0.5",
        "--cutoff",
        "0",
        "--loop-period",
        "20",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        o.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(read_exr(&out).width, 16);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every bad input exits with code 2 and names what is wrong.
#[test]
fn bad_input_exits_2() {
    let dir = scratch("bad");
    let out = dir.join("x.exr");
    let out = out.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["--size", "100"], "--size"),
        (&["--size", "2048"], "--size"),
        (&["--size", "8"], "--size"),
        (&["--size", "0"], "--size"),
        (&["--size", "-64"], "--size"),
        (&["--wind-speed", "-1"], "--wind-speed"),
        (&["--wind-speed", "NaN"], "--wind-speed"),
        (&["--wind-speed", "inf"], "--wind-speed"),
        (&["--patch", "0"], "--patch"),
        (&["--patch", "-5"], "--patch"),
        (&["--patch", "nan"], "--patch"),
        (&["--wind-dir", "0,0"], "--wind-dir"),
        (&["--wind-dir", "1"], "--wind-dir"),
        (&["--wind-dir", "east"], "--wind-dir"),
        (&["--wind-dir", "NaN,1"], "--wind-dir"),
        (&["--choppiness", "-0.5"], "--choppiness"),
        (&["--cutoff", "-1"], "--cutoff"),
        (&["--depth", "0"], "--depth"),
        (&["--depth", "-3"], "--depth"),
        (&["--spectrum", "tma"], "--depth"),
        (&["--spectrum", "bogus"], "spectrum"),
        (&["--spectrum", "jonswap", "--fetch", "0"], "--fetch"),
        (&["--spectrum", "jonswap", "--gamma", "0.5"], "--gamma"),
        (
            &[
                "--spectrum",
                "jonswap",
                "--spreading",
                "hasselmann",
                "--swell",
                "-1",
            ],
            "--swell",
        ),
        (&["--against-wind", "2"], "--against-wind"),
        (&["--amplitude", "-1"], "--amplitude"),
        (&["--loop-period", "0"], "--loop-period"),
        (&["--threads", "0"], "--threads"),
        (&["--frames", "0"], "--frames"),
        (&["--frames", "3", "--dt", "0"], "--dt"),
        (&["--dt", "nan"], "--dt"),
        (&["--time", "inf"], "--time"),
        // Values that made the sea NaN (and the EXRs all NaN) before they had ranges.
        (&["--dt", "1e308"], "--dt"),
        (&["--time", "1e300"], "--time"),
        (&["--patch", "1e-300"], "patch"),
        (&["--amplitude", "1e300"], "amplitude"),
        (&["--seed", "-1"], "--seed"),
        (&["--frames", "-2"], "--frames"),
    ];
    for (args, needle) in cases {
        let mut a: Vec<&str> = args.to_vec();
        a.extend(["--out", out]);
        let o = seafrost(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: stderr {err}");
        assert!(
            err.contains(needle),
            "{args:?}: message should mention {needle}: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    // Not an .exr path, and no --out at all.
    let png = dir.join("x.png");
    let o = seafrost(&["--out", png.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains(".exr"));
    assert_eq!(seafrost(&[]).status.code(), Some(2));
    // Nothing was written.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    let _ = std::fs::remove_dir_all(&dir);
}

/// An output that cannot be written is a runtime failure: exit 1.
#[test]
fn unwritable_output_exits_1() {
    let dir = scratch("io");
    let out = dir.join("no").join("such").join("dir").join("x.exr");
    let o = seafrost(&["--size", "16", "--out", out.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
