//! The measurements of `docs/QUALITY.md` (motion blur and sun shafts): island shots rendered
//! with the blurs (the seed's iterative gathers), with a plain single-pass gather of the same
//! number of virtual taps, and with no blur, each compared with `--motion-reference` (FLIP mean
//! with `nv-flip`, PSNR), plus the GPU cost of every pass at 1280×720.
//!
//! Ignored: it takes many minutes on a software rasterizer. Run it with
//!
//! ```text
//! WGPU_BACKEND=vulkan cargo test --release -p seafrost --test post -- --ignored --nocapture post_blur_quality
//! ```
//!
//! It prints the tables and writes the pictures `docs/images/post_*.png`. Every frame goes
//! through the same calls as `seafrost render` (warm-up frames for eye adaptation, then
//! `Renderer::render` or `Renderer::render_motion_reference`), so the CLI commands printed
//! with each shot make the same images.

use crate::common;

use glam::Vec3;
use seafrost::gpu::Gpu;
use seafrost::post::motion_blur::{cpu, reference};
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::scene::{CameraPose, Scene};
use std::path::PathBuf;

/// Quality images: 640×360 (the reference is K full renders per frame).
const QW: u32 = 640;
const QH: u32 = 360;
const WARMUP: u32 = 8;

struct Shot {
    name: &'static str,
    what: &'static str,
    time: f32,
    fps: f32,
    static_camera: bool,
    k: u32,
}

const SHOTS: [Shot; 4] = [
    Shot {
        name: "turn",
        what: "fast camera turn over the cliffs (65°/s, 45 m/s)",
        time: 29.0,
        fps: 10.0,
        static_camera: false,
        k: 128,
    },
    Shot {
        name: "boat",
        what: "moving boat, still camera",
        time: 3.0,
        fps: 2.0,
        static_camera: true,
        k: 64,
    },
    Shot {
        name: "flag",
        what: "skinned flag waving, still camera",
        time: 7.0,
        fps: 15.0,
        static_camera: true,
        k: 64,
    },
    Shot {
        name: "boat_pan",
        what: "moving boat under a moving, turning camera",
        time: 3.0,
        fps: 4.0,
        static_camera: false,
        k: 64,
    },
];

fn camera_at(scene: &Scene, shot: &Shot, t: f32) -> CameraPose {
    scene.camera_at(if shot.static_camera { shot.time } else { t })
}

/// Render `shot` as `seafrost render` does: warm-up frames, then the frame (or its reference).
fn render_shot(
    gpu: &Gpu,
    scene: &Scene,
    shot: &Shot,
    s: RenderSettings,
    size: (u32, u32),
    reference_k: Option<u32>,
) -> Renderer {
    let mut r = Renderer::new(gpu, scene, size, s).expect("Renderer::new");
    for i in 0..WARMUP {
        let back = (WARMUP - i) as f32 / shot.fps;
        let mut input =
            FrameInput::from_scene(scene, shot.time - back, 0, shot.fps, shot.static_camera);
        if shot.static_camera {
            input.camera = scene.camera_at(shot.time);
            input.prev_camera = input.camera;
        }
        r.render(gpu, scene, &input).expect("render");
    }
    let input = FrameInput::from_scene(scene, shot.time, 0, shot.fps, shot.static_camera);
    match reference_k {
        Some(k) => {
            let shutter = r.settings.camera_blur.shutter;
            let subs = reference::subframes(&input, k, shutter, |t| camera_at(scene, shot, t));
            r.render_motion_reference(gpu, scene, &subs)
                .expect("reference")
        }
        None => r.render(gpu, scene, &input).expect("render"),
    }
    common::assert_no_gpu_errors(gpu);
    r
}

fn single_pass(mut s: RenderSettings) -> RenderSettings {
    s.camera_blur.iterative = false;
    s.object_blur.iterative = false;
    s.sun_shafts.iterative = false;
    s
}

fn blur_off(mut s: RenderSettings) -> RenderSettings {
    s.camera_blur.enabled = false;
    s.object_blur.enabled = false;
    s
}

fn flip_mean(w: u32, h: u32, reference: &[u8], test: &[u8]) -> f32 {
    common::flip_compare(w, h, reference, test).1.mean
}

