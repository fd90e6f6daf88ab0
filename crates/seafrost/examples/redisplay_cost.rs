//! What a held frame costs when only its display settings change, for docs/PERFORMANCE.md:
//!
//! ```text
//! cargo run --release -p seafrost --example redisplay_cost [WIDTH HEIGHT]
//! ```
//!
//! The island at 40 s (its own flight), 640×360 unless told: the median wall time, to the
//! GPU's end, of a whole frame (`Renderer::render`) against the display part alone
//! (`Renderer::redisplay`: bloom, exposure, tonemap, grade, FXAA on the last HDR image), as
//! the viewer pays them when an exposure slider moves on a paused frame. 15 of each, after 5
//! warm-up frames; the exposure changes before every redisplay.

use seafrost::gpu::Gpu;
use seafrost::render::{FrameInput, Renderer};
use std::time::Instant;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<u32> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("WIDTH HEIGHT"))
        .collect();
    let size = match args[..] {
        [w, h] => (w, h),
        _ => (640, 360),
    };
    let gpu = Gpu::headless().expect("an adapter");
    let loaded = seafrost::scene_file::island::island();
    let scene = &loaded.scene;
    let mut r = Renderer::new(&gpu, scene, size, loaded.settings).expect("Renderer::new");
    let input = FrameInput::from_scene(scene, 40.0, 0, 30.0, false);
    for _ in 0..5 {
        r.render(&gpu, scene, &input).expect("render");
    }
    gpu.wait();
    let (mut frame, mut display) = (Vec::new(), Vec::new());
    for i in 0..15 {
        let t = Instant::now();
        r.render(&gpu, scene, &input).expect("render");
        gpu.wait();
        frame.push(t.elapsed().as_secs_f64() * 1e3);
        r.settings.exposure.compensation = 0.1 * (i % 5) as f32;
        let t = Instant::now();
        r.redisplay(&gpu, scene).expect("redisplay");
        gpu.wait();
        display.push(t.elapsed().as_secs_f64() * 1e3);
    }
    let (f, d) = (median(&mut frame), median(&mut display));
    println!(
        "{} ({:?}), island at 40 s, {}x{}: frame {f:.1} ms, redisplay {d:.1} ms ({:.0}x less)",
        gpu.info.name,
        gpu.info.backend,
        size.0,
        size.1,
        f / d
    );
}
