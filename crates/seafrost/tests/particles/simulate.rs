//! `particles.simulate` on the GPU against the CPU twin (`particles::cpu`): the same
//! spawning, integration, water collision and death over 120 fixed steps, the same state at
//! t = 2 s at 24 and 60 fps, and spawning that depends on the seed alone.

use crate::common::{assert_no_gpu_errors, gpu};
use seafrost::gpu::{Gpu, readback};
use seafrost::particles::cpu::{CpuSystem, Particle};
use seafrost::particles::{Layout, Particles, WaterSurface};
use seafrost::scene::emitter::{Blend, Emitter, EmitterShape, OnWater, Sprite};

/// An additive fountain that bounces on the sea, a drifting alpha plume that dies in it, and
/// an additive box of sparks that ignores it, with drag and wind.
fn emitters() -> Vec<Emitter> {
    vec![
        Emitter {
            position: [1.0, 0.5, -2.0],
            shape: EmitterShape::Disc,
            extent: [0.4, 0.0, 0.0],
            rate: 900.0,
            lifetime: 1.6,
            velocity: [0.5, 5.0, 0.2],
            velocity_spread: 1.5,
            drag: 0.3,
            wind: [3.0, 0.0, 0.0],
            on_water: OnWater::Bounce,
            restitution: 0.45,
            blend: Blend::Alpha,
            seed: 11,
            ..Default::default()
        },
        Emitter {
            position: [-3.0, 1.2, 0.0],
            shape: EmitterShape::Sphere,
            extent: [1.0, 0.0, 0.0],
            rate: 400.0,
            lifetime: 0.9,
            velocity: [0.0, -1.0, 0.0],
            velocity_spread: 2.5,
            gravity: [0.0, -3.0, 0.0],
            drag: 2.0,
            wind: [-1.0, 0.0, 2.0],
            on_water: OnWater::Die,
            blend: Blend::Additive,
            sprite: Sprite::Smoke,
            seed: 12,
            ..Default::default()
        },
        Emitter {
            position: [0.0, 4.0, 3.0],
            shape: EmitterShape::Box,
            extent: [1.0, 0.5, 2.0],
            rate: 250.0,
            lifetime: 0.6,
            velocity: [0.0, 0.0, 0.0],
            velocity_spread: 4.0,
            gravity: [0.0, -9.81, 0.0],
            on_water: OnWater::Ignore,
            blend: Blend::Additive,
            seed: 13,
            ..Default::default()
        },
    ]
}

fn frame_layout(gpu: &Gpu) -> seafrost::frame::FrameLayouts {
    seafrost::frame::FrameLayouts::new(&gpu.device)
}

/// Run `frames` frames at the given times on the GPU; the particle slots after the last.
fn gpu_run(
    gpu: &Gpu,
    es: &[Emitter],
    times: &[f32],
    water: Option<WaterSurface>,
) -> (Vec<Particle>, Layout, Particles) {
    let l = frame_layout(gpu);
    let mut p = Particles::new(gpu, &l.frame);
    for &t in times {
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        p.simulate(gpu, &mut enc, es, t, water, None);
        gpu.queue.submit([enc.finish()]);
        p.after_submit();
    }
    let layout = p.layout().unwrap().clone();
    let words =
        readback::read_buffer_f32(gpu, p.particle_buffer().unwrap(), layout.total as usize * 8)
            .unwrap();
    let parts = words
        .chunks_exact(8)
        .map(|w| Particle {
            pos: [w[0], w[1], w[2]],
            age: w[3].to_bits(),
            vel: [w[4], w[5], w[6]],
            id: w[7].to_bits(),
        })
        .collect();
    assert_no_gpu_errors(gpu);
    (parts, layout, p)
}