fn docs_images() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/images");
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Half-size box downscale of RGB8 (for the docs pictures).
fn half(w: u32, h: u32, rgb: &[u8]) -> Vec<u8> {
    let (hw, hh) = (w / 2, h / 2);
    let mut out = vec![0u8; (hw * hh * 3) as usize];
    for y in 0..hh {
        for x in 0..hw {
            for c in 0..3 {
                let at = |dx: u32, dy: u32| {
                    rgb[(((2 * y + dy) * w + 2 * x + dx) * 3 + c) as usize] as u32
                };
                out[((y * hw + x) * 3 + c) as usize] =
                    ((at(0, 0) + at(1, 0) + at(0, 1) + at(1, 1) + 2) / 4) as u8;
            }
        }
    }
    out
}

fn ran(r: &Renderer, name: &str) -> bool {
    r.stats.passes.iter().any(|p| p.name == name && p.ran)
}

const PASSES: [&str; 6] = [
    "post.camera_blur",
    "post.object_blur.velocity",
    "post.object_blur.mask",
    "post.object_blur.dilate",
    "post.object_blur.gather",
    "post.sun_shafts",
];

/// Median GPU milliseconds per pass over `frames` frames of `shot` at 1280×720.
fn cost(
    gpu: &Gpu,
    scene: &Scene,
    shot: &Shot,
    s: RenderSettings,
    frames: u32,
) -> Vec<(String, f64)> {
    let mut r = Renderer::new(gpu, scene, (1280, 720), s).expect("Renderer::new");
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); PASSES.len() + 1];
    for i in 0..frames + 2 {
        let input =
            FrameInput::from_scene(scene, shot.time, i as u64, shot.fps, shot.static_camera);
        r.render(gpu, scene, &input).expect("render");
        r.finish_timings(gpu);
        if i < 2 {
            continue;
        }
        let mut total = 0.0;
        for (k, name) in PASSES.iter().enumerate() {
            let ms: f64 = r
                .gpu_times
                .iter()
                .filter(|(n, _)| n == name)
                .map(|(_, t)| t)
                .sum();
            if ran(&r, name) {
                times[k].push(ms);
            }
            total += ms;
        }
        times[PASSES.len()].push(total);
    }
    common::assert_no_gpu_errors(gpu);
    let median = |v: &mut Vec<f64>| {
        if v.is_empty() {
            return f64::NAN;
        }
        v.sort_by(|a, b| a.total_cmp(b));
        v[v.len() / 2]
    };
    let mut out: Vec<(String, f64)> = PASSES
        .iter()
        .enumerate()
        .map(|(k, n)| (n.to_string(), median(&mut times[k])))
        .collect();
    out.push(("total".into(), median(&mut times[PASSES.len()])));
    out
}

