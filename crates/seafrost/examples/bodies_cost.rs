//! What the renderer's buoyant bodies cost on the CPU (`seafrost::water::float::bodies`), for
//! docs/PERFORMANCE.md:
//!
//! ```text
//! cargo run --release -p seafrost --example bodies_cost
//! ```
//!
//! 64 dynamic crates (1.2 × 0.6 × 1.2 m, moored in an 8 × 8 grid 6 m apart) on the renderer's
//! default water (the 64² FFT ocean, 9 m/s wind). It prints the minimum over repeats of:
//! one fixed step of all 64 bodies on one ocean frame (`FloatingBody::step`: the 9-point
//! plane fit, the exact submerged volume, the integration); the ocean's evaluation; a frame of
//! the renderer at 30 fps (`Bodies::prepare`: 4 steps of each body, the next run warming up
//! beside the shown one after 30 s, one ocean frame); and a cold jump to t = 90 s (the
//! bounded warm-up: 60 s of simulation), of the 64 crates and of the island's four bodies,
//! without and with the wave field (`water::float::wake`), and the island's frame with it.

use glam::Vec3;
use seafrost::scene::{Buoyant, Floating, Follow, Object, Scene};
use seafrost::water::WaterSettings;
use seafrost::water::float::bodies::{Bodies, STEP_S};
use seafrost_ocean::{BuoyancyParams, FloatingBody, Ocean};
use std::time::Instant;

fn crate_body() -> Buoyant {
    Buoyant::crate_box(Follow::Animation, 0.0)
}

fn min_ms(repeats: usize, mut f: impl FnMut()) -> f64 {
    (0..repeats)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::MAX, f64::min)
}

