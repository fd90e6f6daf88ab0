//! The island's camera flight: clear of the ground, the seabed and every object; its first
//! lap is the first (40 s) flight unchanged; it goes under the water once and crosses the
//! surface slowly both ways; it looks into the sun through a palm's crown; and the sun moves.

use glam::{Mat4, Vec3};
use seafrost::scene::{CameraPath, Scene};
use seafrost::scene_file::island::{island, island_terrain};
use std::sync::OnceLock;

fn scene() -> &'static Scene {
    static S: OnceLock<Scene> = OnceLock::new();
    S.get_or_init(|| island().scene)
}

/// Samples per second of the flight.
const RATE: f32 = 40.0;

fn times(s: &Scene) -> impl Iterator<Item = f32> {
    let d = s.camera.path.duration;
    let n = (d * RATE) as usize;
    (0..n).map(move |k| k as f32 / RATE)
}

/// Is `p` inside object `i`'s bounding box (grown by `margin` metres) at time `t`?
fn inside_object(s: &Scene, i: usize, t: f32, p: Vec3, margin: f32) -> bool {
    let o = &s.objects[i];
    let m: Mat4 = s.object_transform(i, t);
    let local = m.inverse().transform_point3(p);
    let b = s.meshes[o.mesh].bounds();
    let scale = m.to_scale_rotation_translation().0.max_element().max(1e-3);
    let g = margin / scale;
    local.cmpge(b.min - Vec3::splat(g)).all() && local.cmple(b.max + Vec3::splat(g)).all()
}

#[test]
fn camera_flies_clear_of_the_ground_and_objects() {
    let s = scene();
    let t = island_terrain();
    let d = s.camera.path.duration;
    assert!((60.0..=150.0).contains(&d), "camera loop {d} s");
    let is_ground = |i: usize| s.objects[i].name.starts_with("terrain");
    assert!(
        (0..s.objects.len()).filter(|&i| is_ground(i)).count() >= 4,
        "the ground should be tiled"
    );
    let (mut over_land, mut over_floor) = (f32::MAX, f32::MAX);
    for time in times(s) {
        let pose = s.camera_at(time);
        let p = pose.position;
        let g = t.height(p.x, p.z);
        // Under the water too, never near the seabed.
        over_floor = over_floor.min(p.y - g);
        assert!(
            p.y - g > 1.5,
            "t={time}: camera {:.2} m above the ground at {p}",
            p.y - g
        );
        // Over land (or the wet sand at the waterline), well above it.
        if g > -0.5 {
            let clearance = p.y - g.max(0.0);
            over_land = over_land.min(clearance);
            assert!(
                clearance > 3.0,
                "t={time}: camera {clearance:.2} m above the land at {p}"
            );
        }
        assert!((pose.target - p).length() > 1.0);
        for i in 0..s.objects.len() {
            if !is_ground(i) {
                assert!(
                    !inside_object(s, i, time, p, 1.0),
                    "t={time}: camera at {p} is inside '{}'",
                    s.objects[i].name
                );
            }
        }
    }
    eprintln!(
        "lowest clearance over land {over_land:.2} m, over the ground or seabed {over_floor:.2} m"
    );
    // It loops without a jump.
    let a = s.camera_at(0.0).position;
    let b = s.camera_at(d - 1e-3).position;
    assert!((a - b).length() < 0.5);
}

/// The first lap, 0–35 s, is the island's first flight (its first 9 keys as a 40 s loop), and
/// so is the frame before t = 0 (the motion at the start, which the t = 0 image's blur shows).
#[test]
fn the_first_lap_is_the_first_flight() {
    let s = scene();
    let path = &s.camera.path;
    let first = CameraPath {
        keys: path.keys[..9].to_vec(),
        duration: 40.0,
    };
    assert_eq!(
        path.keys.len() * 40,
        9 * path.duration as usize,
        "4.44 s a key"
    );
    let mut t = 0.0;
    while t < 35.5 {
        let (a, b) = (path.eval(t), first.eval(t));
        assert!(
            a.position.distance(b.position) < 1e-3 && a.target.distance(b.target) < 1e-3,
            "t={t}: {a:?} vs the first flight's {b:?}"
        );
        t += 0.25;
    }
    let (a, b) = (path.eval(-1.0 / 30.0), first.eval(-1.0 / 30.0));
    assert!(a.position.distance(b.position) < 1e-3 && a.target.distance(b.target) < 1e-3);
}

