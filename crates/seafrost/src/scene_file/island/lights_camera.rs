//! The island's lights (the pier lamps and the boat's lantern) and its camera flight.

use super::objects::{MillSite, PierLamp};
use super::{Ground, PierFrame, cm, cm3};
use crate::scene::Sun;
use crate::scene::procedural::PalmTrunkParams;
use crate::scene_file::{CameraDesc, KeyDesc, LightDesc, ObjectDesc, Ref};
use glam::{Quat, Vec3};

/// The lights: one for each pier lamp (the first four cast shadows), and the boat's lantern.
pub(super) fn lights(lamps: &[PierLamp]) -> Vec<LightDesc> {
    let mut lights: Vec<LightDesc> = lamps
        .iter()
        .enumerate()
        .map(|(k, lamp)| LightDesc {
            name: lamp.name.clone(),
            position: lamp.at,
            color: [1.0, 0.72, 0.42],
            intensity: 30.0,
            radius: 10.0,
            cast_shadows: k < 4,
            parent: Some(Ref::from("pier")),
            animation: None,
        })
        .collect();
    lights.push(LightDesc {
        name: "boat.lantern".into(),
        position: [1.2, 3.35, 0.0],
        color: [1.0, 0.6, 0.3],
        intensity: 12.0,
        radius: 8.0,
        cast_shadows: false,
        parent: Some(Ref::from("boat")),
        animation: None,
    });
    lights
}

/// Keys of the flight: each lasts the same time (the path is a uniform Catmull-Rom spline).
const KEYS: usize = 27;
/// Seconds of the whole loop: 4.44 s a key, as in the first, 40 s, 9-key flight, which is
/// the first lap here unchanged (its poses, speeds and the motion at t = 0 stay as they were).
pub(super) const DURATION: f32 = 120.0;

/// Scene time of key `k`.
pub(super) fn key_time(k: usize) -> f32 {
    k as f32 * DURATION / KEYS as f32
}

/// The camera: a 120 s loop in two laps. The first (0–40 s) is the island's first flight: from
/// the sea, along the pier, up past the windmill (at `mill`), over the summit, out over the
/// cliffs and back. The second starts where the first did and dives beside the pier's end
/// (under at about 55 s, crossing the surface slowly, by the boat), passes the wreck and the
/// reefs and goes under the pier among its posts, comes up on the pier's north side (about
/// 82 s, slowly again), looks into the sun through a palm (`crowns`, at about 93–98 s, the
/// `sun` low in the west), and climbs over the summit to the cliffs and back to the start.
pub(super) fn camera(
    ground: &Ground,
    pier: &PierFrame,
    mill: &MillSite,
    sun: &Sun,
    crowns: &[Vec3],
) -> CameraDesc {
    let (wp, wbase) = (mill.at, mill.base);
    let at = |x: f32, y: f32, z: f32| cm3(pier.world(x, y, z));
    let key = |position: [f32; 3], target: [f32; 3]| KeyDesc { position, target };
    let summit = Vec3::new(-15.0, ground.h(-15.0, -25.0), -25.0);
    let mill_target = [cm(wp.x), cm(wbase + 7.0), cm(wp.y)];
    let start = key([150.0, 14.0, 95.0], [40.0, 6.0, 5.0]);
    let cliffs = key([10.0, 38.0, 170.0], [0.0, 10.0, 80.0]);
    let back = key([110.0, 34.0, 150.0], at(40.0, 2.0, 0.0));
    let (palm_a, palm_b) = sun_shots(ground, sun, crowns);
    // Out of the water on the pier's north side, low over the water, then over the palms'
    // beach (clear of their crowns) to the far side of the palm that the sun shines through.
    let surfaced = pier.world(24.0, 0.45, -13.0);
    let skim = pier.world(21.0, 2.5, -22.0);
    let mid = (skim + palm_a.0) * 0.5;
    let highest = (0..=20)
        .map(|k| {
            let q = skim.lerp(palm_a.0, k as f32 / 20.0);
            ground.h(q.x, q.z)
        })
        .fold(0.0f32, f32::max);
    let over_beach = Vec3::new(mid.x, (highest + 6.0).max(17.0), mid.z);
    let mut keys = vec![
        // The first lap.
        start.clone(),
        key(at(70.0, 12.0, 30.0), at(20.0, 3.0, 0.0)),
        key(at(46.0, 5.5, 10.0), at(10.0, 2.5, 0.0)),
        key(at(20.0, 6.0, 12.0), at(-8.0, 3.0, 0.0)),
        key(at(-12.0, 19.0, 14.0), mill_target),
        key(
            [cm(wp.x + 22.0), cm(wbase + 28.0), cm(wp.y - 30.0)],
            cm3(summit + Vec3::Y * 5.0),
        ),
        key(cm3(summit + Vec3::new(20.0, 30.0, 35.0)), [0.0, 5.0, 110.0]),
        cliffs.clone(),
        back.clone(),
        // The second lap: from the start again, down to the water beside the pier's end.
        start,
        key(at(60.0, 8.0, 16.0), at(40.0, -1.0, 9.0)),
        key(at(52.0, 1.6, 14.0), at(36.0, -2.0, 8.0)),
        // The waterline, slowly, with the boat going by.
        key(at(48.0, 0.3, 12.0), at(34.0, -2.5, 8.0)),
        key(at(45.0, -0.8, 11.0), at(36.0, -6.0, 12.0)),
        // Under the water: down at the wreck, along the posts past the reefs, under the pier.
        key(at(44.0, -4.0, 6.0), at(38.5, -10.5, 12.5)),
        key(at(34.5, -4.5, 4.5), at(22.0, -4.0, -1.0)),
        // Up to the surface on the north side, slowly again.
        key(at(32.0, -2.2, -7.0), at(14.0, 0.0, -13.0)),
        key(at(25.5, -0.45, -10.5), at(12.0, 1.2, -16.0)),
        key(cm3(surfaced), at(10.0, 1.8, -19.0)),
        key(cm3(skim), cm3(palm_a.1)),
        key(cm3(over_beach), cm3(palm_a.1)),
        // Into the low sun through a palm's crown, closing in.
        key(cm3(palm_a.0), cm3(palm_a.1)),
        key(cm3(palm_b.0), cm3(palm_b.1)),
        // Up over the summit, to the cliffs and back.
        key(
            [cm(wp.x + 10.0), cm(wbase + 24.0), cm(wp.y - 40.0)],
            cm3(summit + Vec3::Y * 5.0),
        ),
        key(cm3(summit + Vec3::new(20.0, 30.0, 35.0)), [0.0, 5.0, 110.0]),
        cliffs,
        back,
    ];
    debug_assert_eq!(keys.len(), KEYS);
    keys.truncate(KEYS);
    CameraDesc {
        fov_y_deg: 55.0,
        near: 0.2,
        far: 2500.0,
        fps: None,
        duration: DURATION,
        keys,
    }
}

