//! The frost layer in the renderer, on the frozen props (`frozen::scenes::props`): a GGX box,
//! a Blinn-Phong sphere, a metallic sphere, a stone post, a foliage leaf, a spinning box with
//! object-space snow, half-frozen ground, the sun and a shadow-casting point light.
//!
//! * `zero_amount_is_bit_identical_to_unfrozen`: amount 0 (a freeze scheduled for later) and
//!   frost disabled in the settings both give exactly the unfrozen HDR target and output, at
//!   noon and at night; amount 1 changes them.
//! * `frozen_props_images`: FLIP against `tests/reference/frozen_{noon,sunset,night,half}.png`
//!   (thresholds of the shared harness, `tests/common/mod.rs`).
//! * `every_shading_model_freezes_and_stays_finite`: each model's object changes when frozen,
//!   the HDR target stays finite, and frost reflects light rather than emitting it: the
//!   frozen/unfrozen brightness ratio at night is close to the one at noon.
//! * `glitter_is_stable_under_subpixel_camera_motion`: sparkles are pixels that the glitter
//!   brightens to more than 3× the surface's median; after a quarter-pixel camera move at most
//!   5 % of them appear or vanish (no sparkle within a pixel in the other image) and at most
//!   35 % differ at all (edges of sparkles moving by a fraction of a pixel), while an 8-pixel
//!   move changes most of them (so the measure can see a change).
//! * `freeze_spreads_through_the_noise`: the looping box at amounts 0.25/0.5/0.75 covers a
//!   growing share of its pixels, and at 0.5 the pixels are mostly either clear or fully frozen
//!   (a front through the noise), not all half-way (a fade).

use crate::common;

use crate::common::{H, W};
use glam::Vec3;
use seafrost::frozen::{FreezeMode, FreezeSchedule, scenes};
use seafrost::gpu::{Gpu, readback};
use seafrost::render::{RenderSettings, Renderer};
use seafrost::scene::{CameraPose, Scene};

const NOON: f32 = 12.5;
const SUNSET: f32 = 17.6;
const NIGHT: f32 = 23.0;

fn hdr_bits(gpu: &Gpu, r: &Renderer) -> Vec<u8> {
    readback::read_texture(gpu, r.hdr(), 0).expect("read HDR")
}

fn lum(c: [f32; 4]) -> f32 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

fn ids(gpu: &Gpu, r: &Renderer) -> Vec<u32> {
    readback::read_r32(gpu, &r.targets().id).expect("read ids")
}

fn object_id(scene: &Scene, name: &str) -> u32 {
    scene
        .objects
        .iter()
        .position(|o| o.name == name)
        .unwrap_or_else(|| panic!("no object {name}")) as u32
        + 1
}

#[test]
fn zero_amount_is_bit_identical_to_unfrozen() {
    let gpu = common::gpu();
    for hour in [NOON, NIGHT] {
        let plain = scenes::props(hour, 0.0);
        let r = common::render_scene(&gpu, &plain, common::image_settings(), 0.0, (W, H));
        let (hdr0, out0) = (hdr_bits(&gpu, &r), common::read_output_rgb8(&gpu, &r));

        // Fully frozen objects whose freeze starts later: amount 0 now.
        let mut later = scenes::props(hour, 1.0);
        for o in &mut later.objects {
            o.frost.schedule = Some(FreezeSchedule {
                mode: FreezeMode::Freeze,
                start: 1000.0,
                duration: 5.0,
                hold: 0.0,
            });
        }
        let r = common::render_scene(&gpu, &later, common::image_settings(), 0.0, (W, H));
        assert!(
            hdr_bits(&gpu, &r) == hdr0,
            "amount 0 (scheduled) changed the HDR image at {hour} h"
        );
        assert!(
            common::read_output_rgb8(&gpu, &r) == out0,
            "amount 0 (scheduled) changed the output at {hour} h"
        );

        // Frozen, with frost disabled in the settings.
        let frozen = scenes::props(hour, 1.0);
        let mut off = common::image_settings();
        off.frost.enabled = false;
        let r = common::render_scene(&gpu, &frozen, off, 0.0, (W, H));
        assert!(
            hdr_bits(&gpu, &r) == hdr0,
            "frost disabled changed the HDR image at {hour} h"
        );
        assert!(
            common::read_output_rgb8(&gpu, &r) == out0,
            "frost disabled changed the output at {hour} h"
        );

        // And frozen for real differs.
        let r = common::render_scene(&gpu, &frozen, common::image_settings(), 0.0, (W, H));
        let out1 = common::read_output_rgb8(&gpu, &r);
        let changed = out0
            .chunks(3)
            .zip(out1.chunks(3))
            .filter(|(a, b)| a != b)
            .count();
        eprintln!("{hour} h: frozen changes {changed} of {} pixels", W * H);
        assert!(
            changed > (W * H / 5) as usize,
            "frost changed only {changed} pixels"
        );
    }
}