/// The GPU's slots of emitter `i`, and the twin's.
fn pairs<'a>(
    gpu_p: &'a [Particle],
    layout: &Layout,
    cpu: &'a CpuSystem,
    i: usize,
) -> impl Iterator<Item = (&'a Particle, &'a Particle)> {
    let (gb, cap) = layout.ranges[i];
    let (cb, ccap) = cpu.ranges[i];
    assert_eq!(cap, ccap);
    (0..cap).map(move |s| (&gpu_p[(gb + s) as usize], &cpu.particles[(cb + s) as usize]))
}

/// Largest differences over live particles that both have: (position m, velocity m/s), and
/// the number of slots whose life (alive, age, id) differs.
fn compare(gpu_p: &[Particle], layout: &Layout, cpu: &CpuSystem) -> (f32, f32, usize, usize) {
    let (mut dp, mut dv, mut differ, mut live) = (0.0f32, 0.0f32, 0, 0);
    for i in 0..cpu.emitters.len() {
        for (g, c) in pairs(gpu_p, layout, cpu, i) {
            if (g.age, g.alive().then_some(g.id)) != (c.age, c.alive().then_some(c.id)) {
                differ += 1;
                continue;
            }
            if c.alive() {
                live += 1;
                for k in 0..3 {
                    dp = dp.max((g.pos[k] - c.pos[k]).abs());
                    dv = dv.max((g.vel[k] - c.vel[k]).abs());
                }
            }
        }
    }
    (dp, dv, differ, live)
}

/// The GPU integrator matches the CPU twin over 120 steps (12 frames of 10 steps) over a flat
/// sea: every slot has the same particle, the same age, and position and velocity within
/// 0.1 mm and 0.1 mm/s (f32 rounding, fused multiply-adds and the GPU's own sin, cos, pow;
/// the particles move a few metres, so about 2e-5 relative; lavapipe and llvmpipe measure
/// 1.1e-6). Bounces, deaths in the water and of age happen on the same steps.
#[test]
fn gpu_matches_cpu_twin_over_120_steps() {
    let gpu = gpu();
    let es = emitters();
    let flat = WaterSurface {
        displacement: None,
        tile: (1.0, 1.0),
        sea_level: 0.0,
        ceiling: 0.0,
        foam: None,
    };
    let times: Vec<f32> = (1..=12).map(|i| i as f32 * 10.0 / 120.0).collect();
    let (g, layout, _) = gpu_run(&gpu, &es, &times, Some(flat));
    let mut cpu = CpuSystem::new(&es);
    for &t in &times {
        cpu.frame(t, &|_, _| Some(0.0));
    }
    let (dp, dv, differ, live) = compare(&g, &layout, &cpu);
    eprintln!(
        "120 steps: {live} live particles, {} drowned, max |Δx| {dp:.2e} m, |Δv| {dv:.2e} m/s, {differ} slots differ",
        cpu.drowned.len()
    );
    assert!(live > 1000, "{live} live");
    assert!(cpu.drowned.len() > 50, "{} drowned", cpu.drowned.len());
    assert_eq!(differ, 0, "slots whose particle or age differ");
    assert!(dp < 1e-4 && dv < 1e-4, "|Δx| {dp}, |Δv| {dv}");
    // bounced particles exist (a fountain particle moving up with an age past its rise)
    let bounced = pairs(&g, &layout, &cpu, 0)
        .filter(|(_, c)| c.alive() && c.pos[1] < 0.3 && c.vel[1] > 0.0)
        .count();
    assert!(bounced > 10, "{bounced} bounced");
}

