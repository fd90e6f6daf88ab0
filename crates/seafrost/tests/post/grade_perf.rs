//! GPU time of the grading pass at 1920×1080 (not a timed test: it only measures and prints).
//!
//! ```text
//! cargo test --release -p seafrost --test post -- --ignored --nocapture grade_perf
//! ```
//!
//! Median of N runs, from timestamp queries around the render pass where the adapter has
//! them, else wall-clock around submit + wait (which includes submission overhead).

use crate::common::{assert_no_gpu_errors, gpu};
use seafrost::post::grade::{Cube, GradePass, Look, LookLut, Lut3d};
use std::time::Instant;

const N: usize = 25;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

#[test]
#[ignore = "a measurement, not a test; run with --ignored --nocapture"]
fn grade_pass_gpu_time_1080p() {
    let gpu = gpu();
    let (w, h) = (1920u32, 1080u32);
    let size = wgpu::Extent3d {
        width: w,
        height: h,
        depth_or_array_layers: 1,
    };
    let input = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("perf input"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba16Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let output = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("perf output"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let (iv, ov) = (
        input.create_view(&Default::default()),
        output.create_view(&Default::default()),
    );
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../looks");
    let crysis = Look::load(&root.join("crysis.toml")).unwrap();
    let mut with_lut = crysis.clone();
    with_lut.lut = Some(LookLut::from_cube(Cube::from_3d(
        None,
        Lut3d::bake(33, |c| [c[1], c[2], c[0]]),
    )));
    let mut pointwise = crysis.clone();
    pointwise.sharpen = Default::default();
    pointwise.grain = Default::default();
    let mut contrast = Look::default();
    contrast.adjust.contrast = 1.2;
    // wgpu's GL backend on llvmpipe returns timer values that measure submission, not the
    // software rasteriser's work (a few ms against hundreds of ms of wall time): there the
    // wall clock is the measure.
    let timestamps = gpu.features.contains(wgpu::Features::TIMESTAMP_QUERY)
        && gpu.info.backend != wgpu::Backend::Gl;
    let period = gpu.queue.get_timestamp_period() as f64;
    println!(
        "adapter: {} ({:?}), timing by {}",
        gpu.info.name,
        gpu.info.backend,
        if timestamps {
            "timestamp queries around the render pass"
        } else {
            "wall clock around submit + wait"
        }
    );
    let looks = [
        ("contrast only (1 step)", &contrast),
        ("point-wise steps 2-7 of crysis.toml", &pointwise),
        ("crysis.toml (sharpen, 2-7, grain)", &crysis),
        ("crysis.toml + 33^3 LUT", &with_lut),
    ];
    let mut pass =
        GradePass::new(&gpu, wgpu::TextureFormat::Rgba8Unorm).expect("an accepted format");
    let mut samples = vec![Vec::new(); looks.len()];
    // Interleaved, so that load from other processes falls on every look alike.
    for i in 0..N + 2 {
        for (k, (_, look)) in looks.iter().enumerate() {
            let qs = timestamps.then(|| {
                gpu.device.create_query_set(&wgpu::QuerySetDescriptor {
                    label: None,
                    ty: wgpu::QueryType::Timestamp,
                    count: 2,
                })
            });
            let resolve = gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: None,
                size: 16,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            });
            let read = gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: None,
                size: 16,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let mut enc = gpu.device.create_command_encoder(&Default::default());
            let tw = qs.as_ref().map(|q| wgpu::RenderPassTimestampWrites {
                query_set: q,
                beginning_of_pass_write_index: Some(0),
                end_of_pass_write_index: Some(1),
            });
            assert!(
                pass.record_timed(&gpu, &mut enc, &iv, &ov, (w, h), look, i as u32, tw)
                    .expect("accepted textures")
            );
            if let Some(q) = &qs {
                enc.resolve_query_set(q, 0..2, &resolve, 0);
                enc.copy_buffer_to_buffer(&resolve, 0, &read, 0, 16);
            }
            gpu.wait();
            let t0 = Instant::now();
            gpu.queue.submit([enc.finish()]);
            gpu.wait();
            let wall = t0.elapsed().as_secs_f64() * 1e3;
            let mut ms = wall;
            if qs.is_some() {
                read.map_async(wgpu::MapMode::Read, .., |_| {});
                gpu.wait();
                let ticks: Vec<u64> = read
                    .get_mapped_range(..)
                    .unwrap()
                    .chunks_exact(8)
                    .map(|c| u64::from_le_bytes(c.try_into().unwrap()))
                    .collect();
                ms = ticks[1].saturating_sub(ticks[0]) as f64 * period / 1e6;
            }
            if i >= 2 {
                samples[k].push(ms);
            }
        }
    }
    assert_no_gpu_errors(&gpu);
    for ((name, _), v) in looks.iter().zip(samples) {
        let (lo, hi) = (
            v.iter().cloned().fold(f64::MAX, f64::min),
            v.iter().cloned().fold(0.0, f64::max),
        );
        println!(
            "post.grade 1920x1080 {name}: median {:.3} ms (min {lo:.3}, max {hi:.3}, N = {N})",
            median(v)
        );
    }
}
