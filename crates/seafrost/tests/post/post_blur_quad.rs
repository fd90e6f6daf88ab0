//! Motion blur ground truth on a synthetic scene: a 2 m white emissive square over a black
//! sky (`testbed::moving_quad`, `testbed::still_quad`).
//!
//! The CPU reference is the square's motion-blurred coverage: for every pixel, the fraction of
//! 512 instants spread over the centred shutter interval at which the ray through the pixel
//! centre hits the square (the square's and the camera's poses evaluated at each instant).
//! With emissive 1 over black, the HDR value of a pixel is exactly that coverage.
//!
//! * `object_blur_matches_the_blurred_coverage`: the square slides at 90 m/s (≈ 23 px of blur
//!   at 320×180, 30 fps, shutter ½); object blur (8 taps, refined to 64) is compared with the
//!   coverage, and so is `--motion-reference` (64 sub-frames) and the unblurred frame.
//! * `camera_blur_matches_the_blurred_coverage`: the square stands still and the camera turns
//!   fast. (A *translating* camera is not tested here: camera blur, like the seed's, gathers
//!   along each pixel's own velocity, so the far background beside a near object does not
//!   receive the object's smear. See docs/POST.md.)
//!
//! Each test reports the mean absolute error over the pixels that the square touches at some
//! instant, and asserts that the blur is within a stated bound and far better than no blur.

use crate::common;

use glam::Vec3;
use seafrost::post::motion_blur::reference;
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::scene::{CameraPose, Scene};
use seafrost::testbed;

const DT: f32 = 1.0 / 30.0;
const SHUTTER: f32 = 0.5;

fn settings() -> RenderSettings {
    let mut s = RenderSettings::default();
    s.camera_blur.shutter = SHUTTER;
    s.camera_blur.max_length = 0.5;
    s.object_blur.max_length = 0.5;
    s.sun_shafts.enabled = false;
    s.bloom.enabled = false;
    s
}

/// Coverage of the (axis-aligned, z = const) square: fraction of `k` instants over the centred
/// shutter at which the pixel ray hits it.
fn coverage(scene: &Scene, time: f32, camera_at: &dyn Fn(f32) -> CameraPose, k: u32) -> Vec<f32> {
    let size = (common::W, common::H);
    let mut cov = vec![0.0f32; (size.0 * size.1) as usize];
    for t in reference::subframe_times(time, DT, SHUTTER, k) {
        let m = scene.object_transform(0, t);
        let centre = m.transform_point3(Vec3::ZERO);
        let inv = common::view_proj(scene, &camera_at(t), size).inverse();
        for y in 0..size.1 {
            for x in 0..size.0 {
                let (o, d) = common::pixel_ray(inv, x, y, size);
                let tz = (centre.z - o.z) / d.z;
                let p = o + d * tz;
                if tz > 0.0 && (p.x - centre.x).abs() <= 1.0 && (p.y - centre.y).abs() <= 1.0 {
                    cov[(y * size.0 + x) as usize] += 1.0 / k as f32;
                }
            }
        }
    }
    cov
}

struct Errors {
    mean_abs: f32,
    pixels: usize,
}

/// The square's and the sky's HDR red levels in the sharp frame (the square is 1 dimmed by
/// 1.5 % of fog at 10 m; the sky is not quite 0): the centre pixel and a corner.
fn levels(sharp: &[[f32; 4]]) -> (f32, f32) {
    let centre = (common::H / 2 * common::W + common::W / 2) as usize;
    (sharp[centre][0], sharp[0][0])
}

/// Mean |red − expected| over pixels the square touches at some instant (or the image shows),
/// where expected = sky + coverage · (square − sky).
fn errors(hdr: &[[f32; 4]], cov: &[f32], (q, bg): (f32, f32)) -> Errors {
    let mut sum = 0.0;
    let mut n = 0;
    for (p, c) in hdr.iter().zip(cov) {
        if *c > 0.0 || p[0] > bg + 0.01 {
            sum += (p[0] - (bg + c * (q - bg))).abs();
            n += 1;
        }
    }
    Errors {
        mean_abs: sum / n.max(1) as f32,
        pixels: n,
    }
}

/// Write the red channels of `images` side by side as a grey PNG in target/test-output.
fn dump(name: &str, images: &[&[f32]]) {
    let (w, h) = (common::W as usize, common::H as usize);
    let n = images.len();
    let mut rgb = vec![0u8; w * n * h * 3];
    for (k, img) in images.iter().enumerate() {
        for y in 0..h {
            for x in 0..w {
                let v = (img[y * w + x].clamp(0.0, 1.0) * 255.0).round() as u8;
                let o = (y * w * n + k * w + x) * 3;
                rgb[o..o + 3].copy_from_slice(&[v, v, v]);
            }
        }
    }
    common::save_rgb8(
        &common::output_dir().join(format!("{name}.png")),
        (w * n) as u32,
        h as u32,
        &rgb,
    );
}

fn red(img: &[[f32; 4]]) -> Vec<f32> {
    img.iter().map(|p| p[0]).collect()
}

