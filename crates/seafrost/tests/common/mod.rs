//! Shared harness of the GPU tests: a headless device, rendering a scene, reading it back, and
//! comparing images with NVIDIA FLIP against the reference PNGs in `tests/reference/`.
//!
//! * The device honours `WGPU_BACKEND` (CI runs the suite with `vulkan` on Mesa lavapipe and
//!   with `gl` on Mesa llvmpipe). No adapter is a test FAILURE, never a skip: a suite that
//!   silently skips on a machine without a driver tests nothing.
//! * `SEAFROST_UPDATE_REFERENCES=1` rewrites the reference PNGs instead of comparing.
//! * A failed comparison writes `target/test-output/NAME.actual.png` and `NAME.diff.png` (the
//!   FLIP error map, magma colours) and prints both paths.
//!
//! The four test binaries (`tests/{render,water,post,scene_and_frozen}/main.rs`) each include this
//! file with `#[path = "../common/mod.rs"] mod common;`; not every binary uses every item.
#![allow(dead_code)]

use glam::{Mat4, Vec3, Vec4};
use seafrost::gpu::{Gpu, readback};
use seafrost::render::{FrameInput, RenderSettings, Renderer, camera};
use seafrost::scene::{CameraPose, Scene};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, OnceLock};

/// The image-test size.
pub const W: u32 = 320;
pub const H: u32 = 180;

/// Image-test thresholds, on the FLIP error map of (reference, actual), both sRGB 8-bit,
/// at FLIP's default 67 pixels per degree.
///
/// * `MAX_MEAN_FLIP = 0.02`: the mean error catches global changes (exposure, tonemapping,
///   the sky's colour, the sun's angle). FLIP is strict in the darks: on the courtyard, +2 %
///   linear brightness scores 0.03, +1 8-bit level on every pixel 0.035, one stop 0.45. Driver
///   rounding noise of ±1 level on 30 % of the values scores 0.01 and passes.
/// * `MAX_FRACTION_OVER = 0.2 %` of the pixels (115) may exceed `PIXEL_ERROR = 0.1`: a mean
///   over 57 600 pixels hides local breakage (a missing object, a moved shadow, acne). FLIP
///   spreads a local error over its neighbourhood: an 8×8 block of wrong colour puts 0.5 %
///   of the pixels over 0.1 and fails.
///
/// Measured between the two software rasterizers (references from Vulkan lavapipe, compared
/// on GL llvmpipe, Mesa 22.3.6): mean ≤ 0.0005, max 0.035, no pixel over 0.1 — two orders
/// of magnitude inside both limits. `render_images::flip_thresholds_catch_visible_changes`
/// checks that the limits fail real changes and pass rounding noise.
pub const MAX_MEAN_FLIP: f32 = 0.02;
pub const PIXEL_ERROR: f32 = 0.1;
pub const MAX_FRACTION_OVER: f32 = 0.002;

static GPU: OnceLock<Mutex<Gpu>> = OnceLock::new();

/// The shared headless device of this test binary. Tests that use it run one at a time (the
/// software rasterizers use every core anyway), and each starts with a clean error list. Every
/// GPU test of a binary takes this one device (one lock), so the former files, now modules of
/// one binary that runs tests on parallel threads, still never render at the same time.
///
/// Panics (fails the test) when there is no adapter.
pub fn gpu() -> MutexGuard<'static, Gpu> {
    let m = GPU.get_or_init(|| {
        let gpu = Gpu::headless().unwrap_or_else(|e| {
            panic!(
                "{e}\nThe GPU tests need an adapter and never skip: install mesa-vulkan-drivers (lavapipe) \
                 and run with WGPU_BACKEND=vulkan, or WGPU_BACKEND=gl for llvmpipe."
            )
        });
        eprintln!("test adapter: {} ({:?}, {})", gpu.info.name, gpu.info.backend, gpu.info.driver_info);
        Mutex::new(gpu)
    });
    let g = m.lock().unwrap_or_else(|e| e.into_inner());
    let stale = g.take_errors();
    assert!(
        stale.is_empty(),
        "wgpu errors left over from an earlier test: {stale:?}"
    );
    g
}

/// Fail the test on any wgpu validation error so far.
pub fn assert_no_gpu_errors(gpu: &Gpu) {
    if let Err(e) = gpu.check_errors() {
        panic!("{e}");
    }
}

/// Settings for deterministic image tests of the built-in test scenes: the defaults (every
/// pass runs, auto exposure included: its first frame adopts the metered exposure without
/// adaptation). A scene file's own settings come with it (`seafrost::scene_file::Loaded`).
pub fn image_settings() -> RenderSettings {
    RenderSettings::default()
}

