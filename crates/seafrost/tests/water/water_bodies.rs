//! Dynamic floating objects in the renderer (`seafrost::water::float::bodies`), on the CPU:
//! the pose at a scene time does not depend on the frame cadence or on jumps in time, the
//! previous frame's pose is the one shown a frame ago, the run switch of the bounded warm-up
//! moves a body by less than a millimetre, a crate dropped from 2 m splashes, bobs and
//! settles, and the island's boat pitches and rolls on its path.

use glam::{Mat4, Vec3};
use seafrost::scene::{Buoyant, Floating, Follow, Object, Scene};
use seafrost::water::WaterSettings;
use seafrost::water::float::bodies::{Bodies, EPOCH_STEPS, STEP_S};

/// A scene with one dynamic box of `b` at `at` (animated: none).
fn scene_with(b: Buoyant, at: Vec3) -> Scene {
    let mut s = Scene::default();
    let mut o = Object {
        name: "crate".into(),
        ..Object::default()
    };
    o.transform.translation = at;
    o.floating = Some(Floating {
        half_extents: [b.half_extents[0], b.half_extents[2]],
        draft: b.waterline(),
        tilt: 1.0,
        dynamic: Some(b),
    });
    s.objects.push(o);
    s
}

/// The crate 1.2 m × 0.6 m × 1.2 m of 300 kg (`Buoyant::crate_box`: it floats 0.2 m deep,
/// upright).
fn crate_body(follow: Follow, release: f32) -> Buoyant {
    Buoyant::crate_box(follow, release)
}

/// The renderer's default water (the FFT ocean, 64², 9 m/s wind), or a calmer one.
fn water(wind: f64) -> WaterSettings {
    let mut w = WaterSettings::default();
    w.ocean.wind_speed = wind;
    w
}

/// Frames at `fps` from 0 until `t_end`: the pose at each frame (now, prev).
fn run(scene: &Scene, w: &WaterSettings, fps: u32, t_end: f32) -> Vec<(f32, Mat4, Mat4)> {
    let mut b = Bodies::new();
    let mut out = vec![];
    let frames = (t_end * fps as f32).round() as u32;
    let mut last = -1.0 / fps as f32;
    for f in 0..=frames {
        let t = f as f32 / fps as f32;
        // dt = t − (the last frame's t), so that t − dt is that time to the bit.
        b.prepare(scene, Some(w), 0.0, t, t - last);
        last = t;
        assert!(b.error.is_none(), "{:?}", b.error);
        let (now, prev) = b.pose(0);
        out.push((t, now.unwrap(), prev.unwrap()));
    }
    out
}

fn pose_at(scene: &Scene, w: &WaterSettings, b: &mut Bodies, t: f32) -> Mat4 {
    b.prepare(scene, Some(w), 0.0, t, 1.0 / 30.0);
    b.pose(0).0.unwrap()
}

#[test]
fn the_pose_at_a_time_does_not_depend_on_the_frames_or_on_jumps() {
    let s = scene_with(
        crate_body(Follow::Animation, 0.0),
        Vec3::new(3.0, 0.0, -2.0),
    );
    let w = water(9.0);
    // 65 s: past the first run switch (at 60 s, after a fade from 58 s).
    let t_end = 65.0;
    let a = run(&s, &w, 30, t_end);
    let b = run(&s, &w, 24, t_end);
    // Common times of the two cadences (every 1/6 s): the same pose to the bit.
    let mut compared = 0;
    for (t, m, _) in &a {
        if let Some((_, m2, _)) = b.iter().find(|(t2, _, _)| t2 == t) {
            assert_eq!(m, m2, "30 and 24 fps differ at t = {t}");
            compared += 1;
        }
    }
    eprintln!("{compared} common frames of 30 and 24 fps agree to the bit");
    assert!(compared > 200, "{compared} common frames");
    // Straight to a time, and back: the same as frame by frame.
    let mut j = Bodies::new();
    for &t in &[64.0f32, 12.5, 59.0, 3.0, 64.0, 63.9, 31.0] {
        let want = a.iter().find(|(ta, _, _)| (*ta - t).abs() < 1e-6);
        let got = pose_at(&s, &w, &mut j, t);
        if let Some((_, m, _)) = want {
            assert_eq!(got, *m, "a jump to t = {t} differs from playing to it");
        }
    }
    // The motion-blur pose at t − dt is the pose shown a frame ago.
    for k in 1..a.len() {
        assert_eq!(a[k].2, a[k - 1].1, "prev pose at frame {k}");
    }
    // It moves: heave of a few centimetres or more on the 9 m/s sea.
    let ys: Vec<f32> = a.iter().map(|(_, m, _)| m.w_axis.y).collect();
    let (lo, hi) = ys
        .iter()
        .fold((f32::MAX, f32::MIN), |(l, h), &y| (l.min(y), h.max(y)));
    eprintln!("heave range {lo:.3} .. {hi:.3} m");
    assert!(hi - lo > 0.1, "heave {lo} .. {hi}");
}

