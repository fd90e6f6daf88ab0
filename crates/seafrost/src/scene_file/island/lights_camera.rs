//! The island's lights (the pier lamps and the boat's lantern) and its camera flight.

use super::objects::{MillSite, PierLamp};
use super::{Ground, PierFrame, cm, cm3};
use crate::scene_file::{CameraDesc, KeyDesc, LightDesc, Ref};
use glam::Vec3;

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

/// The camera: a 40 s loop from the sea, along the pier, up past the windmill (at `mill`), over
/// the summit, out over the cliffs and back.
pub(super) fn camera(ground: &Ground, pier: &PierFrame, mill: &MillSite) -> CameraDesc {
    let (wp, wbase) = (mill.at, mill.base);
    let at = |x: f32, y: f32, z: f32| cm3(pier.world(x, y, z));
    let key = |position: [f32; 3], target: [f32; 3]| KeyDesc { position, target };
    let summit = Vec3::new(-15.0, ground.h(-15.0, -25.0), -25.0);
    let mill_target = [cm(wp.x), cm(wbase + 7.0), cm(wp.y)];
    CameraDesc {
        fov_y_deg: 55.0,
        near: 0.2,
        far: 2500.0,
        fps: None,
        duration: 40.0,
        keys: vec![
            key([150.0, 14.0, 95.0], [40.0, 6.0, 5.0]),
            key(at(70.0, 12.0, 30.0), at(20.0, 3.0, 0.0)),
            key(at(46.0, 5.5, 10.0), at(10.0, 2.5, 0.0)),
            key(at(20.0, 6.0, 12.0), at(-8.0, 3.0, 0.0)),
            key(at(-12.0, 19.0, 14.0), mill_target),
            key(
                [cm(wp.x + 22.0), cm(wbase + 28.0), cm(wp.y - 30.0)],
                cm3(summit + Vec3::Y * 5.0),
            ),
            key(cm3(summit + Vec3::new(20.0, 30.0, 35.0)), [0.0, 5.0, 110.0]),
            key([10.0, 38.0, 170.0], [0.0, 10.0, 80.0]),
            key([110.0, 34.0, 150.0], at(40.0, 2.0, 0.0)),
        ],
    }
}