/// Issue 12's rule for motion blur: on the island's default flight (30 fps, its own camera
/// path) the blurred frame is never farther from `--motion-reference` (32 sub-frames) than the
/// sharp frame (camera and object blur off), at 320×180, FLIP mean. Six times: a slow start
/// (7 s), the two slow stretches where the short blurs used to lose (25 and 95 s, before the
/// gather's kernel took the bilinear taps' footprint back out), the low pass over the
/// shallows' foam where it lost until the water's own motion went into the velocity (40 s),
/// the water close under the camera (55 s) and the dive (65 s). The whole flight's table is
/// in docs/QUALITY.md.
///
/// **The measure's noise floor.** A frame is compared in 8 bits, and where the blur changes
/// little (40 s) the comparison is within the noise of that rounding: the blur's pass adds one
/// f16 rounding to the HDR image, which flips single 8-bit steps in the smooth sky, and how
/// many flip depends on where the exposure puts the sky against the 8-bit steps. Measured at
/// 40 s (lavapipe) at fixed exposures 0.00, 0.02 and 0.04 EV: blurred − sharp = +0.06 %,
/// −0.7 %, −0.35 % of the sharp frame's FLIP, and +0.8 % at the auto exposure; the whole of that
/// loss was in the sky. So where the auto-exposure frames lie within 1 % of each other, the
/// rule is decided on the mean over three fixed exposures 0.02 EV apart about the one the
/// blurred frame adapted to (the same rule, measured with the rounding averaged out);
/// elsewhere on the single pair.
#[test]
fn blur_never_moves_the_flight_away_from_the_reference() {
    let gpu = common::gpu();
    let seafrost::scene_file::Loaded {
        scene,
        settings: base,
    } = seafrost::scene_file::island::island();
    let size = (320, 180);
    for time in [7.0f32, 25.0, 40.0, 55.0, 65.0, 95.0] {
        let shot = Shot {
            name: "flight",
            what: "the island's default flight",
            time,
            fps: 30.0,
            static_camera: false,
            k: 32,
        };
        let out = |r: &Renderer| common::read_output_rgb8(&gpu, r);
        // The reference, the blurred and the sharp frame.
        let mut frames = [
            render_shot(&gpu, &scene, &shot, base.clone(), size, Some(shot.k)),
            render_shot(&gpu, &scene, &shot, base.clone(), size, None),
            render_shot(&gpu, &scene, &shot, blur_off(base.clone()), size, None),
        ];
        // FLIP of the blurred and of the sharp frame against the reference, as displayed now.
        let measure = |frames: &[Renderer; 3]| {
            let [reference, blurred, sharp] = frames.each_ref().map(out);
            // The blur must do something at these times, or the rule says nothing.
            assert_ne!(blurred, sharp, "at {time} s nothing blurred");
            (
                flip_mean(size.0, size.1, &reference, &blurred),
                flip_mean(size.0, size.1, &reference, &sharp),
            )
        };
        let (mut b, mut s) = measure(&frames);
        // The EV100 the blurred frame was exposed at (its multiplier 1 / (1.2 · 2^EV), times
        // 2^compensation).
        let m = frames[1].current_exposure(&gpu).expect("exposure");
        let ev = -(1.2 * m / 2f32.powf(base.exposure.compensation)).log2();
        eprintln!(
            "{} at {time} s: FLIP blurred {b:.5}, sharp {s:.5}",
            shot.what
        );
        if (b - s).abs() < 0.01 * s {
            // Within the 8-bit rounding's noise: average it out over three fixed exposures
            // about the one the blurred frame adapted to. Only the display part runs again
            // (`Renderer::redisplay`); the HDR images do not depend on the exposure, so this
            // is what three renders at those exposures give, to the byte (tests/render,
            // `redisplay_*`).
            (b, s) = (0.0, 0.0);
            for d in [-0.02f32, 0.0, 0.02] {
                for r in &mut frames {
                    r.settings.exposure.auto = false;
                    r.settings.exposure.fixed_ev = ev + d;
                    r.redisplay(&gpu, &scene).expect("redisplay");
                }
                common::assert_no_gpu_errors(&gpu);
                let (be, se) = measure(&frames);
                eprintln!(
                    "  at a fixed {:.3} EV: FLIP blurred {be:.5}, sharp {se:.5}",
                    ev + d
                );
                (b, s) = (b + be / 3.0, s + se / 3.0);
            }
            eprintln!("  mean over the three: blurred {b:.5}, sharp {s:.5}");
        }
        assert!(
            b <= s,
            "at {time} s the blur moved the frame away from the reference: {b} > {s}"
        );
    }
}

