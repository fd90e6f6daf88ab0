//! The alpha-blended emitters' lists after `particles::sort`: back to front (non-increasing
//! view distance) and the same sprites as the twin's live particles, for two alpha emitters
//! sorted as two segments of one network.

use crate::common::{assert_no_gpu_errors, gpu};
use glam::Vec3;
use seafrost::gpu::readback;
use seafrost::particles::cpu::{CpuSystem, STEP, target_step};
use seafrost::particles::{Particles, SortView, WaterSurface};
use seafrost::scene::emitter::{Blend, Emitter, EmitterShape, OnWater};

fn read_instances(gpu: &seafrost::gpu::Gpu, b: &wgpu::Buffer, n: usize) -> Vec<[f32; 12]> {
    let w = readback::read_buffer_f32(gpu, b, n * 12).unwrap();
    w.chunks_exact(12)
        .map(|c| <[f32; 12]>::try_from(c).unwrap())
        .collect()
}

/// Stated tolerance: the sorted keys equal the twin's keys, sorted, within 1e-4 m (the
/// positions agree to 1e-6, `simulate::`); the order is exact (non-increasing).
#[test]
fn alpha_lists_are_back_to_front() {
    let gpu = gpu();
    let es = vec![
        Emitter {
            position: [0.0, 1.0, 0.0],
            shape: EmitterShape::Box,
            extent: [6.0, 3.0, 6.0],
            rate: 3000.0,
            lifetime: 1.0,
            velocity_spread: 3.0,
            gravity: [0.0; 3],
            blend: Blend::Alpha,
            on_water: OnWater::Ignore,
            seed: 3,
            ..Default::default()
        },
        Emitter {
            position: [0.0, 2.0, -8.0],
            rate: 200.0,
            blend: Blend::Additive,
            seed: 4,
            ..Default::default()
        },
        Emitter {
            position: [4.0, 2.0, 3.0],
            shape: EmitterShape::Sphere,
            extent: [2.0, 0.0, 0.0],
            rate: 700.0,
            lifetime: 2.0,
            blend: Blend::Alpha,
            on_water: OnWater::Ignore,
            seed: 5,
            ..Default::default()
        },
    ];
    let view = SortView {
        position: Vec3::new(3.0, 4.0, 15.0),
        forward: Vec3::new(-0.1, -0.2, -1.0).normalize(),
    };
    let frames = [0.5f32, 0.55, 0.6];
    let flat = Some(WaterSurface {
        displacement: None,
        tile: (1.0, 1.0),
        sea_level: 0.0,
        ceiling: 0.0,
        foam: None,
    });
    let l = seafrost::frame::FrameLayouts::new(&gpu.device);
    let mut p = Particles::new(&gpu, &l.frame);
    for &t in &frames {
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        p.simulate(&gpu, &mut enc, &es, t, flat, Some(view));
        gpu.queue.submit([enc.finish()]);
        p.after_submit();
    }
    let layout = p.layout().unwrap().clone();
    let (inst, sorted) = p.instance_buffers().unwrap();
    let n = layout.total as usize;
    let unsorted = read_instances(&gpu, inst, n);
    let sorted = read_instances(&gpu, sorted, n);
    assert_no_gpu_errors(&gpu);
    let mut cpu = CpuSystem::new(&es);
    for &t in &frames {
        cpu.frame(t, &|_, _| Some(0.0));
    }
    let t = *frames.last().unwrap();
    let frac = t - target_step(t) as f32 * STEP;
    let key = |x: [f32; 3]| (Vec3::from(x) - view.position).dot(view.forward);
    for e in [0usize, 2] {
        let (base, cap) = layout.ranges[e];
        let (cb, _) = cpu.ranges[e];
        let mut want: Vec<f32> = cpu.particles[cb as usize..(cb + cap) as usize]
            .iter()
            .filter(|q| q.alive())
            .map(|q| key([0, 1, 2].map(|i| q.pos[i] + q.vel[i] * frac)))
            .collect();
        want.sort_by(|a, b| b.total_cmp(a));
        let live = want.len();
        assert!(live > 300, "emitter {e}: {live} live");
        let range = base as usize..base as usize + live;
        let got: Vec<f32> = sorted[range.clone()]
            .iter()
            .map(|s| key([s[0], s[1], s[2]]))
            .collect();
        assert!(
            got.windows(2).all(|w| w[0] >= w[1]),
            "emitter {e}: not back to front"
        );
        let worst = got
            .iter()
            .zip(&want)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        assert!(worst < 1e-4, "emitter {e}: keys differ by {worst}");
        // the same sprites as the unsorted list, only reordered
        let mut a: Vec<[u32; 4]> = unsorted[range.clone()]
            .iter()
            .map(|s| [s[0], s[1], s[2], s[3]].map(f32::to_bits))
            .collect();
        let mut b: Vec<[u32; 4]> = sorted[range]
            .iter()
            .map(|s| [s[0], s[1], s[2], s[3]].map(f32::to_bits))
            .collect();
        a.sort();
        b.sort();
        assert!(a == b, "emitter {e}: the sorted list is not a permutation");
        eprintln!("emitter {e}: {live} sprites back to front, keys within {worst:.1e}");
    }
}

