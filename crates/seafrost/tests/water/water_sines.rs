//! The low-spec water path: a sum of sines in WGSL (`seafrost_ocean::SINES_WGSL`), chosen per
//! scene with `[render.water] model = "sines"`.
//!
//! * `wgsl_sines_match_the_cpu_twin`: `ocean_sines` run in a compute shader on the GPU
//!   against `seafrost_ocean::eval_sines_many` at 4096 points (negative, large and near-origin
//!   coordinates, three times): height, displacement, J and normal within 2e-3 (the GPU's
//!   sin/cos are not libm's).
//! * `island_renders_with_sines_and_the_boat_rides_them`: the island with the sum of sines
//!   renders without errors and differs from the FFT sea; the boat, simulated on the sines' CPU
//!   surface (what the renderer's bodies feel in this mode), rides those waves.

use crate::common;

use seafrost::water::WaveModel;
use seafrost_ocean::{
    SinesEvalOut, SinesEvalParams, SinesOcean, WaterSurface, eval_sines_many,
    sines_eval_compute_wgsl,
};
use wgpu::util::DeviceExt;

#[test]
fn wgsl_sines_match_the_cpu_twin() {
    let gpu = common::gpu();
    let params = seafrost::water::WaterSettings::default().ocean;
    let ocean = SinesOcean::new(&params, 32).expect("sines");
    let uniform = ocean.uniform(0.0);
    let waves = ocean.waves_at_epoch(0.0);
    let points: Vec<[f32; 2]> = (0..4096)
        .map(|i| {
            let a = i as f32 * 0.61803;
            let r = match i % 3 {
                0 => (i % 97) as f32 * 0.37,
                1 => 150.0 + (i % 53) as f32 * 3.1,
                _ => -400.0 + (i % 41) as f32 * 7.7,
            };
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    let d = &gpu.device;
    let module = gpu.shader("sines.eval", &sines_eval_compute_wgsl());
    let pipeline = d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("sines.eval"),
        layout: None,
        module: &module,
        entry_point: Some("ocean_sines_eval"),
        compilation_options: Default::default(),
        cache: None,
    });
    let pts = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("points"),
        contents: bytemuck::cast_slice(&points),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let out_size = (points.len() * std::mem::size_of::<SinesEvalOut>()) as u64;
    let out = d.create_buffer(&wgpu::BufferDescriptor {
        label: Some("out"),
        size: out_size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let waves_buf = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("waves"),
        contents: bytemuck::bytes_of(&uniform),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    for t in [0.0f32, 7.25, 61.5] {
        let pbuf = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("params"),
            contents: bytemuck::bytes_of(&SinesEvalParams { t, pad: [0.0; 3] }),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bind = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("sines.eval"),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: pts.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: out.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: waves_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: pbuf.as_entire_binding(),
                },
            ],
        });
        let mut enc = d.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind, &[]);
            pass.dispatch_workgroups((points.len() as u32).div_ceil(64), 1, 1);
        }
        gpu.queue.submit([enc.finish()]);
        let raw = seafrost::gpu::readback::read_buffer_f32(&gpu, &out, (out_size / 4) as usize)
            .expect("read");
        let got: &[SinesEvalOut] = bytemuck::cast_slice(&raw);
        let want = eval_sines_many(&waves, &points, t);
        let mut worst = 0.0f32;
        for (g, w) in got.iter().zip(&want) {
            let e = [
                (g.offset_j[0] - w.offset[0]).abs(),
                (g.offset_j[1] - w.offset[1]).abs(),
                (g.offset_j[2] - w.offset[2]).abs(),
                (g.offset_j[3] - w.jacobian).abs(),
                (g.normal[0] - w.normal[0]).abs(),
                (g.normal[1] - w.normal[1]).abs(),
                (g.normal[2] - w.normal[2]).abs(),
            ];
            worst = e.into_iter().fold(worst, f32::max);
        }
        eprintln!("t = {t}: worst difference GPU vs CPU {worst:.2e}");
        assert!(
            worst < 2e-3,
            "ocean_sines on the GPU differs from eval_sines by {worst} at t = {t}"
        );
    }
    common::assert_no_gpu_errors(&gpu);
}

#[test]
fn island_renders_with_sines_and_the_boat_rides_them() {
    let gpu = common::gpu();
    let seafrost::scene_file::Loaded {
        scene,
        settings: fft,
    } = seafrost::scene_file::island::island();
    let mut sines = fft.clone();
    sines.water.model = WaveModel::Sines;
    let t = 3.0;
    let a = common::render_scene(&gpu, &scene, fft, t, (common::W, common::H));
    let b = common::render_scene(&gpu, &scene, sines.clone(), t, (common::W, common::H));
    let (ia, ib) = (
        common::read_output_rgb8(&gpu, &a),
        common::read_output_rgb8(&gpu, &b),
    );
    let differ = ia
        .chunks(3)
        .zip(ib.chunks(3))
        .filter(|(p, q)| p != q)
        .count();
    common::save_rgb8(
        &common::output_dir().join("island_sines.png"),
        common::W,
        common::H,
        &ib,
    );
    assert!(
        differ > (common::W * common::H / 10) as usize,
        "the sines sea looks like the FFT sea ({differ} pixels differ)"
    );
    // The boat floats on the sines: simulated on the sines surface (what the renderer's
    // bodies feel in this mode), its deck rides at its height above them, as drawn.
    let boat = scene
        .objects
        .iter()
        .position(|o| o.name == "boat")
        .expect("boat");
    let ocean =
        SinesOcean::new(&sines.water.ocean, sines.water.sine_count as usize).expect("sines");
    let surface = ocean.surface(t);
    let f = scene.objects[boat].floating.expect("the boat floats");
    let mut bodies = seafrost::water::float::bodies::Bodies::new();
    bodies.prepare(&scene, Some(&sines.water), scene.sea.level, t, 1.0 / 30.0);
    let placed = bodies.pose(boat).0.expect("the boat is simulated");
    let (x, z) = (placed.w_axis.x, placed.w_axis.z);
    let h = surface.height_at(x, z);
    eprintln!(
        "boat at ({x:.2}, {z:.2}): origin y {:.3}, sines height {h:.3}, draft {}",
        placed.w_axis.y, f.draft
    );
    assert!(
        (placed.w_axis.y - (scene.sea.level + h - f.draft)).abs() < 0.5,
        "the boat does not sit on the sines"
    );
    common::assert_no_gpu_errors(&gpu);
}