/// `s` without the passes that spread a change over the whole frame (bloom, auto exposure,
/// sun shafts, camera and object blur): a test that renders with and without an effect then
/// sees only the pixels the effect itself changed.
pub fn without_frame_wide_passes(s: &mut RenderSettings) {
    s.bloom.enabled = false;
    s.exposure.auto = false;
    s.sun_shafts.enabled = false;
    s.camera_blur.enabled = false;
    s.object_blur.enabled = false;
}

/// Create a renderer for `scene` at `size` and render one frame at scene time `time` with the
/// scene's own camera path (`FrameInput::from_scene`, 30 fps). A single frame from a fresh
/// renderer is a pure function of `time`: auto exposure adopts its metered value on the
/// first frame. Fails on any wgpu error.
pub fn render_scene(
    gpu: &Gpu,
    scene: &Scene,
    settings: RenderSettings,
    time: f32,
    size: (u32, u32),
) -> Renderer {
    let mut r =
        Renderer::new(gpu, scene, size, settings).unwrap_or_else(|e| panic!("Renderer::new: {e}"));
    let input = FrameInput::from_scene(scene, time, 0, 30.0, false);
    r.render(gpu, scene, &input)
        .unwrap_or_else(|e| panic!("render: {e}"));
    assert_no_gpu_errors(gpu);
    r
}

/// Render with a given camera pose (held still).
pub fn render_with_camera(
    gpu: &Gpu,
    scene: &Scene,
    settings: RenderSettings,
    time: f32,
    size: (u32, u32),
    pose: CameraPose,
) -> Renderer {
    let mut r =
        Renderer::new(gpu, scene, size, settings).unwrap_or_else(|e| panic!("Renderer::new: {e}"));
    let input = FrameInput {
        time,
        dt: 1.0 / 30.0,
        camera: pose,
        prev_camera: pose,
        frame_index: 0,
    };
    r.render(gpu, scene, &input)
        .unwrap_or_else(|e| panic!("render: {e}"));
    assert_no_gpu_errors(gpu);
    r
}

/// The tonemapped output as tightly packed RGB8, top row first.
pub fn read_output_rgb8(gpu: &Gpu, r: &Renderer) -> Vec<u8> {
    let rgba = readback::read_rgba8(gpu, r.output()).expect("read back the output");
    rgba.chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect()
}

/// The linear HDR scene colour (before exposure), top row first.
pub fn read_hdr(gpu: &Gpu, r: &Renderer) -> Vec<[f32; 4]> {
    readback::read_rgba_f32(gpu, r.hdr()).expect("read back the HDR target")
}

/// The renderer's view-projection for `pose` (reversed-z infinite perspective, as in
/// `Renderer::render`).
pub fn view_proj(scene: &Scene, pose: &CameraPose, size: (u32, u32)) -> Mat4 {
    let aspect = size.0 as f32 / size.1 as f32;
    camera::projection(scene.camera.fov_y_deg, aspect, scene.camera.near) * pose.view()
}

/// The world-space ray (origin, unit direction) through the centre of pixel (x, y), top-left
/// origin, from the inverse view-projection.
pub fn pixel_ray(inv_view_proj: Mat4, x: u32, y: u32, size: (u32, u32)) -> (Vec3, Vec3) {
    let ndc_x = (x as f32 + 0.5) / size.0 as f32 * 2.0 - 1.0;
    let ndc_y = 1.0 - (y as f32 + 0.5) / size.1 as f32 * 2.0;
    let unproject = |z: f32| {
        let p = inv_view_proj * Vec4::new(ndc_x, ndc_y, z, 1.0);
        p.truncate() / p.w
    };
    // Reversed z: device depth 1 is the near plane, small depths are far away.
    let near = unproject(1.0);
    let far = unproject(1e-4);
    (near, (far - near).normalize())
}

/// Where the ray meets the plane y = `height`, if in front.
pub fn hit_plane_y(origin: Vec3, dir: Vec3, height: f32) -> Option<Vec3> {
    if dir.y.abs() < 1e-9 {
        return None;
    }
    let t = (height - origin.y) / dir.y;
    (t > 0.0).then(|| origin + dir * t)
}

/// Slab test: the ray enters the box [min, max] at a distance in (0, max_t).
pub fn ray_hits_box(origin: Vec3, dir: Vec3, min: Vec3, max: Vec3, max_t: f32) -> bool {
    let inv = dir.recip();
    let t0 = (min - origin) * inv;
    let t1 = (max - origin) * inv;
    let tmin = t0.min(t1).max_element();
    let tmax = t0.max(t1).min_element();
    tmax >= tmin.max(0.0) && tmin < max_t
}

