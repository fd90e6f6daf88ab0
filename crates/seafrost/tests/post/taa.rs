//! Temporal anti-aliasing: the resolve against its CPU twin, convergence toward the
//! supersampled image on a still scene, no trail behind a moving object, zero velocity for a
//! still camera under the jitter, and the resets (first frame, resize, camera cut).

use crate::common::{self, flip_compare};
use seafrost::gpu::{Gpu, readback, util};
use seafrost::post::fxaa::Antialiasing;
use seafrost::post::taa::{Taa, TaaSettings, TaaUniform, TaaViews, cpu};
use seafrost::render::{FrameInput, RenderSettings, Renderer, Supersampled};

fn clear_to(v: &wgpu::TextureView, r: f64) -> Option<wgpu::RenderPassColorAttachment<'_>> {
    Some(wgpu::RenderPassColorAttachment {
        view: v,
        depth_slice: None,
        resolve_target: None,
        ops: wgpu::Operations {
            load: wgpu::LoadOp::Clear(wgpu::Color {
                r,
                g: 0.0,
                b: 0.0,
                a: 0.0,
            }),
            store: wgpu::StoreOp::Store,
        },
    })
}

fn view(t: &wgpu::Texture) -> wgpu::TextureView {
    t.create_view(&wgpu::TextureViewDescriptor::default())
}

/// A deterministic value in [0, 1) (a hash of `i`).
fn rnd(i: u32) -> f32 {
    let mut x = i.wrapping_mul(0x9E37_79B9) ^ 0x85EB_CA6B;
    x ^= x >> 15;
    x = x.wrapping_mul(0x2C1B_3C6D);
    x ^= x >> 12;
    (x & 0xFFFF) as f32 / 65536.0
}

/// An `Rgba16Float` texture holding `rgb` (alpha 1), and the values as the GPU holds them.
fn upload_hdr(gpu: &Gpu, (w, h): (u32, u32), rgb: &[[f32; 3]]) -> (wgpu::Texture, cpu::Image) {
    let t = util::render_target(
        gpu,
        "taa test input",
        (w, h),
        wgpu::TextureFormat::Rgba16Float,
        wgpu::TextureUsages::COPY_DST,
    );
    let half: Vec<u16> = rgb
        .iter()
        .flat_map(|c| [c[0], c[1], c[2], 1.0])
        .map(util::f32_to_half)
        .collect();
    gpu.queue.write_texture(
        t.as_image_copy(),
        bytemuck::cast_slice(&half),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(w * 8),
            rows_per_image: Some(h),
        },
        wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
    );
    let rounded = rgb
        .iter()
        .map(|c| c.map(|v| readback::half_to_f32(util::f32_to_half(v))))
        .collect();
    (
        t,
        cpu::Image {
            width: w,
            height: h,
            rgb: rounded,
        },
    )
}

/// The resolve and the sharpening of a synthetic 16×8 frame (noise with a few hot pixels, a
/// history that is partly far outside the neighbourhood; depth 0.5, ids 1, velocities 0 or 2 px, the
/// auto exposure's state 0.8, the particles' coverage 0, 0, ½, 1 in turn for the reactive
/// mask, the water's coverage 0, 1, 0 in turn with no motion of its own) match the CPU twin
/// within 0.5 % (f16 targets), still and with every surface moving 2 px a frame.
#[test]
fn taa_gpu_matches_the_cpu_twin() {
    let gpu = common::gpu();
    // Still, and every surface moving 2 px right (the history read 2 px left; the first two
    // columns' history is off screen; the weight raised by the speed).
    for shift in [0u32, 2] {
        twin(&gpu, shift);
    }
}