/// Under the water once a loop, for a while, and through the surface slowly both ways: at
/// least 1.5 s within 0.4 m of the still water level at each crossing.
#[test]
fn the_flight_dives_once_and_crosses_the_surface_slowly() {
    let s = scene();
    let level = s.sea.level;
    let ys: Vec<(f32, f32)> = times(s)
        .map(|t| (t, s.camera_at(t).position.y - level))
        .collect();
    let under: Vec<&(f32, f32)> = ys.iter().filter(|(_, y)| *y < 0.0).collect();
    assert!(!under.is_empty(), "the camera never goes under the water");
    let (down, up) = (under[0].0, under[under.len() - 1].0);
    assert!(
        ys.iter()
            .filter(|(t, _)| (down..=up).contains(t))
            .all(|(_, y)| *y < 0.0),
        "the camera goes under the water more than once"
    );
    assert!(up - down > 15.0, "under the water {down}..{up} s only");
    for crossing in [down, up] {
        let near: f32 = ys
            .iter()
            .filter(|(t, y)| (t - crossing).abs() < 6.0 && y.abs() < 0.4)
            .count() as f32
            / RATE;
        eprintln!("crossing at {crossing:.2} s: {near:.2} s within 0.4 m of the water level");
        assert!(near >= 1.5, "crossing at {crossing} s takes {near} s");
    }
    let deepest = ys.iter().map(|(_, y)| *y).fold(0.0f32, f32::min);
    eprintln!("under the water {down:.2}..{up:.2} s, down to {deepest:.2} m");
}

/// Looking into the sun (within 15° of it, the sun at least 3° up) from above the water for
/// at least 2 s, with a palm crown in front of the camera, within 30 m and 20° of the view.
#[test]
fn the_flight_looks_into_the_sun_through_a_palm() {
    let s = scene();
    let crowns: Vec<Vec3> = (0..s.objects.len())
        .filter(|&i| s.objects[i].name.ends_with(".crown"))
        .map(|i| s.object_transform(i, 0.0).w_axis.truncate())
        .collect();
    assert!(!crowns.is_empty());
    let into_sun: Vec<f32> = times(s)
        .filter(|&t| {
            let pose = s.camera_at(t);
            let sun = s.sun.direction_at(t);
            let fwd = (pose.target - pose.position).normalize();
            let palm = crowns.iter().any(|c| {
                let to = *c - pose.position;
                to.length() < 30.0 && to.normalize().dot(fwd) > 20f32.to_radians().cos()
            });
            pose.position.y > 1.0
                && sun.y > 3f32.to_radians().sin()
                && fwd.dot(sun) > 15f32.to_radians().cos()
                && palm
        })
        .collect();
    let secs = into_sun.len() as f32 / RATE;
    assert!(secs >= 2.0, "into the sun through a palm for {secs} s");
    eprintln!(
        "into the sun through a palm for {secs:.2} s, {:.2}..{:.2} s, at {:.2} h",
        into_sun[0],
        into_sun[into_sun.len() - 1],
        s.sun.hour_at(into_sun[0])
    );
}

/// The sun goes down during the flight: 15:30 at the start, more than 1.5 h later at its end,
/// still up.
#[test]
fn the_sun_moves_during_the_flight() {
    let s = scene();
    let d = s.camera.path.duration;
    let (h0, h1) = (s.sun.hour_at(0.0), s.sun.hour_at(d));
    assert_eq!(h0, 15.5);
    assert!(h1 - h0 > 1.5 && h1 < 18.0, "{h0} h to {h1} h");
    assert!(s.sun.direction_at(d).y > 0.0);
}

/// What lies under the water: reefs, coral, weed, a wreck, and a keel on the boat, each under
/// the surface, and modest: fewer than 10 000 triangles in fewer than 25 draws.
#[test]
fn the_seabed_has_things_to_see() {
    let s = scene();
    let t = island_terrain();
    let under: Vec<usize> = (0..s.objects.len())
        .filter(|&i| {
            let n = &s.objects[i].name;
            ["reef.", "coral.", "seaweed.", "kelp.", "wreck", "boat_keel"]
                .iter()
                .any(|p| n.starts_with(p))
        })
        .collect();
    for kind in ["reef.", "coral.", "seaweed.", "kelp.", "wreck", "boat_keel"] {
        assert!(
            under.iter().any(|&i| s.objects[i].name.starts_with(kind)),
            "no {kind}"
        );
    }
    let tris: usize = under
        .iter()
        .map(|&i| s.meshes[s.objects[i].mesh].triangle_count())
        .sum();
    eprintln!("{} objects under the water, {tris} triangles", under.len());
    assert!(tris < 10_000 && under.len() < 25);
    for &i in &under {
        let m = s.object_transform(i, 0.0);
        let b = s.meshes[s.objects[i].mesh].bounds();
        let top = (0..8)
            .map(|k| {
                let c = Vec3::new(
                    if k & 1 == 0 { b.min.x } else { b.max.x },
                    if k & 2 == 0 { b.min.y } else { b.max.y },
                    if k & 4 == 0 { b.min.z } else { b.max.z },
                );
                m.transform_point3(c).y
            })
            .fold(f32::MIN, f32::max);
        let at = m.w_axis.truncate();
        let name = &s.objects[i].name;
        if name == "boat_keel" {
            continue; // rides with the boat, under its hull
        }
        assert!(
            top < s.sea.level - 0.5,
            "{name} at {at} reaches {top} m, out of the water"
        );
        assert!(
            t.height(at.x, at.z) < -1.0,
            "{name} at {at} is not on the seabed"
        );
    }
}