/// `target/test-output`, next to the test executable (honours `CARGO_TARGET_DIR`).
pub fn output_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    // target/<profile>/deps/<test binary>
    let target = exe
        .parent()
        .and_then(Path::parent)
        .and_then(Path::parent)
        .map(Path::to_path_buf);
    let dir = target
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target"))
        .join("test-output");
    std::fs::create_dir_all(&dir).expect("create target/test-output");
    dir
}

pub fn reference_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/reference")
        .join(format!("{name}.png"))
}

pub fn update_references() -> bool {
    std::env::var("SEAFROST_UPDATE_REFERENCES").is_ok_and(|v| !v.is_empty() && v != "0")
}

pub fn save_rgb8(path: &Path, w: u32, h: u32, rgb: &[u8]) {
    image::save_buffer(path, rgb, w, h, image::ExtendedColorType::Rgb8)
        .unwrap_or_else(|e| panic!("writing {}: {e}", path.display()));
}

/// FLIP statistics of one comparison.
#[derive(Clone, Copy, Debug)]
pub struct FlipStats {
    pub mean: f32,
    pub max: f32,
    pub fraction_over: f32,
}

/// FLIP error map of `test` against `reference` (both RGB8, same size) and its statistics.
pub fn flip_compare(
    w: u32,
    h: u32,
    reference: &[u8],
    test: &[u8],
) -> (nv_flip::FlipImageFloat, FlipStats) {
    let r = nv_flip::FlipImageRgb8::with_data(w, h, reference);
    let t = nv_flip::FlipImageRgb8::with_data(w, h, test);
    let map = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let v = map.to_vec();
    let mean = v.iter().sum::<f32>() / v.len() as f32;
    let max = v.iter().cloned().fold(0.0, f32::max);
    let over = v.iter().filter(|&&e| e > PIXEL_ERROR).count() as f32 / v.len() as f32;
    (
        map,
        FlipStats {
            mean,
            max,
            fraction_over: over,
        },
    )
}

/// Compare an RGB8 image with `tests/reference/NAME.png` (or rewrite it when
/// `SEAFROST_UPDATE_REFERENCES` is set). On failure, write the actual image and the FLIP
/// error map to `target/test-output/` and panic with both paths.
/// The reference a render on this run's backend is compared with: `NAME.gl.png` on GL where
/// one exists, else `NAME.png`. A shot whose two backends differ by more than the allowance
/// (the water's sun sparkles seen from below, where the backends' last-bit rounding of the
/// normal flips single pixels) keeps one reference per backend; the FLIP limits stay the same.
fn backend_reference(name: &str) -> PathBuf {
    let gl = std::env::var("WGPU_BACKEND").is_ok_and(|b| b.eq_ignore_ascii_case("gl"));
    let own = reference_path(&format!("{name}.gl"));
    if gl && own.exists() {
        own
    } else {
        reference_path(name)
    }
}

pub fn check_reference(name: &str, w: u32, h: u32, rgb: &[u8]) -> Option<FlipStats> {
    let ref_path = backend_reference(name);
    let out = output_dir();
    let actual_path = out.join(format!("{name}.actual.png"));
    if update_references() {
        std::fs::create_dir_all(ref_path.parent().unwrap()).unwrap();
        save_rgb8(&ref_path, w, h, rgb);
        eprintln!("{name}: reference rewritten: {}", ref_path.display());
        return None;
    }
    let reference = match image::open(&ref_path) {
        Ok(img) => img.into_rgb8(),
        Err(e) => {
            save_rgb8(&actual_path, w, h, rgb);
            panic!(
                "{name}: no usable reference {} ({e}).\n  actual: {}\n  Run with SEAFROST_UPDATE_REFERENCES=1 to create it (and look at it).",
                ref_path.display(),
                actual_path.display()
            );
        }
    };
    if reference.dimensions() != (w, h) {
        save_rgb8(&actual_path, w, h, rgb);
        panic!(
            "{name}: reference is {:?} but the render is {w}x{h}\n  actual: {}",
            reference.dimensions(),
            actual_path.display()
        );
    }
    let (map, stats) = flip_compare(w, h, reference.as_raw(), rgb);
    eprintln!(
        "{name}: FLIP mean {:.5} (max {MAX_MEAN_FLIP}), max {:.4}, pixels over {PIXEL_ERROR}: {:.3}% (max {:.1}%)",
        stats.mean,
        stats.max,
        stats.fraction_over * 100.0,
        MAX_FRACTION_OVER * 100.0
    );
    if stats.mean > MAX_MEAN_FLIP || stats.fraction_over > MAX_FRACTION_OVER {
        save_rgb8(&actual_path, w, h, rgb);
        let diff = map.apply_color_lut(&nv_flip::magma_lut());
        let diff_path = out.join(format!("{name}.diff.png"));
        save_rgb8(&diff_path, w, h, &diff.to_vec());
        panic!(
            "{name}: image differs from {}\n  FLIP mean {:.5} (limit {MAX_MEAN_FLIP}), {:.3}% of pixels over {PIXEL_ERROR} (limit {:.1}%)\n  actual: {}\n  diff:   {}\n  If the change is intended, rerun with SEAFROST_UPDATE_REFERENCES=1 and look at the new reference.",
            ref_path.display(),
            stats.mean,
            stats.fraction_over * 100.0,
            MAX_FRACTION_OVER * 100.0,
            actual_path.display(),
            diff_path.display()
        );
    }
    Some(stats)
}