#[test]
fn a_run_switch_moves_the_body_by_less_than_a_millimetre() {
    let body = crate_body(Follow::Animation, 0.0);
    // How far a turn by `angle` moves the box's corners at most.
    let reach = Vec3::from(body.half_extents).length() as f64;
    let s = scene_with(body, Vec3::new(-5.0, 0.0, 7.0));
    let w = water(9.0);
    let mut b = Bodies::new();
    // Just before the switches at 60, 90 and 120 s, the shown run against the next, which
    // started 30 s before from the kinematic pose.
    for k in [2, 3, 4] {
        let ts = (k * EPOCH_STEPS) as f64 * STEP_S;
        pose_at(&s, &w, &mut b, (ts - 0.05) as f32);
        let (d, angle) = b.switch_gap(0).expect("two runs");
        let corner = d + angle.to_radians() * reach;
        eprintln!(
            "switch at {ts} s: the runs differ by {d:.2e} m and {angle:.2e}°: a corner moves {corner:.2e} m"
        );
        assert!(corner < 1e-3, "{d} m, {angle}°: a corner moves {corner} m");
    }
}

#[test]
fn a_crate_dropped_from_2_m_splashes_bobs_and_settles() {
    // Released at 1 s with its bottom 2 m above a near-calm sea (1 m/s wind: millimetre
    // waves).
    let body = crate_body(Follow::Free, 1.0);
    let s = scene_with(body, Vec3::new(0.0, 2.0 + body.half_extents[1], 0.0));
    let w = water(1.0);
    let mut b = Bodies::new();
    let fps = 30;
    let (mut entered, mut impacts, mut rises) = (None, vec![], 0);
    let mut prev_vy = 0.0f32;
    let mut prev_y = f32::NAN;
    let mut deepest = f32::MAX;
    let mut peaks: Vec<f32> = vec![];
    let eq = body.half_extents[1] - body.equilibrium_draft();
    for f in 0..(fps * 40) {
        let t = f as f32 / fps as f32;
        b.prepare(&s, Some(&w), 0.0, t, 1.0 / fps as f32);
        let y = b.pose(0).0.unwrap().w_axis.y;
        if t < 1.0 {
            assert_eq!(y, 2.0 + body.half_extents[1], "held until its release");
        }
        for im in b.impacts() {
            impacts.push((t, im.speed));
            // The renderer's spray makes it a splash ring where it struck.
            let mut spray = seafrost::render::spray::SprayState::default();
            let worlds = vec![b.pose(0).0.unwrap()];
            let prev = vec![b.pose(0).1.unwrap()];
            let settings = seafrost::water::spray::SpraySettings::default();
            spray.prepare(&seafrost::render::spray::SprayInputs {
                scene: &s,
                settings: &settings,
                wind: (1.0, [1.0, 0.0]),
                water: None,
                worlds: &worlds,
                prev_worlds: &prev,
                impacts: b.impacts(),
                camera: Vec3::new(0.0, 5.0, 10.0),
                frame: f as u64,
                dt: 1.0 / fps as f32,
            });
            let ring: Vec<_> = spray
                .bursts
                .iter()
                .flatten()
                .filter(|k| k.kind == seafrost::water::spray::BurstKind::Entry)
                .collect();
            eprintln!("t = {t}: splash {ring:?}");
            assert_eq!(ring.len(), 1, "one ring per impact");
            assert!((ring[0].position - im.position).length() < 1e-6);
            assert!(ring[0].count > 0 && ring[0].velocity.y > 0.5);
        }
        if entered.is_none() && y - body.half_extents[1] < 0.0 {
            entered = Some(t);
        }
        deepest = deepest.min(y);
        if !prev_y.is_nan() {
            let vy = (y - prev_y) * fps as f32;
            if prev_vy > 0.0 && vy <= 0.0 && t > 1.5 {
                peaks.push(y - eq);
            }
            if prev_vy < 0.0 && vy >= 0.0 && t > 1.5 {
                rises += 1;
            }
            prev_vy = vy;
        }
        prev_y = y;
    }
    let fall = (2.0f32 * 2.0 / 9.81).sqrt();
    let entered = entered.expect("it reaches the water");
    eprintln!(
        "entered at {entered:.3} s (free fall {:.3}), impacts {impacts:?}, deepest {deepest:.3} (rest {eq:.3}), {rises} rises, peaks above rest {peaks:?}",
        1.0 + fall
    );
    assert!(
        (entered - (1.0 + fall)).abs() < 0.05,
        "entered at {entered}"
    );
    // One splash, as fast as the free fall (6.3 m/s) give or take a frame's change.
    // The first splash as fast as the free fall (6.3 m/s) give or take a frame's change;
    // any later one (it may jump clear on its first rebound and fall back) slower.
    assert!(!impacts.is_empty(), "no splash");
    assert!((impacts[0].1 - 9.81 * fall).abs() < 1.0, "{impacts:?}");
    assert!(
        impacts[1..].iter().all(|i| i.1 < impacts[0].1 * 0.5),
        "{impacts:?}"
    );
    assert!(deepest < eq - 0.1, "it plunges past its waterline");
    assert!(rises >= 2, "it bobs");
    // The bobs decay: each peak above rest lower than the one before.
    assert!(peaks.len() >= 2, "{peaks:?}");
    // (down to a millimetre: below that, the sea's own ripples)
    let peaks: Vec<f32> = peaks.into_iter().filter(|p| *p > 1e-3).collect();
    for p in peaks.windows(2) {
        assert!(p[1] < p[0], "peaks above rest grow: {peaks:?}");
    }
    let settled = body.half_extents[1] - prev_y;
    let want = body.equilibrium_draft();
    eprintln!("settled draft {settled:.4} m, equilibrium {want:.4}");
    assert!(
        (settled - want).abs() / want < 0.02,
        "draft {settled} vs {want}"
    );
}