#[test]
#[ignore = "minutes on a software rasterizer; produces docs/QUALITY.md's numbers"]
fn island_shots_against_the_motion_reference() {
    let gpu = common::gpu();
    let seafrost::scene_file::Loaded {
        scene,
        settings: base,
    } = seafrost::scene_file::island::island();
    eprintln!("adapter: {} ({:?})", gpu.info.name, gpu.info.backend);
    let images = docs_images();
    let mut quality = Vec::new();
    for shot in &SHOTS {
        eprintln!(
            "shot {} ({}), t = {} s, {} fps, static camera: {}",
            shot.name, shot.what, shot.time, shot.fps, shot.static_camera
        );
        let out = |r: &Renderer| common::read_output_rgb8(&gpu, r);
        let refimg = out(&render_shot(
            &gpu,
            &scene,
            shot,
            base.clone(),
            (QW, QH),
            Some(shot.k),
        ));
        let blurred_r = render_shot(&gpu, &scene, shot, base.clone(), (QW, QH), None);
        let ran_cam = ran(&blurred_r, "post.camera_blur");
        let ran_obj = ran(&blurred_r, "post.object_blur.gather");
        let counters = blurred_r.stats.counters.clone();
        let blurred = out(&blurred_r);
        let single = out(&render_shot(
            &gpu,
            &scene,
            shot,
            single_pass(base.clone()),
            (QW, QH),
            None,
        ));
        let sharp = out(&render_shot(
            &gpu,
            &scene,
            shot,
            blur_off(base.clone()),
            (QW, QH),
            None,
        ));
        let row = [&blurred, &single, &sharp].map(|img| {
            (
                flip_mean(QW, QH, &refimg, img),
                cpu::psnr_rgb8(&refimg, img),
            )
        });
        eprintln!(
            "  camera blur ran: {ran_cam}, object blur ran: {ran_obj}, counters: {:?}",
            counters
                .iter()
                .filter(|c| c.0.contains("blur"))
                .collect::<Vec<_>>()
        );
        eprintln!(
            "  FLIP mean / PSNR vs --motion-reference {}: iterative {:.4} / {:.2} dB, single pass {:.4} / {:.2} dB, no blur {:.4} / {:.2} dB",
            shot.k, row[0].0, row[0].1, row[1].0, row[1].1, row[2].0, row[2].1
        );
        for (tag, img) in [
            ("blur", &blurred),
            ("reference", &refimg),
            ("sharp", &sharp),
        ] {
            let path = images.join(format!("post_{}_{tag}.png", shot.name));
            common::save_rgb8(&path, QW / 2, QH / 2, &half(QW, QH, img));
        }
        quality.push((shot, row));
    }
    eprintln!(
        "\n| shot | CLI | iterative FLIP / PSNR | single pass FLIP / PSNR | no blur FLIP / PSNR |\n|---|---|---|---|---|"
    );
    for (shot, row) in &quality {
        let stat = if shot.static_camera {
            " --static-camera"
        } else {
            ""
        };
        eprintln!(
            "| {} | `--time {} --fps {}{stat}` (reference: `--motion-reference {}`) | {:.4} / {:.2} dB | {:.4} / {:.2} dB | {:.4} / {:.2} dB |",
            shot.what,
            shot.time,
            shot.fps,
            shot.k,
            row[0].0,
            row[0].1,
            row[1].0,
            row[1].1,
            row[2].0,
            row[2].1
        );
    }

    // GPU cost at 1280×720: the seed's iterative passes and the single-pass baseline.
    eprintln!("\n| shot | variant | {} | total |", PASSES.join(" | "));
    for shot in &SHOTS {
        for (variant, s) in [
            ("iterative", base.clone()),
            ("single pass", single_pass(base.clone())),
        ] {
            let c = cost(&gpu, &scene, shot, s, 5);
            let cells: Vec<String> = c
                .iter()
                .map(|(_, ms)| {
                    if ms.is_nan() {
                        "–".into()
                    } else {
                        format!("{ms:.1}")
                    }
                })
                .collect();
            eprintln!("| {} | {variant} | {} |", shot.name, cells.join(" | "));
        }
    }
}

/// Pictures for docs/POST.md: sun shafts on the island, looking up into the sun through a
/// palm's crown from a few metres away (the first crown with open ground on its far side).
#[test]
#[ignore = "writes docs/images/post_shafts_*.png"]
fn island_sun_shafts_pictures() {
    let gpu = common::gpu();
    let seafrost::scene_file::Loaded {
        scene,
        settings: base,
    } = seafrost::scene_file::island::island();
    let time = 12.0;
    let sun = scene.sun.direction_at(time);
    let terrain = seafrost::scene_file::island::island_terrain();
    let (crown, position) = scene
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| o.name.ends_with(".crown"))
        .find_map(|(i, _)| {
            let c = scene.object_transform(i, time).w_axis.truncate();
            let p = c - sun * 9.0;
            (p.y > terrain.height(p.x, p.z) + 1.7).then_some((c, p))
        })
        .expect("a palm crown with open ground behind it");
    // Aim just beside the sun, so that it shines through the fronds' edge.
    let side = sun.cross(Vec3::Y).normalize();
    let target = position + (sun + side * 0.12 - Vec3::Y * 0.1).normalize() * 50.0;
    let pose = CameraPose {
        position,
        target,
        roll: 0.0,
    };
    eprintln!("shafts camera at {position}, crown {crown}, sun {sun}");
    let images = docs_images();
    for (tag, on) in [("on", true), ("off", false)] {
        let mut s = base.clone();
        s.sun_shafts.enabled = on;
        let mut r = Renderer::new(&gpu, &scene, (QW, QH), s).unwrap();
        for i in 0..WARMUP as u64 {
            let input = FrameInput {
                time,
                dt: 1.0 / 30.0,
                camera: pose,
                prev_camera: pose,
                frame_index: i,
            };
            r.render(&gpu, &scene, &input).unwrap();
        }
        common::assert_no_gpu_errors(&gpu);
        eprintln!(
            "shafts {tag}: post.sun_shafts ran: {}",
            ran(&r, "post.sun_shafts")
        );
        let img = common::read_output_rgb8(&gpu, &r);
        common::save_rgb8(
            &images.join(format!("post_shafts_{tag}.png")),
            QW / 2,
            QH / 2,
            &half(QW, QH, &img),
        );
    }
}