/// Relative-plus-absolute closeness: |a − b| ≤ rel·|b| + abs.
pub fn close(a: f32, b: f32, rel: f32, abs: f32) -> bool {
    (a - b).abs() <= rel * b.abs() + abs && a.is_finite()
}

// ---- test-only GPU evaluation: a fragment shader that reads parameter textures ----------

/// Upload `data` (RGBA f32 per texel) as a `w`×`h` Rgba32Float texture for `textureLoad`.
pub fn float_texture(gpu: &Gpu, label: &str, w: u32, h: u32, data: &[[f32; 4]]) -> wgpu::Texture {
    assert_eq!(data.len(), (w * h) as usize);
    let tex = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: w,
            height: h,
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
        wgpu::TexelCopyTextureInfo {
            texture: &tex,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        bytemuck::cast_slice(data),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(w * 16),
            rows_per_image: Some(h),
        },
        wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
    );
    tex
}

/// Run fragment entry `fs_entry` of `source` (a top-level WGSL shader, composed by
/// `Gpu::shader`, which must define the entry `vs_fullscreen`) over a `w`×`h` target, with `inputs` bound as
/// `texture_2d<f32>` at group 0, bindings 0.., and read the target back.
///
/// The entry returns `@location(0) vec4u`: its f32 results `bitcast<vec4u>(...)`. The target
/// is Rgba32Uint, because wgpu's GL backend cannot render to Rgba32Float (a downlevel
/// restriction), and the bit pattern comes back exactly.
pub fn run_fragment(
    gpu: &Gpu,
    source: &str,
    fs_entry: &str,
    w: u32,
    h: u32,
    inputs: &[&wgpu::Texture],
) -> Vec<[f32; 4]> {
    let d = &gpu.device;
    let module = gpu.shader("test", source);
    let entries: Vec<wgpu::BindGroupLayoutEntry> = (0..inputs.len() as u32)
        .map(|b| wgpu::BindGroupLayoutEntry {
            binding: b,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        })
        .collect();
    let layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("test"),
        entries: &entries,
    });
    let views: Vec<wgpu::TextureView> = inputs
        .iter()
        .map(|t| t.create_view(&Default::default()))
        .collect();
    let bg_entries: Vec<wgpu::BindGroupEntry> = views
        .iter()
        .enumerate()
        .map(|(i, v)| wgpu::BindGroupEntry {
            binding: i as u32,
            resource: wgpu::BindingResource::TextureView(v),
        })
        .collect();
    let bind = d.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("test"),
        layout: &layout,
        entries: &bg_entries,
    });
    let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("test"),
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let format = wgpu::TextureFormat::Rgba32Uint;
    let pipeline = seafrost::render::util::fullscreen_pipeline(
        gpu, "test", &pl, &module, fs_entry, format, None,
    );
    let target = seafrost::render::util::render_target(
        gpu,
        "test.target",
        (w, h),
        format,
        wgpu::TextureUsages::COPY_SRC,
    );
    let view = target.create_view(&Default::default());
    let mut enc = d.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("test"),
    });
    seafrost::render::util::fullscreen_pass(&mut enc, "test", &view, &pipeline, &bind);
    gpu.queue.submit([enc.finish()]);
    assert_no_gpu_errors(gpu);
    let bytes = readback::read_texture(gpu, &target, 0).expect("read back the test target");
    assert_no_gpu_errors(gpu);
    bytes
        .chunks_exact(16)
        .map(|c| {
            std::array::from_fn(|i| {
                f32::from_le_bytes([c[4 * i], c[4 * i + 1], c[4 * i + 2], c[4 * i + 3]])
            })
        })
        .collect()
}