fn main() {
    let w = WaterSettings::default();
    let b = crate_body();
    let places: Vec<Vec3> = (0..64)
        .map(|k| {
            Vec3::new(
                (k % 8) as f32 * 6.0 - 21.0,
                0.0,
                (k / 8) as f32 * 6.0 - 21.0,
            )
        })
        .collect();

    // One step of 64 bodies on one frame.
    let mut ocean = Ocean::new(w.ocean.clone()).unwrap();
    let frame = ocean.step(10.0).clone();
    let p = BuoyancyParams::default();
    let mut bodies: Vec<FloatingBody> = places
        .iter()
        .map(|at| {
            let mut f = FloatingBody::new(
                b.half_extents,
                b.mass,
                [at.x as f64, 0.1, at.z as f64],
                [0.0, 0.0, 0.0, 1.0],
                STEP_S,
            )
            .unwrap();
            f.drag = b.drag;
            f
        })
        .collect();
    let step64 = min_ms(200, || {
        for f in &mut bodies {
            f.step(&frame, &p).unwrap();
        }
    });
    let mut t = 10.0;
    let fft = min_ms(200, || {
        t += 1.0 / 30.0;
        ocean.step(t);
    });

    // The renderer's frames.
    let mut scene = Scene::default();
    for (k, at) in places.iter().enumerate() {
        let mut o = Object {
            name: format!("crate.{k}"),
            ..Object::default()
        };
        o.transform.translation = *at;
        o.floating = Some(Floating {
            half_extents: [0.6, 0.6],
            draft: b.waterline(),
            tilt: 1.0,
            dynamic: Some(b),
        });
        scene.objects.push(o);
    }
    let mut bodies = Bodies::new();
    // Into the second run (past 30 s: two runs step side by side).
    bodies.prepare(&scene, Some(&w), 0.0, 40.0, 1.0 / 30.0);
    let mut frame_t = 40.0f32;
    let mut steps = 0;
    let per_frame = min_ms(120, || {
        frame_t += 1.0 / 30.0;
        bodies.prepare(&scene, Some(&w), 0.0, frame_t, 1.0 / 30.0);
        steps = bodies.steps_last_frame;
    });
    let cold = min_ms(3, || {
        let mut fresh = Bodies::new();
        fresh.prepare(&scene, Some(&w), 0.0, 90.0, 1.0 / 30.0);
    });
    let island = seafrost::scene_file::island::island();
    let level = island.scene.sea.level;
    let island_cold = min_ms(3, || {
        let mut fresh = Bodies::new();
        fresh.prepare(
            &island.scene,
            Some(&island.settings.water),
            level,
            90.0,
            1.0 / 30.0,
        );
    });
    // The island with the wave field (docs/INTERACTION.md): a frame at 30 fps while playing,
    // and the cold jump (the fields of two epochs: 60 s and 30 s of steps).
    let worlds = |tau: f32| seafrost::render::prepare::object_worlds(&island.scene, tau, None);
    let wake = Some((&island.settings.interaction, &worlds as _));
    let island_cold_field = min_ms(3, || {
        let mut fresh = Bodies::new();
        fresh.prepare_with_wake(
            &island.scene,
            Some(&island.settings.water),
            wake,
            level,
            90.0,
            1.0 / 30.0,
        );
    });
    let mut played = Bodies::new();
    let mut play_t = 40.0f32;
    let s = &island.settings;
    played.prepare_with_wake(
        &island.scene,
        Some(&s.water),
        wake,
        level,
        play_t,
        1.0 / 30.0,
    );
    let mut field_steps = 0;
    let island_frame_field = min_ms(120, || {
        play_t += 1.0 / 30.0;
        played.prepare_with_wake(
            &island.scene,
            Some(&s.water),
            wake,
            level,
            play_t,
            1.0 / 30.0,
        );
        field_steps = field_steps.max(played.field_steps_last_frame);
    });
    // The viewer's dropped crate (key C) into the played island with the field: its first
    // frame with the bodies carried on (`Renderer::carry_bodies_from`) and from cold.
    let mut dropped = island.scene.clone();
    let at = glam::Vec3::new(140.0, level + 3.5, 10.0);
    let release = play_t + seafrost::water::float::bodies::STEP_S as f32;
    seafrost::scene::buoyant::add_dropped_crate(&mut dropped, at, 0.3, release);
    let worlds_dropped = |tau: f32| seafrost::render::prepare::object_worlds(&dropped, tau, None);
    let wake_dropped = Some((&s.interaction, &worlds_dropped as _));
    let drop_t = play_t + 1.0 / 30.0;
    let drop_frame = |b: &mut Bodies| {
        b.prepare_with_wake(
            &dropped,
            Some(&s.water),
            wake_dropped,
            level,
            drop_t,
            1.0 / 30.0,
        )
    };
    let start = std::time::Instant::now();
    drop_frame(&mut played);
    let drop_carried = start.elapsed().as_secs_f64() * 1e3;
    let drop_cold = min_ms(3, || drop_frame(&mut Bodies::new()));
    let mut played0 = Bodies::new();
    let mut play0_t = 40.0f32;
    played0.prepare(&island.scene, Some(&s.water), level, play0_t, 1.0 / 30.0);
    let island_frame = min_ms(120, || {
        play0_t += 1.0 / 30.0;
        played0.prepare(&island.scene, Some(&s.water), level, play0_t, 1.0 / 30.0);
    });
    println!("64 bodies, one fixed step (1/120 s) on one ocean frame: {step64:.3} ms");
    println!("64² FFT ocean evaluation: {fft:.3} ms");
    println!(
        "renderer frame at 30 fps, 64 bodies, two runs ({steps} body steps, one ocean frame): {per_frame:.3} ms"
    );
    println!("cold jump to t = 90 s (60 s warm-up, 64 bodies): {cold:.1} ms");
    println!("cold jump to t = 90 s, the island (boat and 3 floats): {island_cold:.1} ms");
    println!("cold jump to t = 90 s, the island with the wave field: {island_cold_field:.1} ms");
    println!(
        "island frame at 30 fps from 40 s, minimum: {island_frame:.3} ms without the field, {island_frame_field:.3} ms with it (up to {field_steps} field steps a frame)"
    );
    println!(
        "a crate dropped into the played island at {drop_t:.2} s, its first frame: {drop_carried:.2} ms carried on (one run), {drop_cold:.1} ms from cold"
    );
}
