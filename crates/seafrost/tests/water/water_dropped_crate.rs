//! A free body (the viewer's dropped crate) pushes the wave field where it is and as deep as
//! it sits (`seafrost::water::float::wake::PushTrack`): nothing while it hangs in the air or
//! falls, a ring from where it strikes, and the ring centred on its simulated place, not on
//! its kinematic (animated) one. (Figures: docs/INTERACTION.md.)

use glam::{Mat4, Vec2, Vec3};
use seafrost::render::RenderSettings;
use seafrost::scene::Scene;
use seafrost::water::float::bodies::Bodies;
use seafrost::water::interaction::{InteractionSettings, Snapshot};

/// A 300 kg crate (1.2 × 0.6 × 1.2 m) carried along +x at 2 m/s, its bottom 2 m above a sea
/// with almost no waves (0.5 m/s wind), let go at [`RELEASE`]: it falls where it was let go,
/// while its animation carries on.
fn carried_crate() -> (Scene, RenderSettings) {
    let text = r#"
version = 1
name = "dropped"

[sea]
enabled = true
level = 0.0

[[meshes]]
name = "box"
box = { size = [1.2, 0.6, 1.2] }

[[materials]]
name = "wood"
base_color = [0.45, 0.3, 0.16]

[[objects]]
name = "crate"
mesh = "box"
material = "wood"
animation = { kind = "path", duration = 30.0, points = [[-10.0, 2.3, 0.0], [0.0, 2.3, 0.0], [10.0, 2.3, 0.0], [20.0, 2.3, 0.0], [30.0, 2.3, 0.0], [40.0, 2.3, 0.0], [50.0, 2.3, 0.0]] }
floating = { half_extents = [0.6, 0.3, 0.6], mass = 300.0, mode = "dynamic", follow = "free", release = 2.0 }
"#;
    let loaded = seafrost::scene_file::parse_scene(text, "dropped.toml", std::path::Path::new("."))
        .expect("parses");
    let mut s = loaded.settings;
    s.water.ocean.wind_speed = 0.5;
    (loaded.scene, s)
}

/// About `c` (x, z): the field's ring front (the outermost of the 1 m rings out to 30 m whose
/// mean |h| passes 5 mm, beyond the crate's own hollow of 4 m) and the h²-weighted centre of
/// the whole field.
fn ring(f: &Snapshot, c: Vec2) -> (f32, Vec2) {
    let mut bins = vec![(0.0f64, 0u32); 30];
    let (mut sum, mut wsum) = (glam::DVec2::ZERO, 0.0f64);
    for j in 0..f.n {
        for i in 0..f.n {
            let h = f64::from(f.h[j * f.n + i]);
            let p = Vec2::new(f.origin[0] + i as f32 * f.dx, f.origin[1] + j as f32 * f.dx);
            sum += p.as_dvec2() * h * h;
            wsum += h * h;
            let r = (p - c).length() as usize;
            if r < bins.len() {
                bins[r] = (bins[r].0 + h.abs(), bins[r].1 + 1);
            }
        }
    }
    let front = (4..bins.len())
        .filter(|&r| bins[r].1 > 0 && bins[r].0 / f64::from(bins[r].1) > 5e-3)
        .max()
        .map_or(0.0, |r| r as f32 + 1.0);
    (front, (sum / wsum.max(1e-30)).as_vec2())
}

fn max_abs(f: Option<&Snapshot>) -> f32 {
    f.map_or(0.0, |f| f.h.iter().fold(0.0f32, |a, h| a.max(h.abs())))
}