#[test]
fn frozen_props_images() {
    let gpu = common::gpu();
    for (name, hour) in [
        ("frozen_noon", NOON),
        ("frozen_sunset", SUNSET),
        ("frozen_night", NIGHT),
    ] {
        let scene = scenes::props(hour, 1.0);
        let r = common::render_scene(&gpu, &scene, common::image_settings(), 0.0, (W, H));
        common::check_reference(name, W, H, &common::read_output_rgb8(&gpu, &r));
    }
    // The looping freeze half-way (t = 1 s of a 2 s freeze).
    let scene = scenes::freeze_loop();
    let r = common::render_scene(&gpu, &scene, common::image_settings(), 1.0, (W, H));
    common::check_reference("frozen_half", W, H, &common::read_output_rgb8(&gpu, &r));
}

#[test]
fn every_shading_model_freezes_and_stays_finite() {
    let gpu = common::gpu();
    let mut ratios = Vec::new();
    for hour in [NOON, SUNSET, NIGHT] {
        let plain = scenes::props(hour, 0.0);
        let frozen = scenes::props(hour, 1.0);
        let r0 = common::render_scene(&gpu, &plain, common::image_settings(), 0.0, (W, H));
        let h0 = common::read_hdr(&gpu, &r0);
        let id = ids(&gpu, &r0);
        let r1 = common::render_scene(&gpu, &frozen, common::image_settings(), 0.0, (W, H));
        let h1 = common::read_hdr(&gpu, &r1);
        assert!(
            h1.iter()
                .all(|c| c.iter().all(|v| v.is_finite() && *v >= 0.0)),
            "non-finite or negative HDR at {hour} h"
        );
        assert_eq!(id, ids(&gpu, &r1), "frost moved geometry");
        for (name, model) in [
            ("box", "GGX"),
            ("blinn_ball", "Blinn-Phong"),
            ("gold_ball", "metallic GGX"),
            ("leaf", "foliage"),
        ] {
            let oid = object_id(&frozen, name);
            let px: Vec<usize> = (0..id.len()).filter(|&i| id[i] == oid).collect();
            assert!(px.len() > 100, "{name} covers only {} pixels", px.len());
            let diff: f32 = px
                .iter()
                .map(|&i| (lum(h1[i]) - lum(h0[i])).abs() / (lum(h0[i]) + 1e-3))
                .sum::<f32>()
                / px.len() as f32;
            eprintln!(
                "{hour} h {model:>12}: mean relative change {diff:.3} over {} pixels",
                px.len()
            );
            assert!(
                diff > 0.1,
                "{model} ({name}) barely changes when frozen at {hour} h: {diff}"
            );
        }
        // Brightness of the props (not the sky, not the lamp) frozen vs plain.
        let lamp = object_id(&frozen, "lamp");
        let sel: Vec<usize> = (0..id.len())
            .filter(|&i| id[i] != 0 && id[i] != lamp)
            .collect();
        let m0: f32 = sel.iter().map(|&i| lum(h0[i])).sum::<f32>() / sel.len() as f32;
        let m1: f32 = sel.iter().map(|&i| lum(h1[i])).sum::<f32>() / sel.len() as f32;
        eprintln!(
            "{hour} h: mean luminance plain {m0:.4}, frozen {m1:.4}, ratio {:.2}",
            m1 / m0
        );
        ratios.push(m1 / m0);
    }
    // Frost is a surface: it brightens by its albedo under any light, never by itself.
    for r in &ratios[1..] {
        let k = r / ratios[0];
        assert!(
            (0.5..2.0).contains(&k),
            "frozen/plain brightness ratios {ratios:?} differ too much across the day"
        );
    }
}

/// Sparkle pixels: where the glitter adds more than `k` times the frozen surface's own median
/// luminance.
fn sparkles(on: &[[f32; 4]], off: &[[f32; 4]], ids: &[u32]) -> Vec<bool> {
    let mut l: Vec<f32> = off
        .iter()
        .zip(ids)
        .filter(|(_, i)| **i != 0)
        .map(|(c, _)| lum(*c))
        .collect();
    l.sort_by(|a, b| a.total_cmp(b));
    let median = l[l.len() / 2];
    on.iter()
        .zip(off)
        .map(|(a, b)| lum(*a) - lum(*b) > 3.0 * median)
        .collect()
}

