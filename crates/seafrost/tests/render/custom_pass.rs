//! Passes from outside the crate (`Renderer::insert_pass`), through the example
//! `examples/custom_pass.rs`: a vignette after `post.tonemap` (on the display image) and
//! after `post.sun_shafts` (on the HDR colour, through the schedule's ping-pong pair), each
//! compared with the example's CPU twin applied to the same frame rendered without it.

#[path = "../../examples/custom_pass.rs"]
#[allow(dead_code)]
mod example;

use crate::common::{self, H, W};
use example::Vignette;
use seafrost::frame::names;
use seafrost::gpu::{Gpu, readback};
use seafrost::render::{FrameInput, RenderError, Renderer};
use seafrost::scene::Scene;

fn render(gpu: &Gpu, scene: &Scene, pass: Option<(&str, Vignette)>) -> Renderer {
    let settings = common::image_settings();
    let mut r = Renderer::new(gpu, scene, (W, H), settings).expect("renderer");
    if let Some((after, p)) = pass {
        r.insert_pass(after, Box::new(p))
            .expect("a node of the schedule");
    }
    let input = FrameInput::from_scene(scene, 2.0, 0, 30.0, false);
    r.render(gpu, scene, &input).expect("render");
    common::assert_no_gpu_errors(gpu);
    r
}

/// After `post.tonemap` on a scene without a grade: the output is the CPU twin's vignette of
/// the output without the pass, within 1 8-bit level (the pass quantises once, the twin twice).
#[test]
fn vignette_after_tonemap_matches_its_cpu_twin() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::courtyard(4);
    assert!(
        common::image_settings().grade.looks.is_none(),
        "the courtyard is rendered without a grade: tonemap writes the output"
    );
    let plain = render(&gpu, &scene, None);
    let v = Vignette::new(0.6, 0.35, 1.0);
    let twin = Vignette::new(0.6, 0.35, 1.0);
    let with = render(&gpu, &scene, Some((names::TONEMAP, v)));
    let a = readback::read_rgba8(&gpu, plain.output()).unwrap();
    let b = readback::read_rgba8(&gpu, with.output()).unwrap();
    let mut worst = 0i32;
    let (mut corner_a, mut corner_b) = (0u64, 0u64);
    for y in 0..H {
        for x in 0..W {
            let k = twin.factor(x, y, (W, H));
            let i = ((y * W + x) * 4) as usize;
            for c in 0..3 {
                let want = (a[i + c] as f32 * k).round() as i32;
                worst = worst.max((want - b[i + c] as i32).abs());
            }
            if x < 16 && y < 16 {
                corner_a += a[i] as u64 + a[i + 1] as u64 + a[i + 2] as u64;
                corner_b += b[i] as u64 + b[i + 1] as u64 + b[i + 2] as u64;
            }
        }
    }
    assert!(
        worst <= 1,
        "largest difference from the CPU twin: {worst} levels"
    );
    // Not vacuous: the corner is visibly darker (factor ≈ 0.44 there).
    assert!(
        corner_a > 0 && (corner_b as f64) < 0.6 * corner_a as f64,
        "{corner_a} → {corner_b}"
    );
    let st = with
        .stats
        .passes
        .iter()
        .find(|p| p.name == "example.vignette");
    assert!(
        st.is_some_and(|p| p.ran),
        "the pass is in the frame's statistics"
    );
}

/// After `post.sun_shafts`: the pass reads the HDR colour and writes the pair's other
/// texture, which the rest of the frame (and `Renderer::hdr`) then uses.
#[test]
fn vignette_on_the_hdr_pair() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::courtyard(4);
    let plain = render(&gpu, &scene, None);
    let twin = Vignette::new(0.5, 0.2, 0.9);
    let with = render(
        &gpu,
        &scene,
        Some((names::SUN_SHAFTS, Vignette::new(0.5, 0.2, 0.9))),
    );
    let a = common::read_hdr(&gpu, &plain);
    let b = common::read_hdr(&gpu, &with);
    let mut worst = 0f32;
    for y in 0..H {
        for x in 0..W {
            let k = twin.factor(x, y, (W, H));
            let i = (y * W + x) as usize;
            for c in 0..3 {
                let want = a[i][c] * k;
                // FP16 storage: relative precision 2^-11.
                let tol = want.abs() * 2e-3 + 1e-4;
                worst = worst.max((want - b[i][c]).abs() / tol);
            }
        }
    }
    assert!(
        worst <= 1.0,
        "HDR differs from the CPU twin by {worst}× the FP16 tolerance"
    );
    assert_ne!(
        readback::read_rgba8(&gpu, plain.output()).unwrap(),
        readback::read_rgba8(&gpu, with.output()).unwrap(),
        "tonemapping reads the vignetted HDR image"
    );
}

/// A pass that records nothing leaves the frame bit-exact and is listed as skipped.
#[test]
fn a_skipped_pass_changes_nothing() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::courtyard(4);
    let plain = render(&gpu, &scene, None);
    let off = render(
        &gpu,
        &scene,
        Some((names::TONEMAP, Vignette::new(0.0, 0.3, 1.0))),
    );
    assert_eq!(
        readback::read_rgba8(&gpu, plain.output()).unwrap(),
        readback::read_rgba8(&gpu, off.output()).unwrap()
    );
    assert!(off.stats.skipped.iter().any(|n| n == "example.vignette"));
}

/// Inserting after a name the schedule does not have is an error that names it.
#[test]
fn unknown_insertion_point_is_an_error() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::courtyard(1);
    let mut r = Renderer::new(&gpu, &scene, (64, 36), common::image_settings()).unwrap();
    let e = r
        .insert_pass("post.nothing", Box::new(Vignette::new(0.5, 0.3, 1.0)))
        .unwrap_err();
    assert!(
        matches!(e, RenderError::UnknownPass(ref n) if n == "post.nothing"),
        "{e}"
    );
    assert!(e.to_string().contains("post.nothing"));
}