/// The bodies' own field (CPU): still water while the crate hangs and falls (it strikes at
/// 2.64 s); then a ring about where it fell (the field's centre within 0.003 m of the crate,
/// its animation 9–19 m away; limit 0.5 m) whose front travels outward (measured: 10 m at 4 s,
/// 25 m at 8 s; limit: 5 m further); and the crate settles in its own field (28–32 s: 0.018 m
/// RMS off its rest on still water, the field's largest |h| 0.048 m; limits 0.05 m and
/// 0.1 m). Its push is its buoyancy's reaction: with the animated bodies' 12 m/s², following
/// how deep it sat, it bobbed ±0.3 m for ever.
#[test]
fn a_dropped_crate_rings_the_bodies_field_where_it_falls() {
    let (scene, settings) = carried_crate();
    let (w, s) = (settings.water, InteractionSettings::default());
    let kinematic = |tau: f32| seafrost::render::prepare::object_worlds(&scene, tau, None);
    let (mut b, mut still) = (Bodies::new(), Bodies::new());
    let mut fronts = vec![];
    let (mut late, mut late_still, mut late_max) = (vec![], vec![], 0.0f32);
    for f in 0..=(32 * 30) {
        let t = f as f32 / 30.0;
        b.prepare_with_wake(&scene, Some(&w), Some((&s, &kinematic)), 0.0, t, 1.0 / 30.0);
        still.prepare(&scene, Some(&w), 0.0, t, 1.0 / 30.0);
        assert!(b.error.is_none(), "{:?}", b.error);
        let m = b.pose(0).0.unwrap().w_axis;
        if t < 2.6 {
            let max = max_abs(b.field_of(0));
            assert!(
                max < 1e-6,
                "a field of {max} m at {t} s, the crate at y = {}",
                m.y
            );
        }
        if f % 30 == 0 && (4.0..=8.0).contains(&t) {
            let field = b.field_of(0).expect("a field once it is in the water");
            let c = Vec2::new(m.x, m.z);
            let (front, centre) = ring(field, c);
            let k = kinematic(t)[0].w_axis;
            let off = (Vec2::new(k.x, k.z) - c).length();
            let centre = (centre - c).length();
            eprintln!(
                "{t} s: crate at ({:.2}, {:.2}, {:.2}); ring front {front} m; field centre \
                 {centre:.3} m from it, the animation {off:.1} m away",
                m.x, m.y, m.z
            );
            assert!(
                centre < 0.5,
                "at {t} s the field is centred {centre} m off the crate"
            );
            assert!(off > 4.0, "at {t} s the animation is only {off} m away");
            fronts.push(front);
        }
        if t >= 28.0 {
            late.push(m.y);
            late_still.push(still.pose(0).0.unwrap().w_axis.y);
            late_max = late_max.max(max_abs(b.field_of(0)));
        }
    }
    let rest = late_still.iter().sum::<f32>() / late_still.len() as f32;
    let rms =
        |v: &[f32]| (v.iter().map(|y| (y - rest).powi(2)).sum::<f32>() / v.len() as f32).sqrt();
    let (moving, resting) = (rms(&late), rms(&late_still));
    eprintln!(
        "28–32 s: off its rest ({rest:.3} m) {moving:.4} m RMS with the field (its largest |h| \
         {late_max:.4} m), {resting:.4} m without"
    );
    let (first, last) = (fronts[0], fronts[fronts.len() - 1]);
    assert!(
        last > first + 5.0,
        "the ring front went from {first} m to {last} m"
    );
    assert!(
        moving < 0.05 && late_max < 0.1,
        "it does not settle: {moving} m RMS, field {late_max} m"
    );
}

/// The drawn field (GPU): still water on a frame while the crate falls; after it strikes, the
/// field the renderer draws is centred on the crate's simulated place, and it is the field
/// the crate feels (both from still water before the release) near the crate, within 10⁻⁴ of
/// its RMS (measured: 5.6 · 10⁻⁸; the grids lie elsewhere, their borders far off).
#[test]
fn the_drawn_field_rings_where_the_dropped_crate_falls() {
    use seafrost::frame::FrameInput;
    use seafrost_ocean::HeightField;
    let gpu = crate::common::gpu();
    let (scene, st) = carried_crate();
    let cam = seafrost::scene::CameraPose {
        position: Vec3::new(0.0, 12.0, 25.0),
        target: Vec3::new(0.0, 0.0, 0.0),
        roll: 0.0,
    };
    let mut r = seafrost::render::Renderer::new(&gpu, &scene, (64, 36), st).unwrap();
    for t in [2.5f32, 6.0] {
        let mut input = FrameInput::from_scene(&scene, t, 0, 30.0, false);
        (input.camera, input.prev_camera) = (cam, cam);
        r.render(&gpu, &scene, &input).unwrap();
        let drawn = r.water_surface().unwrap().field.cloned();
        let m: Mat4 = r.bodies().pose(0).0.unwrap();
        if t < 2.6 {
            assert!(
                drawn.is_none(),
                "a drawn field while the crate falls ({t} s)"
            );
            continue;
        }
        let drawn = drawn.expect("a drawn field after the crate strikes");
        let c = Vec2::new(m.w_axis.x, m.w_axis.z);
        let (front, centre) = ring(&drawn, c);
        let felt = r.bodies().field_of(0).expect("a felt field");
        let (mut d2, mut f2) = (0.0f64, 0.0f64);
        for j in -12..=12 {
            for i in -12..=12 {
                let (x, z) = (c.x + i as f32, c.y + j as f32);
                let a = f64::from(drawn.height_slope(x, z).0);
                let b = f64::from(felt.height_slope(x, z).0);
                (d2, f2) = (d2 + (a - b) * (a - b), f2 + a * a);
            }
        }
        let rel = (d2 / f2).sqrt();
        let centre = (centre - c).length();
        eprintln!(
            "{t} s: drawn ring front {front} m, centred {centre:.3} m off the crate; felt − \
             drawn within 12 m: {rel:.2e} of the drawn RMS"
        );
        assert!(
            centre < 0.5,
            "the drawn field is centred {centre} m off the crate"
        );
        assert!(rel < 1e-4, "felt against drawn: {rel}");
    }
    crate::common::assert_no_gpu_errors(&gpu);
}