#[test]
fn glitter_is_stable_under_subpixel_camera_motion() {
    let gpu = common::gpu();
    let scene = scenes::props(NOON, 1.0);
    let base = scene.camera_at(0.0);
    let fwd = (base.target - base.position).normalize();
    let right = fwd.cross(Vec3::Y).normalize();
    let up = right.cross(fwd);
    let dist = (base.target - base.position).length();
    let pixel = 2.0 * dist * (scene.camera.fov_y_deg.to_radians() * 0.5).tan() / H as f32;
    let render = |pose: CameraPose, glitter: bool| {
        let mut s: RenderSettings = common::image_settings();
        if !glitter {
            s.frost.glitter_strength = 0.0;
        }
        let r = common::render_with_camera(&gpu, &scene, s, 0.0, (W, H), pose);
        (common::read_hdr(&gpu, &r), ids(&gpu, &r))
    };
    let mask = |pose: CameraPose| {
        let (on, id) = render(pose, true);
        let (off, _) = render(pose, false);
        sparkles(&on, &off, &id)
    };
    let shift = |px: f32| {
        let d = (right * 0.8 + up * 0.6) * px * pixel;
        CameraPose {
            position: base.position + d,
            target: base.target + d,
            roll: 0.0,
        }
    };
    let m0 = mask(base);
    let count = m0.iter().filter(|&&b| b).count();
    // Strict: pixels that are sparkle in one image and not in the other, over the union.
    let strict = |m: &[bool]| {
        let x = m0.iter().zip(m).filter(|(a, b)| a != b).count();
        let u = m0.iter().zip(m).filter(|(a, b)| **a || **b).count();
        x as f32 / u.max(1) as f32
    };
    // Shimmer: sparkle pixels with no sparkle within one pixel in the other image (sparkles that
    // appear or vanish, rather than edges that move by a fraction of a pixel).
    let near = |m: &[bool], x: usize, y: usize| {
        (y.saturating_sub(1)..(y + 2).min(H as usize)).any(|yy| {
            (x.saturating_sub(1)..(x + 2).min(W as usize)).any(|xx| m[yy * W as usize + xx])
        })
    };
    let shimmer = |m: &[bool]| {
        let mut lost = 0;
        let mut total = 0;
        for y in 0..H as usize {
            for x in 0..W as usize {
                let i = y * W as usize + x;
                if m0[i] {
                    total += 1;
                    lost += !near(m, x, y) as usize;
                }
                if m[i] {
                    total += 1;
                    lost += !near(&m0, x, y) as usize;
                }
            }
        }
        lost as f32 / total.max(1) as f32
    };
    let m_small = mask(shift(0.25));
    let m_large = mask(shift(8.0));
    let (s_small, s_large) = (strict(&m_small), strict(&m_large));
    let (h_small, h_large) = (shimmer(&m_small), shimmer(&m_large));
    eprintln!(
        "{count} sparkle pixels; a 0.25 px move changes {:.1} % of them ({:.1} % appear or vanish), an 8 px move {:.1} % ({:.1} %)",
        s_small * 100.0,
        h_small * 100.0,
        s_large * 100.0,
        h_large * 100.0
    );
    assert!(count >= 50, "only {count} sparkle pixels: nothing to test");
    assert!(
        h_small <= 0.05,
        "a quarter-pixel camera move makes {:.1} % of the sparkle pixels appear or vanish",
        h_small * 100.0
    );
    assert!(
        s_small <= 0.35,
        "a quarter-pixel camera move changes {:.1} % of the sparkle pixels",
        s_small * 100.0
    );
    assert!(
        s_large >= 0.6 && h_large >= 0.3,
        "an 8-pixel move changes only {:.1} % ({:.1} %) of the sparkles: the measure is blind",
        s_large * 100.0,
        h_large * 100.0
    );
}

#[test]
fn freeze_spreads_through_the_noise() {
    let gpu = common::gpu();
    let scene = scenes::freeze_loop();
    let oid = object_id(&scene, "box");
    // The loop: freeze over [0, 2] s, hold frozen [2, 3].
    let frame = |t: f32| {
        let r = common::render_scene(&gpu, &scene, common::image_settings(), t, (W, H));
        (common::read_hdr(&gpu, &r), ids(&gpu, &r))
    };
    let (clear, id) = frame(0.0);
    let (full, _) = frame(2.5);
    let px: Vec<usize> = (0..id.len())
        .filter(|&i| {
            id[i] == oid && (lum(full[i]) - lum(clear[i])).abs() > 0.1 * lum(clear[i]) + 1e-3
        })
        .collect();
    assert!(
        px.len() > 300,
        "the box shows only {} changing pixels",
        px.len()
    );
    let mut shares = Vec::new();
    for t in [0.5, 1.0, 1.5] {
        let (img, _) = frame(t);
        let f: Vec<f32> = px
            .iter()
            .map(|&i| {
                ((lum(img[i]) - lum(clear[i])) / (lum(full[i]) - lum(clear[i]))).clamp(-0.5, 1.5)
            })
            .collect();
        let frozen = f.iter().filter(|&&v| v > 0.5).count() as f32 / f.len() as f32;
        let near_clear = f.iter().filter(|&&v| v.abs() < 0.15).count() as f32 / f.len() as f32;
        let near_full =
            f.iter().filter(|&&v| (v - 1.0).abs() < 0.15).count() as f32 / f.len() as f32;
        eprintln!(
            "t {t}: frozen share {frozen:.2}, near clear {near_clear:.2}, near full {near_full:.2}"
        );
        if t == 1.0 {
            assert!(
                near_clear > 0.15 && near_full > 0.15,
                "half-way the box is a fade, not a front: {near_clear:.2} clear, {near_full:.2} frozen"
            );
        }
        shares.push(frozen);
    }
    assert!(
        shares[0] < shares[1] && shares[1] < shares[2],
        "frozen share does not grow: {shares:?}"
    );
    assert!(shares[0] < 0.5 && shares[2] > 0.5, "{shares:?}");
}
