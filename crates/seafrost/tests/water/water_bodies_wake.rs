//! Dynamic floating bodies in the wave field (`seafrost::water::float::wake`): a float beside
//! a passing boat's track rides its wake, the island's boat rides its own, the field the
//! bodies feel is the one drawn, and the pose at a time still depends on that time alone.
//! (Figures: docs/INTERACTION.md.)

use glam::{Mat4, Vec3};
use seafrost::scene::Scene;
use seafrost::water::WaterSettings;
use seafrost::water::float::bodies::Bodies;
use seafrost::water::interaction::InteractionSettings;

fn worlds(scene: &Scene) -> impl Fn(f32) -> Vec<Mat4> + '_ {
    move |tau| seafrost::render::prepare::object_worlds(scene, tau, None)
}

/// The pose of every dynamic object at `t`, the bodies feeling the field of `s`.
fn poses(
    b: &mut Bodies,
    scene: &Scene,
    w: &WaterSettings,
    s: &InteractionSettings,
    (t, dt): (f32, f32),
) -> Vec<Option<Mat4>> {
    let k = worlds(scene);
    b.prepare_with_wake(scene, Some(w), Some((s, &k)), scene.sea.level, t, dt);
    assert!(b.error.is_none(), "{:?}", b.error);
    b.now().to_vec()
}

/// A 6 m boat pushing along +x at 3.3 m/s past a glass float 5 m off its track, on a sea
/// with almost no waves (0.5 m/s wind).
fn passing_boat() -> (Scene, WaterSettings) {
    let text = r#"
version = 1
name = "passing"

[sea]
enabled = true
level = 0.0

[[meshes]]
name = "hull"
box = { size = [6.0, 0.9, 2.2] }

[[meshes]]
name = "ball"
sphere = { radius = 0.28, segments = 12, rings = 8 }

[[materials]]
name = "paint"
base_color = [0.5, 0.1, 0.1]

[[objects]]
name = "boat"
mesh = "hull"
material = "paint"
rotation_deg = [0.0, -90.0, 0.0]
animation = { kind = "path", duration = 97.0, face = true, points = [[-40.0, 0.0, 0.0], [-20.0, 0.0, 0.0], [0.0, 0.0, 0.0], [20.0, 0.0, 0.0], [40.0, 0.0, 0.0], [40.0, 0.0, -20.0], [40.0, 0.0, -40.0], [40.0, 0.0, -60.0], [40.0, 0.0, -80.0], [20.0, 0.0, -80.0], [0.0, 0.0, -80.0], [-20.0, 0.0, -80.0], [-40.0, 0.0, -80.0], [-40.0, 0.0, -60.0], [-40.0, 0.0, -40.0], [-40.0, 0.0, -20.0]] }
floating = { half_extents = [2.6, 0.35, 0.85], centre = [0.0, -0.3, 0.0], mass = 1800.0, mode = "dynamic", centre_of_mass = [0.0, -0.15, 0.0], drag = { angular = 12.0, linear = 3.0, quadratic = 0.4 } }

[[objects]]
name = "float"
mesh = "ball"
material = "paint"
translation = [0.0, 0.05, 5.0]
floating = { centre_of_mass = [0.0, -0.12, 0.0], drag = { angular = 2.0, linear = 2.0, quadratic = 0.4 }, half_extents = [0.28, 0.28, 0.28], mass = 73.93, mode = "dynamic" }
"#;
    let loaded = seafrost::scene_file::parse_scene(text, "passing.toml", std::path::Path::new("."))
        .expect("parses");
    let mut w = loaded.settings.water.clone();
    w.ocean.wind_speed = 0.5;
    (loaded.scene, w)
}

