//! `[render.water] time_scale`: the water's clock against the scene's. At 0 the waves hold their
//! state of t = 0 (the temporal-stability measure of docs/QUALITY.md needs still water under a
//! moving sun); at 1 they move.

use crate::common;
use crate::transparent_water::{pool, settings};

fn frame(time: f32, time_scale: f32) -> Vec<[f32; 4]> {
    let gpu = common::gpu();
    let mut st = settings(true);
    st.water.time_scale = time_scale;
    let scene = pool(None);
    let r = common::render_scene(&gpu, &scene, st, time, (common::W, common::H));
    let hdr = common::read_hdr(&gpu, &r);
    common::assert_no_gpu_errors(&gpu);
    hdr
}

fn mean_change(a: &[[f32; 4]], b: &[[f32; 4]]) -> f32 {
    let d: f32 = a
        .iter()
        .zip(b)
        .map(|(p, q)| (0..3).map(|c| (p[c] - q[c]).abs()).sum::<f32>())
        .sum();
    d / a.len() as f32
}

#[test]
fn time_scale_zero_holds_the_waves() {
    let (a, b) = (frame(0.5, 0.0), frame(2.0, 0.0));
    let held = mean_change(&a, &b);
    let (c, d) = (frame(0.5, 1.0), frame(2.0, 1.0));
    let moving = mean_change(&c, &d);
    eprintln!("mean change 0.5 s -> 2 s: held {held:.3e}, moving {moving:.3e}");
    assert!(moving > 1e-3, "the measure sees the waves move: {moving}");
    assert!(
        held < 1e-4 * moving.max(1.0),
        "held water still changes: {held}"
    );
}
