//! Water: caustics only where water is above, floating objects ride the simulated surface,
//! bad settings are errors.

use crate::common;

use glam::Vec3;
use seafrost::render::{RenderError, RenderSettings, Renderer};
use seafrost::scene::*;

const SIZE: (u32, u32) = (320, 180);

/// Deterministic settings: no bloom, fixed exposure, no screen-space post effects that
/// spread light across pixels.
fn plain(mut s: RenderSettings) -> RenderSettings {
    s.bloom.enabled = false;
    s.exposure.auto = false;
    s.sun_shafts.enabled = false;
    s.camera_blur.enabled = false;
    s.object_blur.enabled = false;
    s
}

fn render_hdr(scene: &Scene, settings: RenderSettings) -> Vec<[f32; 4]> {
    let gpu = common::gpu();
    let r = common::render_scene(&gpu, scene, settings, 1.0, SIZE);
    let px = common::read_hdr(&gpu, &r);
    common::assert_no_gpu_errors(&gpu);
    px
}

#[test]
fn caustics_only_where_water_is_above() {
    let mut on = plain(RenderSettings::default());
    on.water.wet_darkening = 0.0;
    on.water.caustics = true;
    let mut off = on.clone();
    off.water.caustics = false;
    // With the sea far below everything, no geometry has water above it: caustics change
    // nothing at all.
    let mut dry = seafrost::testbed::harbour();
    dry.sea.level = -50.0;
    let a = render_hdr(&dry, on.clone());
    let b = render_hdr(&dry, off.clone());
    let diff = a
        .iter()
        .zip(&b)
        .filter(|(p, q)| (0..3).any(|c| (p[c] - q[c]).abs() > 1e-6))
        .count();
    assert_eq!(
        diff, 0,
        "{diff} pixels changed by caustics with no water above any geometry"
    );
    // With the harbour's water, the seabed seen through the water does get caustics.
    let wet = seafrost::testbed::harbour();
    let a = render_hdr(&wet, on);
    let b = render_hdr(&wet, off);
    let brighter = a
        .iter()
        .zip(&b)
        .filter(|(p, q)| p[1] > q[1] * 1.05 + 1e-4)
        .count();
    assert!(
        brighter > 200,
        "caustics should brighten the underwater beach ({brighter} pixels)"
    );
}

#[test]
fn floating_objects_sit_on_the_simulated_surface() {
    use seafrost_ocean::{Ocean, OceanParams, WaterSurface};
    let mut ocean = Ocean::new(OceanParams {
        wind_speed: 12.0,
        seed: 5,
        ..Default::default()
    })
    .unwrap();
    let frame = ocean.step(4.0).clone();
    let f = Floating {
        half_extents: [0.3, 0.3],
        draft: 0.1,
        tilt: 1.0,
        dynamic: None,
    };
    for (x, z) in [(3.0f32, 4.0f32), (-20.0, 11.0), (50.0, -7.5)] {
        let m = glam::Mat4::from_translation(Vec3::new(x, 0.0, z));
        let posed = seafrost::water::float_pose(&frame, m, &f, 0.0);
        let p = posed.w_axis.truncate();
        let h = frame.height_at(x, z);
        assert!(
            (p.y + f.draft - h).abs() < 0.05,
            "at ({x}, {z}): object at {} vs water {h}",
            p.y + f.draft
        );
        // Tilted with the surface: the object's up axis leans like the water's normal.
        let up = posed.y_axis.truncate().normalize();
        let n = Vec3::from(frame.normal_at(x, z));
        assert!(up.dot(n) > 0.97, "up {up} vs normal {n}");
    }
}

#[test]
fn water_settings_out_of_range_are_errors() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::harbour();
    let mut s = RenderSettings::default();
    s.water.ocean.size = 100; // not a power of two
    assert!(
        matches!(Renderer::new(&gpu, &scene, (64, 36), s), Err(RenderError::Settings(m)) if m.contains("water"))
    );
    let mut s = RenderSettings::default();
    s.water.refraction_strength = f32::NAN;
    assert!(
        matches!(Renderer::new(&gpu, &scene, (64, 36), s), Err(RenderError::Settings(m)) if m.contains("refraction_strength"))
    );
    let mut s = RenderSettings::default();
    s.water.absorption = [-1.0, 0.0, 0.0];
    assert!(
        matches!(Renderer::new(&gpu, &scene, (64, 36), s), Err(RenderError::Settings(m)) if m.contains("absorption"))
    );
}
