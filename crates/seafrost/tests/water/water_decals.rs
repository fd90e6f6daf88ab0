//! Water decals (issue 14 part 4, `seafrost::water::decals`): the GPU's map against its CPU
//! twin, and decals in a rendered frame change the water where they lie and nowhere else.

use crate::common;
use glam::Vec3;
use seafrost::render::RenderSettings;
use seafrost::scene::{CameraPose, DecalKind, Scene, WaterDecal};
use seafrost::water::decals::{CELL_M, CELLS, DecalSettings, Decals, cpu, placed};

/// Foam and oil, turned, drifting, growing, overlapping, one half off the window, one faded
/// in halfway, one not yet started.
fn decals() -> Vec<WaterDecal> {
    vec![
        WaterDecal {
            position: [-8.0, -12.0],
            size: [9.0, 5.0],
            rotation_deg: 30.0,
            velocity: [0.2, -0.1],
            growth: 0.05,
            ..Default::default()
        },
        WaterDecal {
            kind: DecalKind::Oil,
            position: [8.0, -14.0],
            size: [12.0, 8.0],
            rotation_deg: -15.0,
            softness: 0.6,
            strength: 0.9,
            ..Default::default()
        },
        WaterDecal {
            position: [-4.0, -14.0],
            size: [6.0, 6.0],
            strength: 0.7,
            ..Default::default()
        },
        WaterDecal {
            kind: DecalKind::Oil,
            position: [126.0, 0.0],
            size: [20.0, 30.0],
            softness: 0.0,
            ..Default::default()
        },
        WaterDecal {
            position: [0.0, 20.0],
            start: 9.5,
            fade: 1.0,
            ..Default::default()
        },
        WaterDecal {
            position: [0.0, 0.0],
            start: 50.0,
            ..Default::default()
        },
    ]
}

/// The map drawn on the GPU is the CPU twin's: every texel of the 512² map within 2e-3 of
/// it (the map is half floats: 11 bits), with thousands of texels covered in each channel.
#[test]
fn gpu_map_matches_the_cpu_twin() {
    let gpu = common::gpu();
    let mut d = Decals::new(&gpu);
    let t = 10.0;
    let camera = [1.3, -2.7];
    d.prepare(&gpu, &DecalSettings::default(), (&decals(), &[]), t, camera);
    assert_eq!(d.count(), 5, "the one not started yet is left out");
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    d.draw(&mut enc);
    gpu.queue.submit([enc.finish()]);
    let got = seafrost::gpu::readback::read_rgba_f32(&gpu, &d.texture).expect("read back");
    common::assert_no_gpu_errors(&gpu);
    let w = d.window();
    assert_eq!((w.cell, w.cells), (CELL_M, CELLS));
    let want = cpu::raster(&placed(&decals(), t, &w), &w);
    let mut worst = 0.0f32;
    let mut covered = [0usize; 2];
    for (g, c) in got.iter().zip(&want) {
        for ch in 0..2 {
            worst = worst.max((g[ch] - c[ch]).abs());
            covered[ch] += (c[ch] > 0.01) as usize;
        }
    }
    eprintln!(
        "decal map: GPU − CPU {worst:.2e}, texels covered foam {} oil {}",
        covered[0], covered[1]
    );
    assert!(worst <= 2e-3, "GPU and CPU maps differ by {worst}");
    // (the foam patches cover about 400 texels of 0.5 m, the oil about 1900)
    assert!(covered[0] > 200 && covered[1] > 1000, "{covered:?}");
    // The two overlapping foam patches add.
    let most = want.iter().map(|c| c[0]).fold(0.0f32, f32::max);
    assert!(most > 1.5, "{most}");
}

/// An open sea seen from 6 m up: a foam patch and an oil slick change the water's pixels
/// over them (foam brighter, oil another colour) and leave every other pixel bit for bit as
/// it was; switched off in `[render.water_decals]`, nothing changes.
#[test]
fn decals_change_the_water_where_they_lie_and_nowhere_else() {
    let size = (320, 180);
    let mut scene = Scene {
        name: "decals".into(),
        ..Default::default()
    };
    scene.sea.enabled = true;
    let pose = CameraPose {
        position: Vec3::new(0.0, 6.0, 8.0),
        target: Vec3::new(0.0, 0.0, -20.0),
        roll: 0.0,
    };
    let mut s = RenderSettings::default();
    common::without_frame_wide_passes(&mut s);
    let foam = WaterDecal {
        position: [-5.0, -12.0],
        size: [7.0, 7.0],
        softness: 0.2,
        ..Default::default()
    };
    let oil = WaterDecal {
        kind: DecalKind::Oil,
        position: [6.0, -14.0],
        size: [9.0, 9.0],
        softness: 0.2,
        ..Default::default()
    };
    let render = |scene: &Scene, s: &RenderSettings| {
        let gpu = common::gpu();
        let r = common::render_with_camera(&gpu, scene, s.clone(), 5.0, size, pose);
        let px = common::read_hdr(&gpu, &r);
        common::assert_no_gpu_errors(&gpu);
        px
    };
    let plain = render(&scene, &s);
    let mut with = scene.clone();
    with.water_decals = vec![foam.clone(), oil.clone()];
    let decorated = render(&with, &s);
    let mut off = s.clone();
    off.water_decals.enabled = false;
    assert_eq!(
        render(&with, &off),
        plain,
        "decals switched off change nothing"
    );

    let inv = common::view_proj(&scene, &pose, size).inverse();
    let (mut foam_px, mut oil_px, mut brighter, mut tinted) = (0, 0, 0, 0);
    for (i, (a, b)) in plain.iter().zip(&decorated).enumerate() {
        if a == b {
            continue;
        }
        let (x, y) = (i as u32 % size.0, i as u32 / size.0);
        let (o, dir) = common::pixel_ray(inv, x, y, size);
        let hit = common::hit_plane_y(o, dir, 0.0).expect("a changed pixel is on the water");
        // within a decal's half diagonal and 1.5 m (the waves' displacement, the map's cell)
        let near = |d: &WaterDecal| {
            let r = 0.5 * d.size[0].hypot(d.size[1]) + 1.5;
            (hit.x - d.position[0]).hypot(hit.z - d.position[1]) <= r
        };
        let lum = |p: &[f32; 4]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
        if near(&foam) {
            foam_px += 1;
            brighter += (lum(b) > lum(a) * 1.2) as usize;
        } else if near(&oil) {
            oil_px += 1;
            let chroma = |p: &[f32; 4]| [p[0] / lum(p).max(1e-6), p[2] / lum(p).max(1e-6)];
            let (ca, cb) = (chroma(a), chroma(b));
            tinted += ((ca[0] - cb[0]).abs() + (ca[1] - cb[1]).abs() > 0.05) as usize;
        } else {
            panic!("pixel ({x}, {y}) changed away from the decals, at {hit:?}: {a:?} -> {b:?}");
        }
    }
    eprintln!(
        "foam: {foam_px} px changed, {brighter} brighter; oil: {oil_px} changed, {tinted} tinted"
    );
    assert!(
        foam_px > 300 && brighter * 10 > foam_px * 6,
        "{foam_px} {brighter}"
    );
    assert!(
        oil_px > 300 && tinted * 10 > oil_px * 5,
        "{oil_px} {tinted}"
    );
}