fn twin(gpu: &seafrost::gpu::Gpu, shift: u32) {
    let (w, h) = (16u32, 8u32);
    let n = (w * h) as usize;
    let cur: Vec<[f32; 3]> = (0..n as u32)
        .map(|i| {
            let hot = if i % 17 == 5 { 30.0 } else { 1.0 };
            [rnd(3 * i) * hot, rnd(3 * i + 1), rnd(3 * i + 2) * 2.0]
        })
        .collect();
    let hist: Vec<[f32; 3]> = (0..n as u32)
        .map(|i| {
            let far = if i % 5 == 0 { 6.0 } else { 1.0 };
            [rnd(7 * i + 100) * far, rnd(7 * i + 101), rnd(7 * i + 102)]
        })
        .collect();
    let (cur_t, cur_img) = upload_hdr(gpu, (w, h), &cur);
    let (hist_t, hist_img) = upload_hdr(gpu, (w, h), &hist);
    let hdr = wgpu::TextureFormat::Rgba16Float;
    let vel = wgpu::TextureFormat::Rg16Float;
    let mk = |label, format, extra| util::render_target(gpu, label, (w, h), format, extra);
    let src = wgpu::TextureUsages::COPY_SRC;
    let depth = mk("depth", wgpu::TextureFormat::Depth32Float, src);
    let ids = mk(
        "ids",
        wgpu::TextureFormat::R32Uint,
        wgpu::TextureUsages::COPY_DST,
    );
    let velocity = mk("velocity", vel, src);
    let prev_velocity = mk("prev velocity", vel, src);
    let history_out = mk("history out", hdr, src);
    let velocity_out = mk("velocity out", vel, src);
    let output = mk("output", hdr, src);
    gpu.queue.write_texture(
        ids.as_image_copy(),
        bytemuck::cast_slice(&vec![1u32; n]),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(w * 4),
            rows_per_image: Some(h),
        },
        ids.size(),
    );
    // The particles' coverage: none, none, half, whole (the reactive mask).
    let cov8: Vec<u8> = (0..n).map(|i| [0u8, 0, 128, 255][i % 4]).collect();
    let coverage = mk(
        "coverage",
        wgpu::TextureFormat::R8Unorm,
        wgpu::TextureUsages::COPY_DST,
    );
    gpu.queue.write_texture(
        coverage.as_image_copy(),
        &cov8,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(w),
            rows_per_image: Some(h),
        },
        coverage.size(),
    );
    // The water's coverage (z of its motion target): none, whole, none.
    let water_z = |i: usize| [0.0f32, 1.0, 0.0][i % 3];
    let water_rgb: Vec<[f32; 3]> = (0..n).map(|i| [0.0, 0.0, water_z(i)]).collect();
    let (water_t, _) = upload_hdr(gpu, (w, h), &water_rgb);
    let exposure = util::storage_buffer(gpu, "exposure", 16);
    gpu.queue
        .write_buffer(&exposure, 0, bytemuck::cast_slice(&[0.8f32, 0.0, 0.0, 0.0]));
    let taa = Taa::new(gpu, (w, h));
    let s = TaaSettings::default();
    let mut u = TaaUniform::new((w, h), &s, false, (0.3, true));
    let jitter = [0.3f32, -0.2];
    (u.params3[1], u.params3[2]) = (jitter[0], jitter[1]);
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    {
        // depth 0.5 everywhere, velocities `shift` px right, now and with the history (exact
        // in f16: 2/16)
        let dv = view(&depth);
        let (v1, v2) = (view(&velocity), view(&prev_velocity));
        let vx = shift as f64 / w as f64;
        enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("clear"),
            color_attachments: &[clear_to(&v1, vx), clear_to(&v2, vx)],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &dv,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0.5),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
    }
    let views = [
        view(&cur_t),
        view(&hist_t),
        view(&depth),
        view(&velocity),
        view(&ids),
        view(&prev_velocity),
        view(&history_out),
        view(&velocity_out),
        view(&output),
        view(&coverage),
        view(&water_t),
    ];
    let tv = TaaViews {
        current: &views[0],
        history: &views[1],
        depth: &views[2],
        velocity: &views[3],
        id: &views[4],
        prev_velocity: &views[5],
        exposure: &exposure,
        water_motion: Some(&views[10]),
        coverage: Some(&views[9]),
        history_out: &views[6],
        velocity_out: &views[7],
        output: &views[8],
    };
    taa.record_views(gpu, &mut enc, &tv, &u);
    gpu.queue.submit([enc.finish()]);
    let got_hist = readback::read_rgba_f32(gpu, &history_out).unwrap();
    let got_out = readback::read_rgba_f32(gpu, &output).unwrap();
    common::assert_no_gpu_errors(gpu);
    let e = 0.8;
    // The history as the GPU reads it: `shift` px to the left (a whole texel: Catmull-Rom
    // returns it exactly).
    let hist_img = cpu::Image {
        width: w,
        height: h,
        rgb: (0..n)
            .map(|i| {
                hist_img.rgb[if i as u32 % w >= shift {
                    i - shift as usize
                } else {
                    i
                }]
            })
            .collect(),
    };
    let resolved: Vec<[f32; 3]> = (0..n as i32)
        .map(|i| {
            let p = (i % w as i32, i / w as i32);
            let cov = cov8[i as usize] as f32 / 255.0;
            let reactive = cpu::reactive_alpha(
                cpu::reactive_alpha(s.blend, cov, s.reactive),
                water_z(i as usize),
                s.water_reactive,
            );
            let speed = shift as f32;
            let alpha = if (p.0 as u32) < shift {
                1.0 // the history is off screen
            } else {
                cpu::motion_alpha(reactive, s.blend, s.motion_response, speed)
            };
            cpu::resolve_still(
                &cur_img,
                &hist_img,
                p,
                (alpha, s.clip_gamma, e),
                (jitter, s.filter_k),
            )
        })
        .collect();
    let res_img = cpu::Image {
        width: w,
        height: h,
        rgb: resolved.clone(),
    };
    let close = |a: f32, b: f32| (a - b).abs() <= 5e-3 * b.abs().max(a.abs()) + 2e-4;
    let (mut worst, mut clipped) = (0.0f32, 0);
    for i in 0..n {
        let p = (i as i32 % w as i32, i as i32 / w as i32);
        let want_out = cpu::sharpen(&res_img, p, s.sharpen, e);
        for c in 0..3 {
            let (g, r) = (got_hist[i][c], resolved[i][c]);
            assert!(close(g, r), "resolve at {p:?}[{c}]: GPU {g} CPU {r}");
            let (g2, r2) = (got_out[i][c], want_out[c]);
            assert!(close(g2, r2), "sharpen at {p:?}[{c}]: GPU {g2} CPU {r2}");
            worst = worst.max((g - r).abs() / r.abs().max(1e-3));
        }
        let hw = cpu::rgb_to_ycocg(cpu::to_weighted(hist_img.rgb[i], e));
        let keep = cpu::from_weighted(cpu::ycocg_to_rgb(hw), e);
        let x = cpu::resolve_still(
            &cur_img,
            &hist_img,
            p,
            (0.0, s.clip_gamma, e),
            (jitter, s.filter_k),
        );
        if (x[0] - keep[0]).abs() > 1e-3 * (1.0 + keep[0]) {
            clipped += 1;
        }
    }
    eprintln!(
        "taa twin, {shift} px: worst relative difference {worst:.2e}; {clipped} of {n} pixels clipped"
    );
    // The input exercises the clip: most pixels' history is outside the variance box.
    assert!(clipped > n / 4, "only {clipped} of {n} pixels were clipped");
}

