//! Stills of the island from fixed poses, for the underwater pictures of `docs/WATER.md`:
//! `cargo run --release -p seafrost --example underwater_shots -- OUT.png W H CX CY CZ TX TY TZ [T] [WARMUP]`
//! renders the embedded island at time T (default 0) from camera (CX, CY, CZ) looking at
//! (TX, TY, TZ), after WARMUP frames at 30 fps (default 2; the lens' drops need the frames
//! before).

use glam::Vec3;
use seafrost::gpu::{Gpu, readback};
use seafrost::render::{FrameInput, Renderer};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 10 {
        eprintln!("usage: underwater_shots OUT.png W H CX CY CZ TX TY TZ [T] [WARMUP]");
        std::process::exit(2);
    }
    let f = |i: usize| -> f32 { a[i].parse().expect("a number") };
    let (w, h) = (f(2) as u32, f(3) as u32);
    let cam = Vec3::new(f(4), f(5), f(6));
    let target = Vec3::new(f(7), f(8), f(9));
    let t = a
        .get(10)
        .map(|v| v.parse().expect("time"))
        .unwrap_or(0.0f32);
    let warmup = a
        .get(11)
        .map(|v| v.parse().expect("frames"))
        .unwrap_or(2u64);
    let loaded = seafrost::scene_file::island::island();
    let mut scene = loaded.scene;
    if std::env::var_os("LIST").is_some() {
        for o in &scene.objects {
            println!("{} {:?}", o.name, o.transform.translation);
        }
    }
    scene.camera.path = seafrost::scene::CameraPath::fixed(cam, target);
    let mut settings = loaded.settings;
    // Quick looks: RAYS=off|INTENSITY, WATER=clear_ocean|coastal.
    match std::env::var("RAYS").as_deref() {
        Ok("off") => settings.underwater.god_rays = false,
        Ok(v) => settings.underwater.god_ray_intensity = v.parse().expect("RAYS: a number"),
        Err(_) => {}
    }
    if let Ok(v) = std::env::var("PLANES") {
        settings.underwater.god_ray_planes = v.parse().expect("PLANES: a number");
    }
    if let Ok(v) = std::env::var("REACH") {
        settings.underwater.god_ray_distance = v.parse().expect("REACH: a number");
    }
    use seafrost::water::underwater::WaterType;
    match std::env::var("WATER").as_deref() {
        Ok("clear_ocean") => settings.underwater.water_type = WaterType::ClearOcean,
        Ok("coastal") => settings.underwater.water_type = WaterType::Coastal,
        _ => {}
    }
    let gpu = Gpu::headless().expect("adapter");
    let mut r = Renderer::new(&gpu, &scene, (w, h), settings).expect("renderer");
    let dt = 1.0 / 30.0;
    // AT_SURFACE=DY: the eye DY metres above the surface under it (known after a frame).
    let at_surface: Option<f32> = std::env::var("AT_SURFACE")
        .ok()
        .map(|v| v.parse().expect("DY"));
    let mut lift = 0.0f32;
    for k in 0..=warmup {
        let time = t - (warmup - k) as f32 * dt;
        let mut input = FrameInput::from_scene(&scene, time, 0, 30.0, false);
        input.frame_index = k;
        for pose in [&mut input.camera, &mut input.prev_camera] {
            pose.position.y += lift;
            pose.target.y += lift;
        }
        r.render(&gpu, &scene, &input).expect("render");
        if let (Some(dy), Some(w)) = (at_surface, r.water_surface()) {
            use seafrost_ocean::WaterSurface;
            let h = scene.sea.level + w.height_at(cam.x, cam.z);
            lift = h + dy - cam.y;
        }
    }
    gpu.check_errors().expect("no wgpu errors");
    let rgba = readback::read_rgba8(&gpu, r.output()).expect("readback");
    image::save_buffer(&a[1], &rgba, w, h, image::ExtendedColorType::Rgba8).expect("write png");
    println!("{} skipped: {:?}", a[1], r.stats.skipped);
}
