//! Spray and splashes (issue 13 part 3): emitters fed by per-frame bursts
//! (`seafrost::particles::spray`) on the GPU against their CPU twin, and end to end through
//! the renderer: splash counts rise with impact speed; the island's boat throws spray at its
//! bow.

use crate::common::{assert_no_gpu_errors, gpu};
use glam::Vec3;
use seafrost::gpu::{Gpu, readback};
use seafrost::particles::cpu::Particle;
use seafrost::particles::spray::{FedCpu, splash_emitter};
use seafrost::particles::{Particles, WaterSurface};
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::scene::{Animation, Camera, CameraPath, Material, MeshData, Object, Scene};
use seafrost::water::spray::{Burst, BurstKind};

fn read_particles(gpu: &Gpu, p: &Particles) -> Vec<Particle> {
    let n = p.layout().unwrap().total as usize;
    let words = readback::read_buffer_f32(gpu, p.particle_buffer().unwrap(), n * 8).unwrap();
    words
        .chunks_exact(8)
        .map(|w| Particle {
            pos: [w[0], w[1], w[2]],
            age: w[3].to_bits(),
            vel: [w[4], w[5], w[6]],
            id: w[7].to_bits(),
        })
        .collect()
}

/// Frame `i`'s bursts: a few places, counts that change per frame (some frames none).
fn bursts(i: u32) -> Vec<Burst> {
    if i % 5 == 3 {
        return vec![];
    }
    (0..(1 + i % 4))
        .map(|b| Burst {
            kind: BurstKind::Hull,
            position: Vec3::new(b as f32 * 2.0 - 3.0, 0.05, i as f32 * 0.3),
            velocity: Vec3::new(0.5 * b as f32, 3.0 + 0.2 * i as f32, -0.4),
            spread: 0.4 + 0.1 * b as f32,
            count: 7 + 13 * ((i + b) % 6),
        })
        .collect()
}

