//! Colour grading in the renderer (`post.grade` after `post.tonemap`).
//!
//! * `identity_or_missing_look_skips_the_pass`: no looks, an identity look, or grading off:
//!   `post.grade` does not run and the output is bit-identical to the ungraded one.
//! * `renderer_grade_matches_the_cpu_reference`: the graded output equals the CPU reference
//!   (`post::grade::cpu::grade_image`) applied to the renderer's tonemapped image
//!   (`Targets::ldr`), within 1/255 per channel plus the output's rounding.
//! * `looks_follow_the_hour`: with looks keyed by hour, a frame at any time of day equals the
//!   frame graded with the schedule sampled at that hour.

use crate::common;

use seafrost::gpu::readback;
use seafrost::post::grade::{Adjust, Look, LookSchedule, PhotoFilter, cpu};
use seafrost::render::Renderer;

fn ran(r: &Renderer, pass: &str) -> bool {
    r.stats.passes.iter().any(|p| p.name == pass && p.ran)
}

fn look(brightness: f32, contrast: f32, saturation: f32, filter: f32) -> Look {
    Look {
        adjust: Adjust {
            brightness,
            contrast,
            saturation,
        },
        photo_filter: PhotoFilter {
            color: [1.0, 0.55, 0.2],
            density: filter,
        },
        ..Default::default()
    }
}

#[test]
fn identity_or_missing_look_skips_the_pass() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::courtyard(2);
    let settings = common::image_settings();
    let plain = common::render_scene(&gpu, &scene, settings.clone(), 1.0, (common::W, common::H));
    assert!(!ran(&plain, "post.grade"));
    let want = common::read_output_rgb8(&gpu, &plain);

    let mut identity = settings.clone();
    identity.grade.looks = Some(LookSchedule::constant(Look::default()));
    let r = common::render_scene(&gpu, &scene, identity, 1.0, (common::W, common::H));
    assert!(!ran(&r, "post.grade"), "an identity look ran the pass");
    assert!(
        common::read_output_rgb8(&gpu, &r) == want,
        "an identity look changed the output"
    );

    let mut off = settings.clone();
    off.grade.looks = Some(LookSchedule::constant(look(1.0, 1.4, 0.7, 0.3)));
    off.grade.enabled = false;
    let r = common::render_scene(&gpu, &scene, off, 1.0, (common::W, common::H));
    assert!(!ran(&r, "post.grade"), "grading switched off still ran");
    assert!(
        common::read_output_rgb8(&gpu, &r) == want,
        "grading switched off changed the output"
    );
}

#[test]
fn renderer_grade_matches_the_cpu_reference() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::courtyard(2);
    let lk = look(1.1, 1.4, 0.7, 0.3);
    let mut settings = common::image_settings();
    settings.grade.looks = Some(LookSchedule::constant(lk.clone()));
    let r = common::render_scene(&gpu, &scene, settings, 1.0, (common::W, common::H));
    assert!(ran(&r, "post.grade"));
    let ldr = readback::read_rgba_f32(&gpu, &r.targets().ldr).expect("read ldr");
    let input = cpu::Image::new(common::W, common::H, ldr);
    let want = cpu::grade_image(&input, &lk, 0).to_rgba8();
    let got = readback::read_rgba8(&gpu, r.output()).expect("read output");
    let mut worst = 0i32;
    let mut changed = 0;
    for (i, (g, w)) in got.chunks(4).zip(want.chunks(4)).enumerate() {
        for c in 0..3 {
            worst = worst.max((g[c] as i32 - w[c] as i32).abs());
        }
        let before = input.pixels[i];
        if (0..3).any(|c| (cpu::to_u8(before[c]) as i32 - g[c] as i32).abs() > 3) {
            changed += 1;
        }
    }
    eprintln!(
        "graded output vs CPU reference: max {worst}/255; {changed} pixels changed by the look"
    );
    assert!(
        worst <= 1,
        "renderer grade differs from the CPU reference by {worst}/255"
    );
    assert!(
        changed > (common::W * common::H / 2) as usize,
        "the look changed only {changed} pixels"
    );
    common::assert_no_gpu_errors(&gpu);
}

#[test]
fn looks_follow_the_hour() {
    let gpu = common::gpu();
    let mut scene = seafrost::testbed::courtyard(2);
    let schedule = LookSchedule::new(vec![
        (6.0, look(1.2, 1.2, 1.1, 0.0)),
        (18.0, look(0.8, 1.0, 0.5, 0.5)),
    ])
    .expect("schedule");
    let mut by_hour = common::image_settings();
    by_hour.grade.looks = Some(schedule.clone());
    scene.sun.hours_per_second = 1.0;
    for t in [0.0f32, 3.5, 9.0] {
        let hour = scene.sun.hour_at(t);
        let r = common::render_scene(&gpu, &scene, by_hour.clone(), t, (common::W, common::H));
        let a = common::read_output_rgb8(&gpu, &r);
        let mut fixed = common::image_settings();
        fixed.grade.looks = Some(LookSchedule::constant(schedule.sample(hour)));
        let r = common::render_scene(&gpu, &scene, fixed, t, (common::W, common::H));
        assert!(
            common::read_output_rgb8(&gpu, &r) == a,
            "frame at {hour} h is not graded with the look of that hour"
        );
    }
    // And the hours differ: the sampled looks are not all alike.
    assert_ne!(schedule.sample(9.0), schedule.sample(20.0));
}