fn taa_settings() -> RenderSettings {
    let mut s = RenderSettings::default();
    s.antialiasing.mode = Antialiasing::Taa;
    s
}

fn counter(r: &Renderer, name: &str) -> Option<f64> {
    r.stats.counters.iter().find(|c| c.0 == name).map(|c| c.1)
}

/// The scene with every object's animation removed (frozen in time: nothing has a velocity).
fn frozen(mut scene: seafrost::scene::Scene) -> seafrost::scene::Scene {
    for o in &mut scene.objects {
        o.animation = seafrost::scene::Animation::None;
    }
    scene
}

/// `frames` frames of one frozen instant (the same input each time: only the jitter moves).
fn still_frames(
    gpu: &Gpu,
    scene: &seafrost::scene::Scene,
    s: RenderSettings,
    t: f32,
    size: (u32, u32),
    frames: u32,
) -> Vec<u8> {
    let mut r = Renderer::new(gpu, scene, size, s).unwrap();
    let input = FrameInput::from_scene(scene, t, 0, 30.0, true);
    for _ in 0..frames {
        r.render(gpu, scene, &input).unwrap();
    }
    common::assert_no_gpu_errors(gpu);
    common::read_output_rgb8(gpu, &r)
}

fn reference(
    gpu: &Gpu,
    scene: &seafrost::scene::Scene,
    s: RenderSettings,
    t: f32,
    size: (u32, u32),
) -> Vec<u8> {
    let mut ss = Supersampled::new(gpu, scene, size, s, 4).unwrap();
    let input = FrameInput::from_scene(scene, t, 0, 30.0, true);
    ss.render(gpu, scene, &input).unwrap();
    common::assert_no_gpu_errors(gpu);
    readback::read_rgba8(gpu, ss.output())
        .unwrap()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect()
}