#[test]
fn the_island_boat_pitches_and_rolls_on_its_path() {
    let seafrost::scene_file::Loaded { scene, settings } = seafrost::scene_file::island::island();
    let boat = scene
        .objects
        .iter()
        .position(|o| o.name == "boat")
        .expect("the island has its boat");
    assert!(
        scene.objects[boat].floating.unwrap().dynamic.is_some(),
        "the boat is dynamic"
    );
    let mut b = Bodies::new();
    let mut ocean = seafrost_ocean::Ocean::new(settings.water.ocean.clone()).unwrap();
    let (mut pitch, mut roll) = ((f32::MAX, f32::MIN), (f32::MAX, f32::MIN));
    let mut deck_above = (f32::MAX, f32::MIN);
    for f in 0..(30 * 12) {
        let t = 4.0 + f as f32 / 30.0;
        b.prepare(
            &scene,
            Some(&settings.water),
            scene.sea.level,
            t,
            1.0 / 30.0,
        );
        let m = b.pose(boat).0.expect("simulated");
        // Its centre of mass horizontally where its path puts it.
        let bd = scene.objects[boat].floating.unwrap().dynamic.unwrap();
        let c = Vec3::from(bd.centre) + Vec3::from(bd.centre_of_mass);
        let path = scene.object_transform(boat, t);
        let d = m.transform_point3(c) - path.transform_point3(c);
        assert!(d.x.hypot(d.z) < 0.05, "off its path by {d} at {t}");
        // Pitch: the hull's long axis (local x) against the horizon; roll: its beam (z).
        let x = m.x_axis.truncate().normalize();
        let z = m.z_axis.truncate().normalize();
        let (p, r) = (x.y.asin().to_degrees(), z.y.asin().to_degrees());
        pitch = (pitch.0.min(p), pitch.1.max(p));
        roll = (roll.0.min(r), roll.1.max(r));
        // Its deck rides about 0.45 m above the water under it.
        let deck = m.transform_point3(Vec3::ZERO);
        let water = {
            use seafrost_ocean::WaterSurface;
            ocean.step(t as f64).height_at(deck.x, deck.z) + scene.sea.level
        };
        let above = deck.y - water;
        deck_above = (deck_above.0.min(above), deck_above.1.max(above));
        eprintln!(
            "t {t:.2} deck {:.3} water {water:.3} above {above:.3} pitch {p:.2} roll {r:.2}",
            deck.y
        );
        assert!(
            (above - 0.45).abs() < 0.5,
            "the deck {above} m above the water at t = {t}"
        );
    }
    eprintln!("boat pitch {pitch:?}°, roll {roll:?}°, deck above the water {deck_above:?} m");
    assert!(pitch.1 - pitch.0 > 1.0, "pitch {pitch:?}");
    assert!(roll.1 - roll.0 > 1.0, "roll {roll:?}");
}