/// The GPU spawns from bursts as the twin does: over 40 frames at 30 fps (4 steps each) after
/// a first frame that restarts the clock at 1 s, with frames of no bursts and a jump back to
/// 0.5 s at frame 25 (a restart: slots cleared, the counter from 0), every
/// slot holds the same particle (age and spawn index), position and velocity within 0.1 mm
/// and 0.1 mm/s (the tolerance of the scene emitters' twin test: f32 rounding and the GPU's
/// sin, cos, pow), and the births counted are the bursts' sums.
#[test]
fn gpu_spawns_from_bursts_as_the_cpu_twin() {
    let gpu = gpu();
    let e = splash_emitter();
    let layouts = seafrost::frame::FrameLayouts::new(&gpu.device);
    let mut p = Particles::new(&gpu, &layouts.frame);
    let mut cpu = FedCpu::new(&e);
    let flat = WaterSurface {
        displacement: None,
        tile: (1.0, 1.0),
        sea_level: 0.0,
        ceiling: 0.0,
        foam: None,
    };
    let view = seafrost::particles::SortView {
        position: Vec3::new(1.0, 3.0, 14.0),
        forward: Vec3::new(0.0, -0.2, -1.0).normalize(),
    };
    let mut expect = 0u64;
    for i in 0..40u32 {
        // a jump back in time at frame 25 restarts the clock and the birth counter
        let t = if i < 25 {
            1.0 + i as f32 / 30.0
        } else {
            0.5 + (i - 25) as f32 / 30.0
        };
        let b = bursts(i);
        if i == 0 || i == 25 {
            expect = 0;
        }
        expect += b.iter().map(|b| b.count as u64).sum::<u64>();
        p.set_feeds(vec![Some(b.clone())]);
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        p.simulate(
            &gpu,
            &mut enc,
            std::slice::from_ref(&e),
            t,
            Some(flat),
            Some(view),
        );
        gpu.queue.submit([enc.finish()]);
        p.after_submit();
        cpu.frame(t, &b, &|_, _| Some(0.0));
    }
    let g = read_particles(&gpu, &p);
    assert_no_gpu_errors(&gpu);
    assert_eq!(p.fed_born(0), expect);
    assert_eq!(cpu.born, expect);
    let (mut differ, mut live, mut dp, mut dv) = (0, 0, 0.0f32, 0.0f32);
    for (a, c) in g.iter().zip(&cpu.particles) {
        if (a.age, a.alive().then_some(a.id)) != (c.age, c.alive().then_some(c.id)) {
            differ += 1;
            continue;
        }
        if c.alive() {
            live += 1;
            for k in 0..3 {
                dp = dp.max((a.pos[k] - c.pos[k]).abs());
                dv = dv.max((a.vel[k] - c.vel[k]).abs());
            }
        }
    }
    eprintln!(
        "fed: {expect} born, {live} live, |Δx| {dp:.2e} m, |Δv| {dv:.2e} m/s, {differ} differ"
    );
    assert!(live > 200, "{live} live");
    assert_eq!(differ, 0);
    assert!(dp < 1e-4 && dv < 1e-4, "|Δx| {dp}, |Δv| {dv}");
    // The sort, sized by the births within a lifetime (far below the 8192 slots): the
    // first `live` sorted sprites are the live ones, back to front.
    if p.indirect() {
        let (inst, sorted) = p.instance_buffers().unwrap();
        let words = |b| readback::read_buffer_f32(&gpu, b, live * 12).unwrap();
        let key = |w: &[f32]| (Vec3::new(w[0], w[1], w[2]) - view.position).dot(view.forward);
        let (u, s) = (words(inst), words(sorted));
        let keys: Vec<f32> = s.chunks_exact(12).map(key).collect();
        assert!(keys.windows(2).all(|w| w[0] >= w[1]), "not back to front");
        let bits = |v: &[f32]| {
            let mut b: Vec<[u32; 4]> = v
                .chunks_exact(12)
                .map(|c| [c[0], c[1], c[2], c[3]].map(f32::to_bits))
                .collect();
            b.sort();
            b
        };
        assert!(
            bits(&u) == bits(&s),
            "the sorted list is not the live sprites"
        );
        assert!(
            s.chunks_exact(12).all(|c| c[3] > 0.0),
            "a dead sprite in the list"
        );
    }
    // the particles are where their bursts were: within a flight of 1.5 s of one
    for c in cpu.particles.iter().filter(|c| c.alive()) {
        assert!(c.pos[1] > -0.01 && c.pos[0].abs() < 20.0, "{c:?}");
    }
}

/// A box bobbing through a flat sea (amplitude `amp` m, period 2 s): its lowest corner
/// crosses the surface downward at `π·sqrt(amp² − 0.25²)` m/s near t = 0.5 + ... s. Returns
/// (the splash births, the GPU's peak live count) over 1.6 s at 30 fps.
fn bob(gpu: &Gpu, amp: f32) -> (u64, u32) {
    let mut s = Scene {
        name: "splash".into(),
        ..Default::default()
    };
    s.sea.enabled = true;
    s.sea.level = 0.0;
    s.camera = Camera {
        fov_y_deg: 60.0,
        near: 0.1,
        far: 500.0,
        fps: 30.0,
        path: CameraPath::fixed(Vec3::new(0.0, 3.0, 8.0), Vec3::ZERO),
    };
    let m = s.add_mesh(MeshData::cuboid("box", Vec3::splat(0.25)));
    let mat = s.add_material(Material {
        name: "grey".into(),
        ..Default::default()
    });
    s.add_object(Object {
        name: "box".into(),
        mesh: m,
        material: mat,
        animation: Animation::Bob {
            amplitude: amp,
            period: 2.0,
            phase: 0.0,
        },
        ..Default::default()
    });
    let mut settings = RenderSettings::default();
    settings.water.enabled = false;
    let mut r = Renderer::new(gpu, &s, (64, 36), settings).unwrap();
    let mut peak = 0u32;
    for i in 0..48 {
        let input = FrameInput::from_scene(&s, 0.0, i, 30.0, true);
        r.render(gpu, &s, &input).unwrap();
        peak = peak.max(r.particles().live().unwrap_or(0));
    }
    assert_no_gpu_errors(gpu);
    let splash = s.emitters.len();
    (r.particles().fed_born(splash), peak)
}