/// Over an FFT sea (the displacement texture the water pass draws, N = 64, L = 32 m, wind
/// 12 m/s) the GPU finds the surface by 8 fixed-point steps of the inverted displacement,
/// the twin by the ocean's own height query (`OceanFrame::sample`, iterated to its own
/// tolerance): the two can differ by a fraction of a millimetre, so a particle that reaches
/// the surface within that of it could bounce or die a step apart. Stated tolerance: at most
/// 0.5 % of the slots differ in life, and the others within 1 mm and 1 mm/s (lavapipe and
/// llvmpipe measure no slot apart and 1.1e-6).
#[test]
fn gpu_matches_cpu_twin_on_the_fft_sea() {
    let gpu = gpu();
    let es = emitters();
    let mut ocean = seafrost_ocean::Ocean::new(seafrost_ocean::OceanParams {
        size: 64,
        patch: 32.0,
        wind_speed: 12.0,
        ..Default::default()
    })
    .unwrap();
    let frame = ocean.step(3.0).clone();
    let tex = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("test.displacement"),
        size: wgpu::Extent3d {
            width: 64,
            height: 64,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    gpu.queue.write_texture(
        tex.as_image_copy(),
        frame.displacement_j_bytes(),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(64 * 16),
            rows_per_image: Some(64),
        },
        wgpu::Extent3d {
            width: 64,
            height: 64,
            depth_or_array_layers: 1,
        },
    );
    let sea = WaterSurface {
        displacement: Some(&tex),
        tile: (32.0, 64.0),
        sea_level: 0.2,
        ceiling: seafrost::particles::ceiling(0.2, frame.displacement_j()),
        foam: None,
    };
    let times: Vec<f32> = (1..=12).map(|i| i as f32 * 10.0 / 120.0).collect();
    let (g, layout, _) = gpu_run(&gpu, &es, &times, Some(sea));
    let mut cpu = CpuSystem::new(&es);
    let height = |x: f32, z: f32| {
        use seafrost_ocean::WaterSurface as _;
        Some(0.2 + frame.sample(x, z).position[1])
    };
    for &t in &times {
        cpu.frame(t, &height);
    }
    let (dp, dv, differ, live) = compare(&g, &layout, &cpu);
    eprintln!(
        "FFT sea: {live} live, {} drowned, max |Δx| {dp:.2e} m, |Δv| {dv:.2e} m/s, {differ} of {} slots differ",
        cpu.drowned.len(),
        layout.total
    );
    assert!(live > 1000, "{live} live");
    assert!(cpu.drowned.len() > 50, "{} drowned", cpu.drowned.len());
    assert!(
        differ * 200 <= layout.total as usize,
        "{differ} slots differ"
    );
    assert!(dp < 1e-3 && dv < 1e-3, "|Δx| {dp}, |Δv| {dv}");
}

/// The state at t = 2 s is the same at 24 and at 60 fps, and after a jump straight to 2 s:
/// bit for bit on one device (the same steps run, only their grouping into frames differs;
/// over a flat sea — with an FFT sea every step of a frame meets that frame's surface, see
/// docs/PARTICLES.md). The count of live particles the GPU read back (atomics) equals the
/// twin's.
#[test]
fn same_state_at_two_seconds_at_24_and_60_fps() {
    let gpu = gpu();
    let es = emitters();
    let flat = Some(WaterSurface {
        displacement: None,
        tile: (1.0, 1.0),
        sea_level: 0.0,
        ceiling: 0.0,
        foam: None,
    });
    let at = |fps: u32| -> Vec<f32> { (0..=2 * fps).map(|i| i as f32 / fps as f32).collect() };
    let (a, _, _) = gpu_run(&gpu, &es, &at(24), flat);
    let (b, _, _) = gpu_run(&gpu, &es, &at(60), flat);
    let (c, layout, mut p) = gpu_run(&gpu, &es, &[2.0], flat);
    assert!(a == b, "24 and 60 fps differ");
    assert!(a == c, "a jump to 2 s differs");
    let mut cpu = CpuSystem::new(&es);
    cpu.frame(2.0, &|_, _| Some(0.0));
    let (dp, _, differ, live) = compare(&a, &layout, &cpu);
    assert_eq!(differ, 0);
    assert!(dp < 1e-3, "{dp}");
    // the atomic count arrives after a poll or two
    let mut counted = None;
    for _ in 0..50 {
        gpu.wait();
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        p.simulate(&gpu, &mut enc, &es, 2.0, flat, None);
        gpu.queue.submit([enc.finish()]);
        p.after_submit();
        gpu.wait();
        if let Some(n) = p.live() {
            counted = Some(n);
            break;
        }
    }
    // without indirect draws (no INDIRECT_EXECUTION) the lists are not counted
    if p.indirect() {
        assert_eq!(counted, Some(live as u32), "the GPU's live count");
    } else {
        eprintln!("no indirect execution on this adapter: the live count is not kept");
    }
    assert_no_gpu_errors(&gpu);
}

