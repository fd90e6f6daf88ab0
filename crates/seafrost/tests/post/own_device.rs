//! seafrost on a device that a program made itself (`Gpu::from_parts`), through
//! `examples/own_device.rs`: the program's scene in its own HDR texture, seafrost's sun
//! shafts, tonemap and grade on it; the renderer on such a device; the program's own error
//! and device-lost callbacks left in place; a device without seafrost's limits refused.

#[path = "../../examples/own_device.rs"]
#[allow(dead_code)]
mod example;

use crate::common;
use seafrost::gpu::{Gpu, GpuError, readback, requirements};
use seafrost::post::grade::cpu;
use seafrost::render::{FrameInput, RenderError, Renderer};
use std::sync::{Arc, Mutex};

fn wrap(own: &example::CallerDevice) -> Gpu {
    Gpu::from_parts(
        own.instance.clone(),
        own.adapter.clone(),
        own.device.clone(),
        own.queue.clone(),
    )
    .unwrap_or_else(|e| panic!("the program's device: {e}"))
}

fn luma(c: [f32; 4]) -> f32 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

/// The example end to end: the PNG has the size asked for and holds the graded image; the
/// shafts brighten the sky around the sun, and the sky far from it much less;
/// the grade (a `.cube` LUT) is our CPU reference of the same look applied to the tonemapped
/// image, within 1/255; no wgpu error reached seafrost or the program's callback.
#[test]
fn the_example_draws_its_own_scene_and_runs_the_passes_on_it() {
    let _one_at_a_time = common::gpu();
    let own = example::caller_device().expect("an adapter (set WGPU_BACKEND=vulkan or gl)");
    let gpu = wrap(&own);
    assert!(gpu.is_callers_device());
    let (w, h) = (320, 180);
    let f = example::draw_and_post(&gpu, (w, h)).unwrap_or_else(|e| panic!("own_device: {e}"));
    gpu.check_errors().expect("no error in seafrost's calls");
    let seen = own.errors.lock().unwrap().clone();
    assert!(seen.is_empty(), "the program's callback saw: {seen:?}");

    let path = common::output_dir().join("own_device.png");
    example::write_png(&path, (w, h), &f.graded).expect("write the PNG");
    let png = image::open(&path).expect("read the PNG back").to_rgba8();
    assert_eq!(png.dimensions(), (w, h));
    assert_eq!(png.as_raw(), &f.graded, "the PNG is the graded image");

    // Sky pixels (not the posts, not the disc) near the sun and far from it.
    let (sx, sy) = f.sun_px;
    assert!(
        sx > 0.0 && sx < w as f32 && sy > 0.0 && sy < h as f32,
        "{:?}",
        f.sun_px
    );
    let (mut near, mut far) = ([0.0f64; 2], [0.0f64; 2]);
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            let (before, after) = (luma(f.hdr[i]), luma(f.hdr_shafts[i]));
            if !(0.3..10.0).contains(&before) {
                continue;
            }
            let d = (x as f32 + 0.5 - sx).hypot(y as f32 + 0.5 - sy);
            let sum = if (12.0..48.0).contains(&d) {
                &mut near
            } else if d > 0.5 * w as f32 {
                &mut far
            } else {
                continue;
            };
            sum[0] += before as f64;
            sum[1] += after as f64;
        }
    }
    let (gain_near, gain_far) = (near[1] / near[0], far[1] / far[0]);
    eprintln!(
        "sun at {:?} px; sky near it ×{gain_near:.3}, far from it ×{gain_far:.3}",
        f.sun_px
    );
    // Measured ×3.5 and ×1.3 (lavapipe and llvmpipe alike): the forward-scattering lobe
    // keeps most of the brightening near the sun.
    assert!(
        gain_near > 2.0,
        "the shafts brighten the sky near the sun: ×{gain_near}"
    );
    assert!(
        gain_far >= 1.0 && gain_far < 0.5 * gain_near,
        "and far less away from it: ×{gain_far} (near: ×{gain_near})"
    );

    let tonemapped = cpu::Image::new(w, h, f.tonemapped.clone());
    let want = cpu::grade_image(&tonemapped, &f.look, 0).to_rgba8();
    let worst = want
        .iter()
        .zip(&f.graded)
        .map(|(a, b)| (*a as i32 - *b as i32).abs())
        .max()
        .unwrap();
    assert!(
        worst <= 1,
        "the GPU grade is {worst}/255 from the CPU reference"
    );
    let plain = tonemapped.to_rgba8();
    let changed = plain.iter().zip(&f.graded).filter(|(a, b)| a != b).count();
    assert!(
        changed > plain.len() / 2,
        "the LUT changed {changed} of {} values",
        plain.len()
    );
}