/// Without indirect draws (an adapter without `INDIRECT_EXECUTION`) every slot is an instance,
/// dead ones of size 0, and the sort still puts the live ones first, back to front: the same
/// sprites as the counted lists.
#[test]
fn direct_draws_list_every_slot() {
    let gpu = gpu();
    let es = vec![Emitter {
        position: [0.0, 1.0, 0.0],
        shape: EmitterShape::Sphere,
        extent: [3.0, 0.0, 0.0],
        rate: 900.0,
        lifetime: 0.7,
        blend: Blend::Alpha,
        on_water: OnWater::Die,
        seed: 8,
        ..Default::default()
    }];
    let view = SortView {
        position: Vec3::new(0.0, 3.0, 12.0),
        forward: Vec3::new(0.0, -0.2, -1.0).normalize(),
    };
    let flat = Some(WaterSurface {
        displacement: None,
        tile: (1.0, 1.0),
        sea_level: 0.0,
        ceiling: 0.0,
        foam: None,
    });
    let l = seafrost::frame::FrameLayouts::new(&gpu.device);
    let run = |direct: bool| {
        let mut p = Particles::new(&gpu, &l.frame);
        if direct {
            p.set_direct_draws();
        }
        for t in [1.0f32, 1.05] {
            let mut enc = gpu.device.create_command_encoder(&Default::default());
            p.simulate(&gpu, &mut enc, &es, t, flat, Some(view));
            gpu.queue.submit([enc.finish()]);
            p.after_submit();
        }
        let n = p.layout().unwrap().total as usize;
        let (inst, sorted) = p.instance_buffers().unwrap();
        (
            read_instances(&gpu, inst, n),
            read_instances(&gpu, sorted, n),
        )
    };
    let (_, counted) = run(false);
    let (every, sorted) = run(true);
    let live = |v: &[[f32; 12]]| v.iter().filter(|s| s[3] > 0.0).count();
    let n = live(&every);
    assert!(n > 300, "{n} live");
    // the slots' instances: as many live as the counted list holds, first after the sort
    assert!(sorted[..n].iter().all(|s| s[3] > 0.0) && sorted[n..].iter().all(|s| s[3] == 0.0));
    let key = |s: &[f32; 12]| (Vec3::new(s[0], s[1], s[2]) - view.position).dot(view.forward);
    assert!(sorted[..n].windows(2).all(|w| key(&w[0]) >= key(&w[1])));
    let bits = |v: &[[f32; 12]]| {
        let mut b: Vec<[u32; 4]> = v
            .iter()
            .map(|s| [s[0], s[1], s[2], s[3]].map(f32::to_bits))
            .collect();
        b.sort();
        b
    };
    assert!(
        bits(&sorted[..n]) == bits(&counted[..n]),
        "not the counted lists' sprites"
    );
    assert_no_gpu_errors(&gpu);
}