/// The viewer's dropped crate (`add_dropped_crate`) in the island, on its 9 m/s sea: held
/// until its release, it falls, splashes once on entry, and rides the waves about its
/// equilibrium draft.
#[test]
fn the_viewers_dropped_crate_falls_splashes_and_floats_in_the_island() {
    use seafrost::scene::buoyant::{CRATE_HALF_EXTENTS, add_dropped_crate};
    let seafrost::scene_file::Loaded {
        mut scene,
        settings,
    } = seafrost::scene_file::island::island();
    let at = Vec3::new(140.0, scene.sea.level + 3.5, 10.0);
    let i = add_dropped_crate(&mut scene, at, 0.3, 5.0);
    let j = add_dropped_crate(&mut scene, at + Vec3::new(4.0, 0.0, 0.0), 0.0, 5.0);
    assert_eq!(
        (
            scene.objects[i].name.as_str(),
            scene.objects[j].name.as_str()
        ),
        ("dropped_crate.0", "dropped_crate.1")
    );
    let mut ocean = seafrost_ocean::Ocean::new(settings.water.ocean.clone()).unwrap();
    let mut b = Bodies::new();
    let mut splashes = 0;
    let mut gaps = vec![];
    for f in 0..(30 * 25) {
        let t = 4.0 + f as f32 / 30.0;
        b.prepare(
            &scene,
            Some(&settings.water),
            scene.sea.level,
            t,
            1.0 / 30.0,
        );
        assert!(b.error.is_none(), "{:?}", b.error);
        let m = b.pose(i).0.unwrap();
        if t < 5.0 {
            assert_eq!(m.w_axis.truncate(), at, "held until its release");
        }
        splashes += b.impacts().iter().filter(|im| im.object == i).count();
        if t > 15.0 {
            use seafrost_ocean::WaterSurface;
            let c = m.w_axis.truncate();
            let h = ocean.step(t as f64).height_at(c.x, c.z) + scene.sea.level;
            // the water's height above its bottom's centre
            gaps.push(h - (c.y - CRATE_HALF_EXTENTS[1]));
        }
    }
    let mean = gaps.iter().sum::<f32>() / gaps.len() as f32;
    let (lo, hi) = gaps
        .iter()
        .fold((f32::MAX, f32::MIN), |(l, h), &g| (l.min(g), h.max(g)));
    eprintln!(
        "{splashes} splashes; draft on the waves {mean:.3} m on average ({lo:.3} .. {hi:.3})"
    );
    assert!(splashes >= 1, "no splash");
    assert!((mean - 0.203).abs() < 0.1, "mean draft {mean}");
    assert!(
        lo > -0.3 && hi < 0.9,
        "it left the water or sank: {lo} .. {hi}"
    );
}