/// The float 5 m off the passing boat's track: without the field it lies still (no waves);
/// with it, it heaves by 0.79 m as the boat's hollow and wake pass (measured: −0.65 … +0.14 m
/// from 8 s to 25 s), and follows the field's height at its place within 0.022 m RMS, against
/// the field's 0.23 m RMS there (limits: 0.3 m; 20 % of the field's RMS).
#[test]
fn a_float_beside_a_passing_boat_rides_its_wake() {
    use seafrost_ocean::HeightField;
    let (scene, w) = passing_boat();
    let s = InteractionSettings::default();
    let float = 1;
    let (mut with, mut without) = (Bodies::new(), Bodies::new());
    let mut rows = vec![];
    for f in 0..=(25 * 30) {
        let t = f as f32 / 30.0;
        let a = poses(&mut with, &scene, &w, &s, (t, 1.0 / 30.0))[float].unwrap();
        without.prepare(&scene, Some(&w), 0.0, t, 1.0 / 30.0);
        let b = without.pose(float).0.unwrap();
        let h = with
            .field_of(float)
            .map_or(0.0, |f| f.height_slope(0.0, 5.0).0);
        rows.push((t, a.w_axis.y, b.w_axis.y, h));
    }
    let rest = rows[0].2;
    let range = |v: &mut dyn Iterator<Item = f32>| {
        v.fold((f32::MAX, f32::MIN), |(l, h), y| (l.min(y), h.max(y)))
    };
    let still = range(&mut rows.iter().map(|r| r.2));
    // From 8 s: the float's own start (its push switched on at 0) has rung down.
    let win: Vec<_> = rows.iter().filter(|r| r.0 >= 8.0).collect();
    let heave = range(&mut win.iter().map(|r| r.1));
    let n = win.len() as f32;
    let field_rms = (win.iter().map(|r| r.3 * r.3).sum::<f32>() / n).sqrt();
    let err_rms = (win.iter().map(|r| (r.1 - rest - r.3).powi(2)).sum::<f32>() / n).sqrt();
    eprintln!(
        "float: {:.3} … {:.3} m with the field, {:.4} … {:.4} m without; \
         field at it {field_rms:.3} m RMS, float − field {err_rms:.3} m RMS",
        heave.0, heave.1, still.0, still.1
    );
    assert!(
        still.1 - still.0 < 1e-3,
        "without the field it moved: {still:?}"
    );
    assert!(
        heave.1 - heave.0 > 0.3,
        "with the field it heaved {heave:?}"
    );
    assert!(
        err_rms < 0.2 * field_rms,
        "it follows the field within {err_rms} m RMS of {field_rms}"
    );
}

/// The island with the field: the poses at a time do not depend on the frames or on jumps,
/// across the first switch of the field's epoch and of the boat's run (60 s); the runs still
/// meet at the switch (measured: 1.6 nm and 6·10⁻⁶°; limit: a corner of the hull moves under
/// 0.1 mm); the boat rides its own wake: its bow wave lifts the bow (mean pitch −0.77° without
/// the field, +3.96° with it, over 12 s from 4 s; limit: a rise of 1.5°), its deck 0.21–0.72 m
/// above the water it feels (0.45 at rest; limits 0.05–0.95 m).
#[test]
fn the_island_bodies_ride_the_field_the_same_at_any_cadence() {
    use seafrost_ocean::WaterSurface;
    let seafrost::scene_file::Loaded { scene, settings } = seafrost::scene_file::island::island();
    let (w, s) = (&settings.water, &settings.interaction);
    let boat = scene.objects.iter().position(|o| o.name == "boat").unwrap();
    // Played at 30 and at 24 fps from 57 s to 61 s, and jumped to.
    let play = |fps: f32| {
        let mut b = Bodies::new();
        let mut last = 57.0 - 1.0 / fps;
        (0..=(4.0 * fps) as u32)
            .map(|f| {
                let t = 57.0 + f as f32 / fps;
                let p = poses(&mut b, &scene, w, s, (t, t - last));
                last = t;
                (t, p)
            })
            .collect::<Vec<_>>()
    };
    let (a, b) = (play(30.0), play(24.0));
    let mut common = 0;
    for (t, p) in &a {
        if let Some((_, q)) = b.iter().find(|(u, _)| u == t) {
            assert_eq!(p, q, "30 and 24 fps differ at {t}");
            common += 1;
        }
    }
    assert!(common >= 20, "{common} common frames");
    for &t in &[60.5f32, 57.0, 59.9] {
        let want = &a.iter().find(|(u, _)| (*u - t).abs() < 1e-6).unwrap().1;
        let got = poses(&mut Bodies::new(), &scene, w, s, (t, 1.0 / 30.0));
        assert_eq!(&got, want, "a jump to {t} differs from playing to it");
    }
    // The run switch at 60 s with the field.
    let mut j = Bodies::new();
    poses(&mut j, &scene, w, s, (59.95, 1.0 / 30.0));
    let (d, angle) = j.switch_gap(boat).expect("two runs");
    let bd = scene.objects[boat].floating.unwrap().dynamic.unwrap();
    let corner = d + angle.to_radians() * Vec3::from(bd.half_extents).length() as f64;
    eprintln!(
        "switch at 60 s with the field: {d:.2e} m, {angle:.2e}°: a corner moves {corner:.2e} m"
    );
    assert!(corner < 1e-4, "{d} m, {angle}°");
    // The boat in its own wake.
    let mut ocean = seafrost_ocean::Ocean::new(w.ocean.clone()).unwrap();
    let (mut with, mut without) = (Bodies::new(), Bodies::new());
    let (mut pitch, mut pitch0, mut above) = (0.0f32, 0.0f32, (f32::MAX, f32::MIN));
    let frames = 30 * 12;
    for f in 0..frames {
        let t = 4.0 + f as f32 / 30.0;
        let m = poses(&mut with, &scene, w, s, (t, 1.0 / 30.0))[boat].unwrap();
        without.prepare(&scene, Some(w), scene.sea.level, t, 1.0 / 30.0);
        let m0 = without.pose(boat).0.unwrap();
        let p = |m: Mat4| m.x_axis.truncate().normalize().y.asin().to_degrees();
        (pitch, pitch0) = (pitch + p(m), pitch0 + p(m0));
        let deck = m.transform_point3(Vec3::ZERO);
        let frame = ocean.step(t as f64);
        let field = with.field_of(boat).expect("the boat pushes a field");
        let h = seafrost_ocean::Disturbed { base: frame, field }.height_at(deck.x, deck.z);
        let a = deck.y - h - scene.sea.level;
        above = (above.0.min(a), above.1.max(a));
    }
    let (pitch, pitch0) = (pitch / frames as f32, pitch0 / frames as f32);
    eprintln!(
        "boat: mean pitch {pitch0:.2}° without the field, {pitch:.2}° with it; \
         deck {:.2} … {:.2} m above the water it feels",
        above.0, above.1
    );
    assert!(
        pitch - pitch0 > 1.5,
        "the bow wave lifts the bow: {pitch0} → {pitch}"
    );
    assert!(
        above.0 > 0.05 && above.1 < 0.95,
        "the deck {above:?} m above the water"
    );
}

