//! Copies of a scene's props, for the scaling benchmark (`seafrost bench --props N`, issue 16
//! part 2: "the island's props ×1, ×4 and ×16").
//!
//! A prop is a still, free-standing object drawn in the main view and the reflection: no
//! animation, skin, parent or children, not floating, not held by the camera, not a terrain
//! tile. Copy k of N is the prop turned about the vertical axis through the origin (the
//! centre of the scene's terrains) by k·360°/N, raised or lowered by the terrain's height
//! change between the two places so that it stands on the ground as the original does. The
//! copies share the original's mesh and material, so they add objects and draws, not assets.

use super::{InReflection, Scene};
use glam::{Quat, Vec3};

/// Add `factor − 1` turned copies of every prop (`factor` 1 leaves the scene as it is).
/// Returns the number of props found (the objects copied). Tested on the island in
/// `tests/scene_and_frozen/scene_props.rs`.
pub fn multiply_props(scene: &mut Scene, factor: u32) -> usize {
    let parents: Vec<usize> = scene.objects.iter().filter_map(|o| o.parent).collect();
    let tiles: Vec<String> = scene.terrains.iter().flat_map(|t| t.tile_names()).collect();
    let props: Vec<usize> = (0..scene.objects.len())
        .filter(|&i| {
            let o = &scene.objects[i];
            o.animation == super::animation::Animation::None
                && o.skin.is_none()
                && o.parent.is_none()
                && !parents.contains(&i)
                && o.floating.is_none()
                && !o.first_person
                && o.in_reflection == InReflection::Drawn
                && !tiles.contains(&scene.meshes[o.mesh].name)
        })
        .collect();
    let ground = |x: f32, z: f32| scene.terrains.first().map_or(0.0, |t| t.height(x, z));
    let mut copies = Vec::new();
    for k in 1..factor.max(1) {
        let turn = Quat::from_rotation_y(k as f32 * std::f32::consts::TAU / factor as f32);
        for &i in &props {
            let mut o = scene.objects[i].clone();
            let p = o.transform.translation;
            let q = turn * p;
            let lift = ground(q.x, q.z) - ground(p.x, p.z);
            o.transform.translation = q + Vec3::Y * lift;
            o.transform.rotation = turn * o.transform.rotation;
            o.name = format!("{}#{k}", o.name);
            copies.push(o);
        }
    }
    scene.objects.extend(copies);
    props.len()
}
