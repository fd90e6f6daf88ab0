//! The island's particle emitters (`[[emitters]]`, `crate::particles`): spray thrown up
//! where the waves meet the pier's outer posts, which falls back and raises foam, and smoke
//! drifting from the boat house's roof in the breeze.

use super::{Ground, PierFrame, cm3};
use crate::scene::emitter::{Blend, Emitter, EmitterShape, OnWater, Sprite};
use crate::scene_file::desc::EmitterDesc;
use glam::Vec3;

pub(super) fn emitters(ground: &Ground, pier: &PierFrame, house: Vec3) -> Vec<EmitterDesc> {
    let out = pier.dir * 0.6;
    let spray = Emitter {
        position: cm3(pier.world(pier.length + 0.3, 0.8, 0.0)),
        shape: EmitterShape::Disc,
        extent: [1.4, 0.0, 0.0],
        rate: 260.0,
        lifetime: 1.4,
        velocity: cm3(Vec3::new(out.x, 4.4, out.z)),
        velocity_spread: 1.3,
        gravity: [0.0, -9.81, 0.0],
        drag: 0.9,
        wind: [1.0, 0.0, 0.3],
        size: [0.2, 0.65],
        color_start: [0.85, 0.9, 0.95, 0.6],
        color_end: [0.9, 0.93, 0.96, 0.0],
        lit: 1.0,
        sprite: Sprite::Soft,
        blend: Blend::Alpha,
        soft_distance: 0.4,
        on_water: OnWater::Die,
        restitution: 0.0,
        foam: 0.6,
        seed: 2008,
    };
    let roof = house + Vec3::Y * (ground.h(house.x, house.z) + 3.6);
    let smoke = Emitter {
        position: cm3(roof),
        shape: EmitterShape::Sphere,
        extent: [0.25, 0.0, 0.0],
        rate: 14.0,
        lifetime: 6.0,
        velocity: [0.0, 0.8, 0.0],
        velocity_spread: 0.25,
        gravity: [0.0, 0.2, 0.0],
        drag: 0.6,
        wind: [1.3, 0.0, 0.5],
        size: [0.8, 4.0],
        color_start: [0.12, 0.12, 0.13, 0.4],
        color_end: [0.35, 0.35, 0.37, 0.0],
        lit: 1.0,
        sprite: Sprite::Smoke,
        blend: Blend::Alpha,
        soft_distance: 1.0,
        on_water: OnWater::Ignore,
        restitution: 0.0,
        foam: 0.0,
        seed: 7,
    };
    vec![
        EmitterDesc::from_settings(&spray),
        EmitterDesc::from_settings(&smoke),
    ]
}
