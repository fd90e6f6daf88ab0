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
/// Returns the number of props found (the objects copied).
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn props_are_copied_turned_and_the_rest_left_alone() {
        let mut scene = crate::scene_file::island::island().scene;
        let before = scene.objects.clone();
        let n = multiply_props(&mut scene, 4);
        assert!(n > 20, "the island has props: {n}");
        assert_eq!(scene.objects.len(), before.len() + 3 * n);
        for (a, b) in scene.objects.iter().zip(&before) {
            assert_eq!(a.name, b.name, "originals kept in order");
            assert_eq!(a.transform.translation, b.transform.translation);
        }
        // Every copy is a turned prop: same mesh, material and distance from the axis.
        for o in &scene.objects[before.len()..] {
            let (name, k) = o.name.rsplit_once('#').expect("a copy's name");
            let k: f32 = k.parse().unwrap();
            let src = before
                .iter()
                .find(|b| b.name == name)
                .expect("its original");
            assert_eq!((o.mesh, o.material), (src.mesh, src.material));
            let (a, b) = (o.transform.translation, src.transform.translation);
            assert!((a.x.hypot(a.z) - b.x.hypot(b.z)).abs() < 1e-3 * (1.0 + b.length()));
            let angle = |v: Vec3| v.z.atan2(v.x);
            let turned = (angle(b) - angle(a)).rem_euclid(std::f32::consts::TAU);
            let want = k * std::f32::consts::FRAC_PI_2;
            if b.x.hypot(b.z) > 1.0 {
                assert!((turned - want).abs() < 1e-3, "{} turned {turned}", o.name);
            }
            assert!(src.animation == crate::scene::animation::Animation::None);
        }
        let mut one = crate::scene_file::island::island().scene;
        multiply_props(&mut one, 1);
        assert_eq!(one.objects.len(), before.len());
    }
}
