//! Pictures of the frost layer: `cargo run --release -p seafrost --example frozen_shots -- OUT_DIR [W H]`.
//!
//! Writes the frozen props at noon, sunset and night (and unfrozen at noon), and frames of the
//! freeze/thaw loop, as PNGs.

use seafrost::frozen::scenes;
use seafrost::gpu::{Gpu, readback};
use seafrost::render::{FrameInput, Renderer};
use seafrost::scene::Scene;

fn shot(gpu: &Gpu, scene: &Scene, time: f32, size: (u32, u32), path: &std::path::Path) {
    let settings = seafrost::render::RenderSettings::default();
    let mut r = Renderer::new(gpu, scene, size, settings).expect("renderer");
    let input = FrameInput::from_scene(scene, time, 0, 30.0, false);
    r.render(gpu, scene, &input).expect("render");
    gpu.check_errors().expect("no wgpu errors");
    let rgba = readback::read_rgba8(gpu, r.output()).expect("readback");
    image::save_buffer(path, &rgba, size.0, size.1, image::ExtendedColorType::Rgba8)
        .expect("write png");
    println!("{}", path.display());
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let out = std::path::PathBuf::from(
        args.get(1)
            .map(String::as_str)
            .unwrap_or("target/frozen_shots"),
    );
    let w: u32 = args.get(2).and_then(|v| v.parse().ok()).unwrap_or(320);
    let h: u32 = args.get(3).and_then(|v| v.parse().ok()).unwrap_or(180);
    std::fs::create_dir_all(&out).unwrap();
    let gpu = Gpu::headless().expect("adapter");
    for (name, hour) in [("noon", 12.5), ("sunset", 17.6), ("night", 23.0)] {
        shot(
            &gpu,
            &scenes::props(hour, 1.0),
            0.0,
            (w, h),
            &out.join(format!("frozen_{name}.png")),
        );
    }
    shot(
        &gpu,
        &scenes::props(12.5, 0.0),
        0.0,
        (w, h),
        &out.join("frozen_off_noon.png"),
    );
    let mut close = scenes::props(12.5, 1.0);
    close.camera.path = seafrost::scene::CameraPath::fixed(
        glam::Vec3::new(-0.2, 1.1, 1.6),
        glam::Vec3::new(-1.2, 0.6, 0.0),
    );
    shot(&gpu, &close, 0.0, (w, h), &out.join("frozen_close.png"));
    shot(
        &gpu,
        &scenes::cost_wall(seafrost::scene::ShadingModel::Ggx, true),
        0.0,
        (w, h),
        &out.join("frozen_cost_wall.png"),
    );
    let lp = scenes::freeze_loop();
    for t in [0.0, 0.6, 1.0, 1.4, 2.5, 3.8] {
        shot(
            &gpu,
            &lp,
            t,
            (w, h),
            &out.join(format!("frozen_loop_{:03}.png", (t * 10.0) as u32)),
        );
    }
}