/// Times the fixed steps cannot count to (NaN, infinite, beyond 10⁹ s) and a zero or negative
/// frame step are no panic: the bodies hold their animated poses, or the frame has none before.
#[test]
fn odd_times_do_not_panic() {
    let s = scene_with(crate_body(Follow::Animation, 0.0), Vec3::new(1.0, 0.0, 1.0));
    let w = water(9.0);
    let mut b = Bodies::new();
    for (t, dt) in [
        (f32::NAN, 1.0 / 30.0),
        (f32::INFINITY, 1.0 / 30.0),
        (-f32::INFINITY, 0.0),
        (2e9, 1.0),
        (5.0, f32::NAN),
        (5.0, -1.0),
        (-3.0, 1.0 / 30.0),
    ] {
        b.prepare(&s, Some(&w), 0.0, t, dt);
        if let (Some(m), _) = b.pose(0) {
            assert!(m.is_finite(), "t = {t}, dt = {dt}: {m}");
        }
    }
}

/// The renderer's bodies end to end (GPU): over frames of the island at 30 fps from 61 s
/// (past the first run switch), the boat the renderer draws is where a fresh simulation jumped
/// straight to that time puts it, to the bit, and its previous pose is the last frame's.
#[test]
fn the_renderer_draws_the_boat_where_the_simulation_puts_it() {
    use seafrost::frame::FrameInput;
    let gpu = crate::common::gpu();
    let seafrost::scene_file::Loaded { scene, settings } = seafrost::scene_file::island::island();
    let boat = scene.objects.iter().position(|o| o.name == "boat").unwrap();
    let mut r = seafrost::render::Renderer::new(&gpu, &scene, (64, 36), settings.clone()).unwrap();
    // The same shore as the renderer's (its twin's waves near the beach; the same solve).
    let shore = seafrost::water::shore::ShoreField::new(
        &gpu,
        &settings.shore,
        &scene.terrains,
        scene.sea.level,
    )
    .map(|f| (f.waves.clone(), settings.shore.fft_depth));
    assert!(shore.is_some(), "the island has shore waves");
    let mut last: Option<glam::Vec4> = None;
    for i in 0..4 {
        let input = FrameInput::from_scene(&scene, 61.0, i, 30.0, false);
        r.render(&gpu, &scene, &input).unwrap();
        let (now, prev) = r.bodies().pose(boat);
        let (now, prev) = (now.expect("simulated"), prev.expect("simulated"));
        let mut fresh = Bodies::new();
        fresh.set_shore(shore.clone());
        let kinematic = |tau: f32| seafrost::render::prepare::object_worlds(&scene, tau, None);
        fresh.prepare_with_wake(
            &scene,
            Some(&settings.water),
            Some((&settings.interaction, &kinematic)),
            scene.sea.level,
            input.time,
            input.dt,
        );
        assert_eq!(
            fresh.pose(boat).0,
            Some(now),
            "frame {i} at t = {}",
            input.time
        );
        if let Some(l) = last {
            // t − dt rounds differently from the last frame's t in f32: the same pose within
            // what a rounding of the time moves it.
            assert!((prev.w_axis - l).truncate().length() < 1e-4, "frame {i}");
        }
        last = Some(now.w_axis);
    }
    crate::common::assert_no_gpu_errors(&gpu);
}