/// The two keys looking into the sun through a palm's crown (position, target), at the times
/// of keys 21 and 22: the first crown of `crowns` with open ground on its side away from the
/// sun, the camera 5 m above that ground (and the ground on the way), 22 m and then 15 m from the crown, aimed just below
/// the sun so that the crown and the sun are both in the frame.
fn sun_shots(ground: &Ground, sun: &Sun, crowns: &[Vec3]) -> ((Vec3, Vec3), (Vec3, Vec3)) {
    let shot = |c: Vec3, t: f32, dist: f32| {
        let s = sun.direction_at(t);
        let flat = Vec3::new(s.x, 0.0, s.z).normalize();
        let xz = c - flat * dist;
        // 5 m above the highest ground from 4 m behind to 10 m ahead (the way to the next key).
        let floor = (0..=14)
            .map(|k| {
                let q = xz + flat * (k as f32 - 4.0);
                ground.h(q.x, q.z)
            })
            .fold(0.0f32, f32::max);
        let p = Vec3::new(xz.x, floor + 5.0, xz.z);
        let target = p + (s - Vec3::Y * 0.12).normalize() * 40.0;
        (p, target)
    };
    let (ta, tb) = (key_time(21), key_time(22));
    let clear = |(p, _): (Vec3, Vec3)| {
        // Open ground: no other crown near, and nothing of the terrain between it and the sun.
        let s = sun.direction_at(ta);
        crowns
            .iter()
            .all(|q| Vec3::new(q.x - p.x, 0.0, q.z - p.z).length() > 4.0)
            && (1..60).all(|k| {
                let q = p + s * (k as f32 * 2.0);
                ground.h(q.x, q.z) < q.y - 0.5
            })
    };
    for &c in crowns {
        let (a, b) = (shot(c, ta, 22.0), shot(c, tb, 15.0));
        if clear(a) && clear(b) && a.0.y - c.y < -2.0 {
            return (a, b);
        }
    }
    // Not reached for the island (a test checks the shot); the first crown's shot.
    let c = crowns
        .first()
        .copied()
        .unwrap_or(Vec3::new(60.0, 10.0, -40.0));
    (shot(c, ta, 22.0), shot(c, tb, 15.0))
}

/// Where each palm's crown sits (its trunk's top, turned with the trunk), from the `objects`
/// named `palm.N` on the meshes `palm_trunk_K` of `trunks`.
pub(super) fn palm_crowns(objects: &[ObjectDesc], trunks: &[PalmTrunkParams]) -> Vec<Vec3> {
    objects
        .iter()
        .filter(|o| o.name.starts_with("palm.") && !o.name.contains(".crown"))
        .filter_map(|o| {
            let Ref::Name(mesh) = &o.mesh else {
                return None;
            };
            let k: usize = mesh.strip_prefix("palm_trunk_")?.parse().ok()?;
            let yaw = o.rotation_deg.map_or(0.0, |r| r[1]).to_radians();
            let top = Quat::from_rotation_y(yaw) * trunks.get(k)?.top();
            Some(Vec3::from(o.translation) + top)
        })
        .collect()
}
