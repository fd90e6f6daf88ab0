//! Image tests: whole frames through the whole renderer (every pass, default settings, auto
//! exposure, bloom, tonemapping) at 320×180, compared with the reference PNGs in
//! `tests/reference/` using NVIDIA FLIP. Thresholds and the update procedure: see
//! `common/mod.rs` (`SEAFROST_UPDATE_REFERENCES=1` rewrites the references; a failure writes
//! `target/test-output/NAME.actual.png` and `NAME.diff.png`).
//!
//! The references are rendered on Vulkan (lavapipe) and must hold on GL (llvmpipe) too.

use crate::common;

use seafrost::render::RenderSettings;
use seafrost::scene::Scene;

fn image_test(name: &str, scene: &Scene, time: f32) {
    image_test_with(name, scene, common::image_settings(), time)
}

fn image_test_with(name: &str, scene: &Scene, settings: RenderSettings, time: f32) {
    let gpu = common::gpu();
    let size = (common::W, common::H);
    let r = common::render_scene(&gpu, scene, settings, time, size);
    let rgb = common::read_output_rgb8(&gpu, &r);
    common::assert_no_gpu_errors(&gpu);
    // Always leave the latest render for a person to look at.
    common::save_rgb8(
        &common::output_dir().join(format!("{name}.latest.png")),
        size.0,
        size.1,
        &rgb,
    );
    common::check_reference(name, size.0, size.1, &rgb);
}

/// Afternoon (16 h): every shading model in sunlight, cascaded sun shadows, sky.
#[test]
fn courtyard_afternoon() {
    image_test("courtyard_t0", &seafrost::testbed::courtyard(9), 0.0);
}

/// Six seconds later: the camera has flown along its path, the spinner has turned and the
/// mover has moved.
#[test]
fn courtyard_six_seconds_later() {
    image_test("courtyard_t6", &seafrost::testbed::courtyard(9), 6.0);
}

/// The same yard at night (21 h): the 9 point lights (3 passes, 4 with cube shadows), the
/// emissive lamps and the night sky carry the image; auto exposure brightens it.
#[test]
fn courtyard_night() {
    let mut scene = seafrost::testbed::courtyard(9);
    scene.sun.time_of_day = 21.0;
    image_test("courtyard_night", &scene, 0.0);
}

/// The embedded default scene, from the start of its camera flight.
#[test]
fn island() {
    let seafrost::scene_file::Loaded { scene, settings } = seafrost::scene_file::island::island();
    assert!(!scene.objects.is_empty(), "the island scene is empty");
    image_test_with("island_t0", &scene, settings, 0.0);
}

/// The thresholds are not vacuous: visible changes of a reference fail them (an 8×8 block of
/// one colour, 0.1 % of the image; 3 % brighter; one stop darker), while rounding noise (±1
/// level on 30 % of the values, as another driver might round) passes.
#[test]
fn flip_thresholds_catch_visible_changes() {
    let fails = |s: &common::FlipStats| {
        s.mean > common::MAX_MEAN_FLIP || s.fraction_over > common::MAX_FRACTION_OVER
    };
    for name in ["courtyard_t0", "courtyard_night"] {
        let path = common::reference_path(name);
        let img = image::open(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .into_rgb8();
        let (w, h) = img.dimensions();
        let reference = img.as_raw().clone();
        let compare = |what: &str, test: &[u8]| {
            let (_, s) = common::flip_compare(w, h, &reference, test);
            eprintln!(
                "{name}, {what}: FLIP mean {:.4}, max {:.3}, {:.2}% over {}",
                s.mean,
                s.max,
                s.fraction_over * 100.0,
                common::PIXEL_ERROR
            );
            s
        };
        let mut block = reference.clone();
        for y in 80..88 {
            for x in 150..158 {
                let o = ((y * w + x) * 3) as usize;
                block[o..o + 3].copy_from_slice(&[200, 40, 200]);
            }
        }
        assert!(
            fails(&compare("8x8 block", &block)),
            "{name}: an 8x8 magenta block passes"
        );
        let scaled = |k: f32| -> Vec<u8> {
            use seafrost::post::tonemap::{srgb_decode, srgb_encode};
            reference
                .iter()
                .map(|&v| {
                    (srgb_encode(srgb_decode(v as f32 / 255.0) * k) * 255.0)
                        .round()
                        .min(255.0) as u8
                })
                .collect()
        };
        assert!(
            fails(&compare("3% brighter", &scaled(1.03))),
            "{name}: 3 % brighter passes"
        );
        assert!(
            fails(&compare("one stop darker", &scaled(0.5))),
            "{name}: one stop darker passes"
        );
        let mut noisy = reference.clone();
        let mut seed = 12345u32;
        for v in noisy.iter_mut() {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            if (seed >> 24) % 10 < 3 {
                *v = if (seed >> 20) & 1 == 0 {
                    v.saturating_add(1)
                } else {
                    v.saturating_sub(1)
                };
            }
        }
        assert!(
            !fails(&compare("±1 noise on 30%", &noisy)),
            "{name}: rounding noise fails"
        );
    }
}