/// The renderer on the program's device gives the image it gives on seafrost's own; the
/// program's uncaptured-error callback still gets the program's own errors (seafrost did not
/// replace it, and does not report them as its own); a loss that the program's device-lost
/// callback forwards through `loss_handler` makes seafrost's calls fail with `Lost`.
#[test]
fn the_renderer_runs_on_a_callers_device_and_leaves_its_callbacks() {
    let headless = common::gpu();
    let own = example::caller_device().expect("an adapter");
    let gpu = wrap(&own);
    let losses: Arc<Mutex<Vec<String>>> = Arc::default();
    let (seen, tell) = (losses.clone(), gpu.loss_handler());
    own.device.set_device_lost_callback(move |reason, msg| {
        seen.lock().unwrap().push(msg.clone());
        tell(reason, msg);
    });

    let scene = seafrost::testbed::courtyard(4);
    let size = (160, 90);
    let input = FrameInput::from_scene(&scene, 2.0, 0, 30.0, false);
    let frame = |gpu: &Gpu| {
        let mut r = Renderer::new(gpu, &scene, size, common::image_settings()).expect("renderer");
        r.render(gpu, &scene, &input).expect("render");
        gpu.check_errors().expect("no wgpu error");
        readback::read_rgba8(gpu, r.output()).expect("read back")
    };
    let ours = frame(&headless);
    let theirs = frame(&gpu);
    let worst = ours
        .iter()
        .zip(&theirs)
        .map(|(a, b)| (*a as i32 - *b as i32).abs())
        .max()
        .unwrap();
    assert!(worst <= 1, "the two devices' frames differ by {worst}/255");
    assert!(own.errors.lock().unwrap().is_empty());

    // The program's own mistake reaches the program's callback, not seafrost.
    let _bad = own.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("zero-sized, on purpose"),
        size: wgpu::Extent3d {
            width: 0,
            height: 0,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    assert_eq!(
        own.errors.lock().unwrap().len(),
        1,
        "the program's callback got its error"
    );
    gpu.check_errors()
        .expect("the program's error is not seafrost's");

    own.device.destroy();
    let lost = gpu.check_lost().expect_err("the loss was forwarded");
    assert!(
        matches!(lost, GpuError::Lost(ref why) if why.contains("destroyed")),
        "{lost}"
    );
    assert!(
        !losses.lock().unwrap().is_empty(),
        "the program's callback saw the loss"
    );
    let again = Renderer::new(&gpu, &scene, size, common::image_settings());
    assert!(
        matches!(again, Err(RenderError::Gpu(GpuError::Lost(_)))),
        "{:?}",
        again.err()
    );
}

/// A device without seafrost's limits is refused, naming what is missing; seafrost's own
/// device has everything it asks of a caller's.
#[test]
fn a_device_without_the_limits_is_refused_by_name() {
    let headless = common::gpu();
    assert_eq!(
        requirements::missing(&headless.adapter, &headless.device),
        Vec::<String>::new()
    );
    let own = example::caller_device().expect("an adapter");
    let (device, queue) = pollster::block_on(own.adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("webgl2 limits"),
        required_limits: wgpu::Limits::downlevel_webgl2_defaults(),
        ..Default::default()
    }))
    .expect("a device with low limits");
    let e = Gpu::from_parts(own.instance.clone(), own.adapter.clone(), device, queue)
        .err()
        .expect("refused");
    let GpuError::Unsupported { missing, .. } = &e else {
        panic!("{e}");
    };
    assert!(
        missing
            .iter()
            .any(|m| m.starts_with("limit max_storage_buffers_per_shader_stage")),
        "{e}"
    );
    assert!(e.to_string().contains("lacks what seafrost needs"), "{e}");
}
