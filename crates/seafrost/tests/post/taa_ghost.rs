//! Ghosting behind the island's moving boat (issue 12's measure, docs/QUALITY.md "TAA"): the
//! error in the band the boat uncovered over the last frames, against `--supersample 4`, for
//! no anti-aliasing, FXAA and TAA.
//!
//! Ignored: a few minutes on a software rasterizer. Run it with
//!
//! ```text
//! WGPU_BACKEND=vulkan cargo test --release -p seafrost --test post -- --ignored --nocapture taa_ghost
//! ```
//!
//! The shot: the boat at 3.5 m/s seen by a still camera (the island's camera at t = 3 s), 24
//! frames at 30 fps ending at t = 3 s, 320×180, motion blur off in every render (the measure
//! is of TAA's history, not of the blur). The reference renders the same 24 frames at 4× (its
//! eye adaptation sees the same sequence). The band: the pixels where the id target showed the
//! boat (hull, cabin, mast) in any of the 8 frames before the last, less the boat's pixels in
//! the last frame dilated by one pixel (its anti-aliased edge).

use crate::common;
use seafrost::gpu::readback;
use seafrost::post::fxaa::Antialiasing;
use seafrost::render::{FrameInput, RenderSettings, Renderer, Supersampled};
use seafrost::scene::Scene;

const SIZE: (u32, u32) = (320, 180);
const T: f32 = 3.0;
const FRAMES: u32 = 24;
const BAND_FRAMES: u32 = 8;

/// Frame `i` of the sequence (the last at `T`), its index counting on for TAA's jitter.
fn input(scene: &Scene, i: u32) -> FrameInput {
    let start = T - (FRAMES - 1) as f32 / 30.0;
    let mut input = FrameInput::from_scene(scene, start, i as u64, 30.0, true);
    input.camera = scene.camera_at(T);
    input.prev_camera = input.camera;
    input
}

fn rgb(rgba: &[u8]) -> Vec<u8> {
    rgba.chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect()
}

fn settings(base: &RenderSettings, mode: Antialiasing) -> RenderSettings {
    let mut s = base.clone();
    s.camera_blur.enabled = false;
    s.object_blur.enabled = false;
    s.antialiasing.mode = mode;
    s
}

#[test]
#[ignore = "minutes on a software rasterizer; produces docs/QUALITY.md's ghosting numbers"]
fn taa_ghost_behind_the_boat() {
    let gpu = common::gpu();
    let seafrost::scene_file::Loaded {
        scene,
        settings: base,
    } = seafrost::scene_file::island::island();
    let boat: Vec<usize> = scene
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| o.name == "boat" || o.name.starts_with("boat_"))
        .map(|(i, _)| i)
        .collect();
    assert!(!boat.is_empty(), "the island has a boat");
    let (w, h) = (SIZE.0 as usize, SIZE.1 as usize);

    // No anti-aliasing, recording the boat's pixels of each frame.
    let mut r = Renderer::new(&gpu, &scene, SIZE, settings(&base, Antialiasing::Off)).unwrap();
    let mut masks = Vec::new();
    for i in 0..FRAMES {
        r.render(&gpu, &scene, &input(&scene, i)).unwrap();
        if i + BAND_FRAMES + 1 >= FRAMES {
            let ids = readback::read_r32(&gpu, &r.targets().id).unwrap();
            masks.push(
                ids.iter()
                    .map(|&id| r.object_of_id(id).is_some_and(|o| boat.contains(&o)))
                    .collect::<Vec<bool>>(),
            );
        }
    }
    common::assert_no_gpu_errors(&gpu);
    let off = common::read_output_rgb8(&gpu, &r);
    drop(r);
    let now = masks.pop().expect("the last frame's mask");
    let near_now = |x: usize, y: usize| {
        (y.saturating_sub(1)..=(y + 1).min(h - 1))
            .any(|b| (x.saturating_sub(1)..=(x + 1).min(w - 1)).any(|a| now[b * w + a]))
    };
    let band: Vec<bool> = (0..w * h)
        .map(|i| masks.iter().any(|m| m[i]) && !near_now(i % w, i / w))
        .collect();
    let band_px = band.iter().filter(|&&b| b).count();
    let boat_px = now.iter().filter(|&&b| b).count();
    assert!(boat_px > 20, "the boat is in view: {boat_px} px");
    assert!(band_px > 5, "the boat moved: {band_px} px of band");

    let run = |mode: Antialiasing| {
        let mut r = Renderer::new(&gpu, &scene, SIZE, settings(&base, mode)).unwrap();
        for i in 0..FRAMES {
            r.render(&gpu, &scene, &input(&scene, i)).unwrap();
        }
        common::assert_no_gpu_errors(&gpu);
        common::read_output_rgb8(&gpu, &r)
    };
    let fxaa = run(Antialiasing::Fxaa);
    let taa = run(Antialiasing::Taa);
    let mut ss =
        Supersampled::new(&gpu, &scene, SIZE, settings(&base, Antialiasing::Off), 4).unwrap();
    for i in 0..FRAMES {
        ss.render(&gpu, &scene, &input(&scene, i)).unwrap();
    }
    common::assert_no_gpu_errors(&gpu);
    let reference = rgb(&readback::read_rgba8(&gpu, ss.output()).unwrap());

    eprintln!(
        "boat at t = {T} s, still camera, {}x{}: boat {boat_px} px, band {band_px} px",
        SIZE.0, SIZE.1
    );
    for (name, img) in [("off", &off), ("fxaa", &fxaa), ("taa", &taa)] {
        let (map, all) = common::flip_compare(SIZE.0, SIZE.1, &reference, img);
        let v = map.to_vec();
        let in_band: f32 = v
            .iter()
            .zip(&band)
            .filter(|(_, b)| **b)
            .map(|(e, _)| *e)
            .sum::<f32>()
            / band_px as f32;
        let on_boat: f32 = v
            .iter()
            .zip(&now)
            .filter(|(_, b)| **b)
            .map(|(e, _)| *e)
            .sum::<f32>()
            / boat_px as f32;
        let abs: f32 = (0..w * h)
            .filter(|&i| band[i])
            .map(|i| {
                (0..3)
                    .map(|c| (img[3 * i + c] as f32 - reference[3 * i + c] as f32).abs())
                    .sum::<f32>()
                    / 3.0
            })
            .sum::<f32>()
            / band_px as f32;
        eprintln!(
            "{name}: FLIP mean, whole frame {:.5}, band {in_band:.5}, boat {on_boat:.5}; band mean \
             |Δ| {abs:.2} of 255",
            all.mean
        );
    }
    if let Some(dir) = std::env::var_os("TAA_GHOST_PNG") {
        let dir = std::path::Path::new(&dir);
        for (name, img) in [
            ("off", &off),
            ("fxaa", &fxaa),
            ("taa", &taa),
            ("ref", &reference),
        ] {
            common::save_rgb8(&dir.join(format!("ghost_{name}.png")), SIZE.0, SIZE.1, img);
        }
        let band_img: Vec<u8> = band
            .iter()
            .zip(&now)
            .flat_map(|(b, n)| match (b, n) {
                (true, _) => [255, 0, 0],
                (_, true) => [255, 255, 255],
                _ => [0, 0, 0],
            })
            .collect();
        common::save_rgb8(&dir.join("ghost_band.png"), SIZE.0, SIZE.1, &band_img);
    }
}