/// Splash counts rise with impact speed (the test), end to end: the box entering the
/// sea at 1.4, 3.0 and 6.2 m/s gives more births and a higher live count on the GPU each time;
/// slower than `impact_speed` (0.6 m/s) none.
#[test]
fn splash_counts_rise_with_impact_speed() {
    let gpu = gpu();
    let slow = bob(&gpu, 0.26);
    let runs: Vec<(u64, u32)> = [0.5, 1.0, 2.0].iter().map(|&a| bob(&gpu, a)).collect();
    eprintln!("slow {slow:?}, then {runs:?}");
    assert_eq!(slow, (0, 0));
    assert!(runs[0].0 > 0 && runs[0].1 > 0, "{runs:?}");
    for w in runs.windows(2) {
        assert!(w[1].0 > w[0].0 && w[1].1 > w[0].1, "{runs:?}");
    }
}

/// The island's boat throws spray at its bow: over 3 s of its circuit (30 fps, from 4 s),
/// its bow cuts the water faster than `bow_speed` (hull bursts) on most frames, the
/// splash emitter is born particles, and at the end live splash particles (read back from the
/// GPU) lie within 4 m (horizontally) of the bow, more than 10 m from any surf point.
#[test]
fn the_island_boat_throws_spray_at_its_bow() {
    let gpu = gpu();
    let seafrost::scene_file::Loaded { scene, settings } = seafrost::scene_file::island::island();
    let boat = scene
        .objects
        .iter()
        .position(|o| o.name == "boat")
        .expect("the island has its boat");
    let mut r = Renderer::new(&gpu, &scene, (64, 36), settings).unwrap();
    let (start, frames) = (4.0, 90);
    let mut hull_frames = 0;
    let mut near_bow = 0;
    let mut last_t = start;
    // particles asked for by kind: crest, hull (and bow), entry, surf
    let mut kinds = [0u32; 4];
    for i in 0..frames {
        let input = FrameInput::from_scene(&scene, start, i, 30.0, false);
        r.render(&gpu, &scene, &input).unwrap();
        last_t = input.time;
        for b in r.spray().bursts.iter().flatten() {
            let k = match b.kind {
                BurstKind::Crest => 0,
                BurstKind::Hull => 1,
                BurstKind::Entry => 2,
                BurstKind::Surf => 3,
            };
            kinds[k] += b.count;
        }
        if r.spray()
            .bursts
            .first()
            .is_some_and(|b| b.iter().any(|b| b.kind == BurstKind::Hull))
        {
            hull_frames += 1;
        }
    }
    assert_no_gpu_errors(&gpu);
    let splash = scene.emitters.len();
    let born = r.particles().fed_born(splash);
    let surface = r.water_surface().expect("the island has water");
    let worlds = seafrost::render::prepare::object_worlds_with(
        &scene,
        last_t,
        Some(&surface as &dyn seafrost_ocean::WaterSurface),
        r.bodies().now(),
    );
    let f = scene.objects[boat].floating.as_ref().unwrap();
    let bow = worlds[boat].transform_point3(Vec3::new(f.half_extents[0], f.draft, 0.0));
    // nothing else throws spray there: the nearest surf point is far
    let shore = seafrost::water::spray::shore_points(&scene, scene.sea.level, 3.0);
    let nearest = shore
        .iter()
        .map(|p| (*p - bow).length())
        .fold(f32::INFINITY, f32::min);
    assert!(nearest > 10.0, "a shore point {nearest} m from the bow");
    let (first, cap) = r.particles().layout().unwrap().ranges[splash];
    let all = read_particles(&gpu, r.particles());
    let mut live = 0;
    for p in &all[first as usize..(first + cap) as usize] {
        if p.alive() {
            live += 1;
            let d = Vec3::from(p.pos) - bow;
            if d.x.hypot(d.z) < 4.0 {
                near_bow += 1;
            }
        }
    }
    eprintln!(
        "island: {hull_frames} of {frames} frames with hull splashes, {born} born, {live} live, {near_bow} within 4 m of the bow at {bow}; asked for by kind (crest, hull, entry, surf) {kinds:?}"
    );
    assert!(
        hull_frames > 0 && born > 0,
        "{hull_frames} frames, {born} born"
    );
    assert!(near_bow > 0, "{near_bow} near the bow of {live} live");
}