/// The viewer drops a crate into a scene whose bodies are already running
/// (`Renderer::carry_bodies_from`): the same `Bodies` goes on with the crate added, taking a
/// few steps where a cold start on the new scene re-simulates from the epoch's start. The two
/// are not the same to the bit: the bodies' field grid is centred on all the free bodies, so
/// in the cold start the hanging crate moved the grid from the start (whole cells: the same
/// water, other cells at the absorbing border). Measured: every pose within 5.2e-6 (of a
/// world matrix's elements: metres, and rotation) of the cold start's over the 4 s after the
/// drop; limit 1e-4. The shore's swell comes from a rebuilt renderer as a second, identical
/// field (another `Arc`): that keeps the runs as well. A crate released before the time
/// already simulated restarts every body: then the poses are the cold start's to the bit.
#[test]
fn a_crate_dropped_into_running_bodies_carries_them_on() {
    use seafrost_ocean::shore::{Bathymetry, ShoreWaves, Swell};
    let (scene, settings) = carried_crate();
    let (w, s) = (settings.water, InteractionSettings::default());
    let beach = || {
        let b = Bathymetry::from_fn((260, 40), 2.0, [-100.0, -40.0], |x, _| {
            30.0 - 0.05 * x.max(0.0)
        });
        std::sync::Arc::new(ShoreWaves::new(&b, &Swell::default()).expect("a shore"))
    };
    let (shore_a, shore_b) = (beach(), beach());
    assert!(!std::sync::Arc::ptr_eq(&shore_a, &shore_b) && shore_a.identical(&shore_b));
    let dt = 1.0 / 30.0;
    for (drop_at, release_after, carried) in [(6.0f32, 1.0 / 120.0, true), (6.0, -0.5, false)] {
        let kin_a = |tau: f32| seafrost::render::prepare::object_worlds(&scene, tau, None);
        let mut a = Bodies::new();
        a.set_shore(Some((shore_a.clone(), 30.0)));
        let mut f = 0;
        while (f as f32) * dt < drop_at {
            let t = f as f32 * dt;
            a.prepare_with_wake(&scene, Some(&w), Some((&s, &kin_a)), 0.0, t, dt);
            f += 1;
        }
        let t0 = f as f32 * dt;
        let mut dropped = scene.clone();
        let centre = Vec3::new(4.0, 2.3, 3.0);
        seafrost::scene::buoyant::add_dropped_crate(&mut dropped, centre, 0.3, t0 + release_after);
        let kin = |tau: f32| seafrost::render::prepare::object_worlds(&dropped, tau, None);
        let mut cold = Bodies::new();
        let (mut carried_steps, mut cold_steps, mut worst) = (0, 0, 0.0f32);
        for k in 0..120 {
            let t = (f + k) as f32 * dt;
            a.set_shore(Some((shore_b.clone(), 30.0)));
            cold.set_shore(Some((shore_b.clone(), 30.0)));
            a.prepare_with_wake(&dropped, Some(&w), Some((&s, &kin)), 0.0, t, dt);
            cold.prepare_with_wake(&dropped, Some(&w), Some((&s, &kin)), 0.0, t, dt);
            assert!(a.error.is_none() && cold.error.is_none());
            if k == 0 {
                carried_steps = a.steps_last_frame + a.field_steps_last_frame;
                cold_steps = cold.steps_last_frame + cold.field_steps_last_frame;
            }
            for i in 0..dropped.objects.len() {
                for (p, q) in [(a.pose(i).0, cold.pose(i).0), (a.pose(i).1, cold.pose(i).1)] {
                    let (p, q) = (p.expect("a pose"), q.expect("a pose"));
                    let d = (0..4).map(|c| (p.col(c) - q.col(c)).abs().max_element());
                    worst = worst.max(d.fold(0.0f32, f32::max));
                }
            }
        }
        let m = a.pose(1).0.expect("the dropped crate is simulated").w_axis;
        eprintln!(
            "dropped at {t0:.3} s (release {:+} s): first frame {carried_steps} steps \
             (body and field) carried on, {cold_steps} from cold; the crate at y = {:.2} after 4 s; \
             the poses at most {worst:.2e} off the cold start's",
            release_after, m.y
        );
        assert!(m.y < 1.0, "the crate fell into the water: y = {}", m.y);
        if carried {
            assert!(
                carried_steps * 20 < cold_steps,
                "{carried_steps} steps carried on against {cold_steps} from cold"
            );
            assert!(
                worst < 1e-4,
                "the carried poses are {worst} off the cold start's"
            );
        } else {
            assert_eq!(
                carried_steps, cold_steps,
                "a crate released in the past restarts"
            );
            assert_eq!(worst, 0.0, "a restart is the cold start");
        }
    }
}