/// The field the island's bodies feel against the one `water.surface` draws, near the boat
/// at 29 s, both started from still water at 0 (the renderer's warm-up set to 29 s): they
/// differ only where their grids lie (the renderer's follows the camera, the bodies' the
/// bodies), by 2.6 % of the field's RMS within 10 m of the boat and 9.5 % within 30 m
/// (limits 6 % and 15 %). With the renderer's default 12 s warm-up, `render --time T` draws a
/// younger field than the bodies feel: printed at 45 s (12 % and 30 % when measured).
#[test]
fn the_field_the_bodies_feel_is_the_field_drawn() {
    use seafrost::frame::FrameInput;
    use seafrost_ocean::HeightField;
    let gpu = crate::common::gpu();
    let seafrost::scene_file::Loaded { scene, settings } = seafrost::scene_file::island::island();
    let boat = scene.objects.iter().position(|o| o.name == "boat").unwrap();
    let cam = seafrost::scene::CameraPose {
        position: Vec3::new(150.0, 22.0, 78.0),
        target: Vec3::new(134.0, 0.0, 46.0),
        roll: 0.0,
    };
    for (t, warm_up, limits) in [(29.0f32, 29.0, Some([0.06, 0.15])), (45.0, 12.0, None)] {
        let mut input = FrameInput::from_scene(&scene, t, 0, 30.0, false);
        (input.camera, input.prev_camera) = (cam, cam);
        let mut st = settings.clone();
        st.interaction.warm_up = warm_up;
        let mut r = seafrost::render::Renderer::new(&gpu, &scene, (64, 36), st).unwrap();
        r.render(&gpu, &scene, &input).unwrap();
        let drawn = r.water_surface().unwrap().field.expect("a field").clone();
        let felt = r.bodies().field_of(boat).expect("a field");
        let c = r.bodies().pose(boat).0.unwrap().w_axis;
        for (k, radius) in [10.0f32, 30.0].into_iter().enumerate() {
            let (mut d2, mut f2) = (0.0f64, 0.0f64);
            for j in -30..=30 {
                for i in -30..=30 {
                    if (i * i + j * j) as f32 > radius * radius {
                        continue;
                    }
                    let (x, z) = (c.x + i as f32, c.z + j as f32);
                    let a = f64::from(drawn.height_slope(x, z).0);
                    let b = f64::from(felt.height_slope(x, z).0);
                    (d2, f2) = (d2 + (a - b) * (a - b), f2 + a * a);
                }
            }
            let rel = (d2 / f2).sqrt();
            eprintln!(
                "{t} s, warm-up {warm_up} s, within {radius} m of the boat: felt − drawn {:.1} % of the drawn RMS",
                100.0 * rel
            );
            if let Some(l) = limits {
                assert!(rel < l[k], "{rel} within {radius} m at {t} s");
            }
        }
    }
    crate::common::assert_no_gpu_errors(&gpu);
}