fn render(
    gpu: &seafrost::gpu::Gpu,
    scene: &Scene,
    s: RenderSettings,
    input: &FrameInput,
) -> (Vec<[f32; 4]>, Renderer) {
    let mut r = Renderer::new(gpu, scene, (common::W, common::H), s).expect("Renderer::new");
    r.render(gpu, scene, input).expect("render");
    common::assert_no_gpu_errors(gpu);
    (common::read_hdr(gpu, &r), r)
}

fn passes_ran(r: &Renderer, name: &str) -> bool {
    r.stats.passes.iter().any(|p| p.name == name && p.ran)
}

#[test]
fn object_blur_matches_the_blurred_coverage() {
    let gpu = common::gpu();
    let scene = testbed::moving_quad(90.0);
    let time = 2.0;
    let fixed = scene.camera_at(time);
    let input = FrameInput {
        time,
        dt: DT,
        camera: fixed,
        prev_camera: fixed,
        frame_index: 0,
    };
    let cov = coverage(&scene, time, &|_| fixed, 512);

    let (blurred, r) = render(&gpu, &scene, settings(), &input);
    assert!(
        passes_ran(&r, "post.object_blur.gather"),
        "object blur did not run"
    );
    assert!(
        !passes_ran(&r, "post.camera_blur"),
        "camera blur ran with a still camera"
    );
    let mut off = settings();
    off.object_blur.enabled = false;
    let (sharp, _) = render(&gpu, &scene, off, &input);
    let mut rr = Renderer::new(&gpu, &scene, (common::W, common::H), settings()).unwrap();
    rr.render_motion_reference(
        &gpu,
        &scene,
        &reference::subframes(&input, 64, SHUTTER, |_| fixed),
    )
    .unwrap();
    common::assert_no_gpu_errors(&gpu);
    let refimg = common::read_hdr(&gpu, &rr);

    dump(
        "post_blur_quad.object",
        &[&cov, &red(&blurred), &red(&refimg), &red(&sharp)],
    );
    if std::env::var("SEAFROST_DEBUG_ROWS").is_ok() {
        let y = common::H as usize / 2;
        for x in 120..200 {
            let i = y * common::W as usize + x;
            eprintln!(
                "x={x} cov={:.3} blur={:.3} ref={:.3}",
                cov[i], blurred[i][0], refimg[i][0]
            );
        }
    }
    let lv = levels(&sharp);
    let (eb, es, er) = (
        errors(&blurred, &cov, lv),
        errors(&sharp, &cov, lv),
        errors(&refimg, &cov, lv),
    );
    eprintln!(
        "moving quad vs CPU coverage ({} px): object blur {:.4}, no blur {:.4}, --motion-reference 64: {:.4}",
        eb.pixels, eb.mean_abs, es.mean_abs, er.mean_abs
    );
    assert!(
        er.mean_abs < 0.02,
        "the reference itself is off: {}",
        er.mean_abs
    );
    assert!(eb.mean_abs < 0.05, "object blur error {}", eb.mean_abs);
    assert!(
        eb.mean_abs < 0.3 * es.mean_abs,
        "object blur {} vs no blur {}",
        eb.mean_abs,
        es.mean_abs
    );
    // Energy: the blurred square keeps its total brightness.
    let total = |img: &[[f32; 4]]| img.iter().map(|p| p[0] - lv.1).sum::<f32>();
    let (tb, tc) = (total(&blurred), cov.iter().sum::<f32>() * (lv.0 - lv.1));
    assert!((tb - tc).abs() < 0.03 * tc, "energy {tb} vs {tc}");
}

#[test]
fn camera_blur_matches_the_blurred_coverage() {
    let gpu = common::gpu();
    let scene = testbed::still_quad();
    let time = 2.0;
    // A fast turn: yaw at 6 rad/s about the camera (≈ 16 px of blur at the centre). The sky
    // and the square get the same rotational velocity, which camera blur gets exactly.
    let cam = |t: f32| {
        let a = (t - time) * 6.0;
        let p = Vec3::new(0.0, 0.0, 10.0);
        testbed::look(p, p + Vec3::new(a.sin(), 0.0, -a.cos()))
    };
    let input = FrameInput {
        time,
        dt: DT,
        camera: cam(time),
        prev_camera: cam(time - DT),
        frame_index: 0,
    };
    let cov = coverage(&scene, time, &cam, 512);
    let (blurred, r) = render(&gpu, &scene, settings(), &input);
    assert!(
        passes_ran(&r, "post.camera_blur"),
        "camera blur did not run"
    );
    let mut off = settings();
    off.camera_blur.enabled = false;
    let (sharp, _) = render(&gpu, &scene, off, &input);
    dump(
        "post_blur_quad.camera",
        &[&cov, &red(&blurred), &red(&sharp)],
    );
    let lv = levels(&sharp);
    let (eb, es) = (errors(&blurred, &cov, lv), errors(&sharp, &cov, lv));
    eprintln!(
        "turning camera vs CPU coverage ({} px): camera blur {:.4}, no blur {:.4}",
        eb.pixels, eb.mean_abs, es.mean_abs
    );
    assert!(eb.mean_abs < 0.05, "camera blur error {}", eb.mean_abs);
    assert!(
        eb.mean_abs < 0.3 * es.mean_abs,
        "camera blur {} vs no blur {}",
        eb.mean_abs,
        es.mean_abs
    );
}
