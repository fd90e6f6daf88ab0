//! The frost layer's cost: extra GPU time per covered pixel of the frozen material against the
//! plain one, on whatever adapter runs the test (the numbers in `docs/FROZEN.md` and
//! `docs/PERFORMANCE.md` are from Mesa lavapipe).
//!
//! Ignored by default (it measures, it does not check):
//! `WGPU_BACKEND=vulkan cargo test --release -p seafrost --test scene_and_frozen -- --ignored --nocapture frozen_cost`
//!
//! A wall fills the view (`frozen::scenes::cost_wall`), plain or frozen, for each shading model;
//! each configuration renders `FRAMES` frames after a warm-up, and the median GPU time of the
//! scene passes (`scene.prepass` + `scene.opaque`, per-pass timestamp queries) is divided by the
//! pixel count. The extra cost is frozen − plain.

use crate::common;

use seafrost::frozen::scenes;
use seafrost::render::{FrameInput, Renderer};
use seafrost::scene::ShadingModel;
use std::time::Instant;

const FRAMES: usize = 41;
const SIZE: (u32, u32) = (640, 360);

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// Median per-frame (prepass ms, opaque ms, wall-clock ms) of the plain and the frozen wall,
/// rendering the two alternately so that drifting machine load hits both alike.
fn measure(gpu: &seafrost::gpu::Gpu, model: ShadingModel) -> [(f64, f64, f64); 3] {
    let scenes = [
        scenes::cost_wall(model, false),
        scenes::cost_wall(model, true),
    ];
    let mut rs: Vec<Renderer> = scenes
        .iter()
        .map(|scene| {
            let mut settings = common::image_settings();
            // Only the scene passes matter here; keep the rest cheap and constant.
            settings.bloom.enabled = false;
            settings.exposure.auto = false;
            Renderer::new(gpu, scene, SIZE, settings).expect("renderer")
        })
        .collect();
    let mut acc = vec![(Vec::new(), Vec::new(), Vec::new()); 2];
    for i in 0..(FRAMES + 3) {
        for k in 0..2 {
            let input = FrameInput::from_scene(&scenes[k], 0.0, i as u64, 30.0, true);
            let t0 = Instant::now();
            rs[k].render(gpu, &scenes[k], &input).expect("render");
            rs[k].finish_timings(gpu);
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            if i < 3 {
                continue;
            }
            let r = &rs[k];
            if i == FRAMES + 2 && std::env::var("FROST_COST_VERBOSE").is_ok() {
                eprintln!("  frozen={k}: {:?}", r.gpu_times);
            }
            let get = |name: &str| r.gpu_times.iter().find(|(n, _)| n == name).map(|(_, t)| *t);
            acc[k].2.push(ms);
            if let (Some(p), Some(o)) = (get("scene.prepass"), get("scene.opaque")) {
                acc[k].0.push(p);
                acc[k].1.push(o);
            }
        }
    }
    common::assert_no_gpu_errors(gpu);
    // The frozen wall is frozen everywhere (so the difference is the layer's cost per pixel).
    let (a, b) = (common::read_hdr(gpu, &rs[0]), common::read_hdr(gpu, &rs[1]));
    let differ = a.iter().zip(&b).filter(|(x, y)| x != y).count();
    assert!(
        differ as f64 > 0.95 * a.len() as f64,
        "only {differ} of {} pixels are frosted",
        a.len()
    );
    let m = |v: &Vec<f64>| {
        if v.is_empty() {
            f64::NAN
        } else {
            median(v.clone())
        }
    };
    // The median of the per-pair differences (frozen − plain, frames rendered back to back)
    // rejects load spikes better than the difference of medians.
    let pair = |f: fn(&(Vec<f64>, Vec<f64>, Vec<f64>)) -> Vec<f64>| {
        let (a, b) = (f(&acc[0]), f(&acc[1]));
        let d: Vec<f64> = a.iter().zip(&b).map(|(x, y)| y - x).collect();
        if d.is_empty() { f64::NAN } else { median(d) }
    };
    let gpu_diff = pair(|a| a.0.iter().zip(&a.1).map(|(p, o)| p + o).collect());
    let wall_diff = pair(|a| a.2.clone());
    [
        (m(&acc[0].0), m(&acc[0].1), m(&acc[0].2)),
        (m(&acc[1].0), m(&acc[1].1), m(&acc[1].2)),
        (gpu_diff, wall_diff, 0.0),
    ]
}

#[test]
#[ignore = "measurement; run with --ignored --nocapture"]
fn frozen_material_cost_per_pixel() {
    let gpu = common::gpu();
    let px = (SIZE.0 * SIZE.1) as f64;
    eprintln!(
        "adapter: {} ({:?}), timestamps: {}, {}x{}, {FRAMES} frames",
        gpu.info.name,
        gpu.info.backend,
        gpu.has_timestamps(),
        SIZE.0,
        SIZE.1
    );
    eprintln!(
        "model       | plain: prepass + opaque ms | frozen: prepass + opaque ms | extra GPU ns/pixel | extra wall ns/pixel"
    );
    let quick = std::env::var("FROST_COST_QUICK").is_ok();
    let models: &[ShadingModel] = if quick {
        &[ShadingModel::Ggx]
    } else {
        &[
            ShadingModel::Ggx,
            ShadingModel::BlinnPhong,
            ShadingModel::Foliage,
        ]
    };
    for &model in models {
        let [(p0, o0, _), (p1, o1, _), (gd, wd, _)] = measure(&gpu, model);
        eprintln!(
            "{:<11} | {:>7.2} = {:.2} + {:.2} | {:>7.2} = {:.2} + {:.2} | {:>8.1} | {:>8.1}",
            format!("{model:?}"),
            p0 + o0,
            p0,
            o0,
            p1 + o1,
            p1,
            o1,
            gd * 1e6 / px,
            wd * 1e6 / px
        );
    }
}