/// The courtyard at 160×90, t = 6 s, frozen in time (no animation) and seen from a still
/// camera, at a fixed exposure (EV100 1.5, near what the eye adaptation picks): after 24
/// frames TAA is nearer the 4× supersampled image than no anti-aliasing, and within
/// [`TAA_COURTYARD_LIMIT`]. The exposure is fixed because the eye adaptation meters the
/// image TAA has already smoothed (a log-luminance histogram: a smoothed edge meters
/// brighter), which darkens the whole frame by ~0.3 of an 8-bit level against the reference,
/// and FLIP counts that in every pixel (docs/QUALITY.md, "Anti-aliasing").
#[test]
fn taa_converges_toward_the_supersampled_image() {
    let gpu = common::gpu();
    let scene = frozen(seafrost::testbed::courtyard(4));
    let (size, t) = ((160, 90), 6.0);
    let fixed = |mut s: RenderSettings| {
        s.exposure.auto = false;
        s.exposure.fixed_ev = 1.5;
        s
    };
    let reference = reference(&gpu, &scene, fixed(RenderSettings::default()), t, size);
    let off = still_frames(&gpu, &scene, fixed(RenderSettings::default()), t, size, 24);
    let taa = still_frames(&gpu, &scene, fixed(taa_settings()), t, size, 24);
    let (_, e_off) = flip_compare(size.0, size.1, &reference, &off);
    let (_, e_taa) = flip_compare(size.0, size.1, &reference, &taa);
    eprintln!(
        "courtyard 160x90 t=6 still: FLIP against 4x: off {:.5}, taa {:.5}",
        e_off.mean, e_taa.mean
    );
    assert!(e_taa.mean < e_off.mean, "taa {e_taa:?} off {e_off:?}");
    assert!(e_taa.mean <= TAA_COURTYARD_LIMIT, "taa {e_taa:?}");
}

/// The FLIP mean TAA must stay under on the courtyard test shot: measured 0.02904 on lavapipe
/// and on llvmpipe (off: 0.03287, 0.03288), the limit 0.030 (3 % above).
const TAA_COURTYARD_LIMIT: f32 = 0.030;