/// Spawning depends on the emitter's seed and the spawn index alone: two systems agree bit
/// for bit, and a different seed gives different particles.
#[test]
fn spawning_is_deterministic_for_a_seed() {
    let gpu = gpu();
    let es = emitters();
    let times = [0.25f32, 0.5];
    let (a, _, _) = gpu_run(&gpu, &es, &times, None);
    let (b, _, _) = gpu_run(&gpu, &es, &times, None);
    assert!(a == b);
    let mut other = es.clone();
    for e in &mut other {
        e.seed += 100;
    }
    let (c, _, _) = gpu_run(&gpu, &other, &times, None);
    let live = a.iter().filter(|p| p.alive()).count();
    let same = a
        .iter()
        .zip(&c)
        .filter(|(x, y)| x.alive() && x.pos == y.pos)
        .count();
    assert!(live > 500 && same * 100 < live, "{same} of {live} the same");
}

/// Particles dying in the water raise foam: the GPU's foam map after five frames (splats by
/// atomics into the cells, then the decay of each frame) equals the twin's deaths binned into
/// the same cells (`particle_foam::cell_of`) with the same decay, within 1e-4 per cell (f32
/// sums in another order). The first frame is a restart and adds none.
#[test]
fn drowned_particles_raise_foam() {
    use seafrost::water::particle_foam::{CELLS, FoamParams, ParticleFoam, cell_of};
    let gpu = gpu();
    let mut es = emitters();
    es[1].foam = 0.75;
    let foam = ParticleFoam::new(&gpu);
    let camera = [-2.0f32, 1.0];
    let sea = Some(WaterSurface {
        displacement: None,
        tile: (1.0, 1.0),
        sea_level: 0.0,
        ceiling: 0.0,
        foam: Some((&foam, camera)),
    });
    let times = [1.0f32, 1.1, 1.2, 1.25, 1.4];
    let (_, _, _) = gpu_run(&gpu, &es, &times, sea);
    let n = (CELLS * CELLS) as usize;
    let got = readback::read_buffer_f32(&gpu, &foam.levels, n + 4).unwrap();
    // the twin
    let mut cpu = CpuSystem::new(&es);
    let mut levels = vec![0.0f32; n];
    for (f, &t) in times.iter().enumerate() {
        let before = cpu.drowned.len();
        let a = cpu.frame(t, &|_, _| Some(0.0));
        let p = FoamParams::new(
            camera,
            if a.reset {
                f32::INFINITY
            } else {
                a.steps as f32 / 120.0
            },
        );
        let mut counts = vec![0u32; n];
        if f > 0 {
            for d in &cpu.drowned[before..] {
                if let Some(c) = cell_of(&p, d[0], d[1]) {
                    counts[c as usize] += seafrost::particles::foam_counts(d[2]);
                }
            }
        }
        for (l, c) in levels.iter_mut().zip(&counts) {
            *l = *l * p.decay[0] + *c as f32 * p.decay[1];
        }
    }
    let total: f32 = levels.iter().sum();
    let worst = levels
        .iter()
        .zip(&got[4..])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    let cells = levels.iter().filter(|l| **l > 0.0).count();
    eprintln!("foam: {cells} cells, total {total:.3}, worst |Δ| {worst:.2e}");
    assert!(cells > 20 && total > 5.0, "{cells} cells, {total}");
    assert!(worst < 1e-4, "worst {worst}");
    assert_eq!(got[3], CELLS as f32);
    assert_no_gpu_errors(&gpu);
}