/// Crest spray in a gale: over the FFT sea at 20 m/s wind (choppiness 1.6), crests break
/// around the camera (J below `crest_jacobian`, here 0.6), the mist emitter is born
/// particles, and they drift downwind (their mean velocity along the wind is positive). With
/// the default 0.35 the island's 9 m/s sea breaks nowhere in 3 s (the island test's tally).
#[test]
fn crests_throw_spray_downwind_in_a_gale() {
    let gpu = gpu();
    let mut s = Scene {
        name: "gale".into(),
        ..Default::default()
    };
    s.sea.enabled = true;
    s.camera = Camera {
        fov_y_deg: 60.0,
        near: 0.1,
        far: 2000.0,
        fps: 30.0,
        path: CameraPath::fixed(Vec3::new(0.0, 8.0, 0.0), Vec3::new(30.0, 0.0, 0.0)),
    };
    let mut settings = RenderSettings::default();
    settings.water.ocean.wind_speed = 20.0;
    settings.water.ocean.wind_dir = [1.0, 0.0];
    settings.water.ocean.choppiness = 1.6;
    // The CPU ocean's 64² grid over 96 m reaches J = 0.42 at least in this gale (measured
    // below), so the default 0.35 (the wave foam's) never breaks here: crests break below 0.6.
    settings.spray.crest_jacobian = 0.6;
    let mut r = Renderer::new(&gpu, &s, (64, 36), settings).unwrap();
    let mut crests = 0u32;
    for i in 0..30 {
        let input = FrameInput::from_scene(&s, 2.0, i, 30.0, true);
        r.render(&gpu, &s, &input).unwrap();
        crests += r
            .spray()
            .bursts
            .iter()
            .flatten()
            .filter(|b| b.kind == BurstKind::Crest)
            .map(|b| b.count)
            .sum::<u32>();
    }
    assert_no_gpu_errors(&gpu);
    let mut jmin = f32::INFINITY;
    {
        use seafrost_ocean::WaterSurface as _;
        let w = r.water_surface().unwrap();
        for i in 0..80 {
            for j in 0..80 {
                jmin = jmin.min(
                    w.sample(i as f32 * 2.0 - 80.0, j as f32 * 2.0 - 80.0)
                        .jacobian,
                );
            }
        }
    }
    eprintln!("gale: min J {jmin}");
    assert!(jmin < 0.6, "min J {jmin}");
    let mist = s.emitters.len() + 1;
    let born = r.particles().fed_born(mist);
    let (first, cap) = r.particles().layout().unwrap().ranges[mist];
    let all = read_particles(&gpu, r.particles());
    let live: Vec<&Particle> = all[first as usize..(first + cap) as usize]
        .iter()
        .filter(|p| p.alive())
        .collect();
    let downwind = live.iter().map(|p| p.vel[0]).sum::<f32>() / live.len().max(1) as f32;
    eprintln!(
        "gale: {crests} crest particles asked for, {born} born, {} live, mean downwind speed {downwind:.2} m/s",
        live.len()
    );
    assert!(
        crests > 0 && born > 0 && !live.is_empty(),
        "{crests} asked, {born} born"
    );
    assert!(downwind > 0.5, "{downwind} m/s downwind");
}