/// A white square sliding over a black sky at 4 m/s (0.48 px a frame at 160×90, 30 fps... and
/// faster at 24 m/s), seen by a still camera: after 16 frames, no pixel outside the square's
/// sharp silhouette (dilated by one pixel for the anti-aliased edge) is brighter than 24
/// levels of 255 in the TAA frame.
#[test]
fn taa_leaves_no_trail_behind_a_moving_object() {
    let gpu = common::gpu();
    let size = (160u32, 90u32);
    for speed in [4.0f32, 24.0] {
        let scene = seafrost::testbed::moving_quad(speed);
        let run = |s: RenderSettings| {
            let mut r = Renderer::new(&gpu, &scene, size, s).unwrap();
            for i in 0..16 {
                let input = FrameInput::from_scene(&scene, 1.5, i, 30.0, true);
                r.render(&gpu, &scene, &input).unwrap();
            }
            common::assert_no_gpu_errors(&gpu);
            common::read_output_rgb8(&gpu, &r)
        };
        let mut off_s = RenderSettings::default();
        let mut taa_s = taa_settings();
        for s in [&mut off_s, &mut taa_s] {
            s.camera_blur.enabled = false;
            s.object_blur.enabled = false;
        }
        let off = run(off_s);
        let taa = run(taa_s);
        let (w, h) = (size.0 as i32, size.1 as i32);
        let lit = |img: &[u8], x: i32, y: i32, thr: u8| {
            let i = 3 * (y * w + x) as usize;
            img[i..i + 3].iter().any(|&v| v > thr)
        };
        let mut trail = 0;
        for y in 0..h {
            for x in 0..w {
                let near = (-1..=1).any(|dy| {
                    (-1..=1).any(|dx| {
                        let (a, b) = (x + dx, y + dy);
                        a >= 0 && b >= 0 && a < w && b < h && lit(&off, a, b, 24)
                    })
                });
                if !near && lit(&taa, x, y, 24) {
                    trail += 1;
                }
            }
        }
        eprintln!("moving quad at {speed} m/s: {trail} trail pixels");
        // The limit is TRAIL_LIMIT pixels (0: `==`, as clippy wants for the minimum).
        assert_eq!(trail, TRAIL_LIMIT, "pixels of trail at {speed} m/s");
    }
}

/// Trail pixels allowed behind the moving square: measured 0 at both speeds on lavapipe.
const TRAIL_LIMIT: usize = 0;

/// With TAA on and a still camera, the projection is jittered but the velocity target is zero
/// everywhere (the jitter is in both frames' matrices); the frame differs from the one before
/// (the jitter moved it).
#[test]
fn the_jitter_is_not_in_the_velocity() {
    let gpu = common::gpu();
    let scene = frozen(seafrost::testbed::courtyard(4));
    let mut r = Renderer::new(&gpu, &scene, (64, 36), taa_settings()).unwrap();
    let input = FrameInput::from_scene(&scene, 6.0, 0, 30.0, true);
    r.render(&gpu, &scene, &input).unwrap();
    let v = readback::read_texture(&gpu, &r.targets().velocity, 0).unwrap();
    common::assert_no_gpu_errors(&gpu);
    let moving = v
        .chunks_exact(4)
        .filter(|p| {
            let x = readback::half_to_f32(u16::from_le_bytes([p[0], p[1]]));
            let y = readback::half_to_f32(u16::from_le_bytes([p[2], p[3]]));
            x != 0.0 || y != 0.0
        })
        .count();
    assert_eq!(
        moving, 0,
        "{moving} pixels with velocity under a still camera"
    );
}

/// The history is reset on the first frame, after a resize and on a camera cut (a frame whose
/// previous camera is not the camera of the frame before), and kept otherwise.
#[test]
fn taa_resets_on_the_first_frame_resizes_and_cuts() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::courtyard(4);
    let mut r = Renderer::new(&gpu, &scene, (48, 27), taa_settings()).unwrap();
    let still = FrameInput::from_scene(&scene, 6.0, 0, 30.0, true);
    let mut resets = Vec::new();
    let mut frame = |r: &mut Renderer, input: &FrameInput| {
        r.render(&gpu, &scene, input).unwrap();
        resets.push(counter(r, "taa_reset").expect("post.taa ran") > 0.5);
    };
    frame(&mut r, &still);
    frame(&mut r, &still);
    r.resize(&gpu, (64, 36)).unwrap();
    frame(&mut r, &still);
    frame(&mut r, &still);
    let mut cut = still;
    cut.camera.position += glam::Vec3::new(3.0, 0.0, 0.0);
    cut.prev_camera = cut.camera;
    frame(&mut r, &cut);
    frame(&mut r, &cut);
    common::assert_no_gpu_errors(&gpu);
    assert_eq!(resets, [true, false, true, false, true, false]);
}
