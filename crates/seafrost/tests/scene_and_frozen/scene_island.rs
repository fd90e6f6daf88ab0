//! The embedded default scene: valid, lit, moving, within budget (its camera flight:
//! `scene_island_flight.rs`).

use glam::Vec3;
use seafrost::scene::{Animation, Scene, ShadingModel};
use seafrost::scene_file::island::{island, island_terrain};
use std::sync::OnceLock;

fn scene() -> &'static Scene {
    static S: OnceLock<Scene> = OnceLock::new();
    S.get_or_init(|| island().scene)
}

#[test]
fn island_validates_and_is_deterministic() {
    let s = scene();
    s.validate().unwrap();
    assert_eq!(s.name, "island");
    let again = island().scene;
    assert_eq!(again.objects.len(), s.objects.len());
    for (a, b) in s.meshes.iter().zip(&again.meshes) {
        assert_eq!(
            a.positions, b.positions,
            "mesh {} differs between two builds",
            a.name
        );
    }
    for (a, b) in s.textures.iter().zip(&again.textures) {
        assert_eq!(
            a.rgba8, b.rgba8,
            "texture {} differs between two builds",
            a.name
        );
    }
}

#[test]
fn island_has_lamps_with_shadows() {
    let s = scene();
    assert!(s.point_lights.len() >= 6, "{} lights", s.point_lights.len());
    let shadowed = s.point_lights.iter().filter(|l| l.cast_shadows).count();
    assert!(shadowed >= 4, "{shadowed} shadowed lights");
    // Every pier lamp light sits just above an emissive globe.
    let globes: Vec<Vec3> = s
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| s.materials[o.material].emissive.iter().any(|&e| e > 1.0))
        .map(|(i, _)| s.object_transform(i, 0.0).w_axis.truncate())
        .collect();
    assert!(globes.len() >= 6, "{} emissive objects", globes.len());
    let lamps: Vec<usize> = (0..s.point_lights.len())
        .filter(|&i| s.point_lights[i].name.starts_with("lamp"))
        .collect();
    assert!(lamps.len() >= 6);
    for &i in &lamps {
        let l = &s.point_lights[i];
        assert!(
            (8.0..=12.0).contains(&l.radius),
            "{}: radius {}",
            l.name,
            l.radius
        );
        assert!(l.color[0] >= l.color[2], "{} should be warm", l.name);
        let p = s.light_position(i, 0.0);
        let near = globes
            .iter()
            .map(|g| (p - *g).length())
            .fold(f32::INFINITY, f32::min);
        assert!(near < 0.6, "{}: nearest lamp globe {near} m away", l.name);
        assert!(p.y > 1.0);
    }
}

#[test]
fn island_moves() {
    let s = scene();
    // A skinned object whose skin animates.
    let skinned: Vec<usize> = (0..s.objects.len())
        .filter(|&i| s.objects[i].skin.is_some())
        .collect();
    assert!(!skinned.is_empty(), "no skinned object");
    let sk = s.objects[skinned[0]].skin.unwrap();
    assert!(
        s.skins[sk]
            .animation
            .as_ref()
            .is_some_and(|a| !a.channels.is_empty() && a.duration > 0.0)
    );
    let m0 = s.skin_matrices(sk, 0.0);
    let m1 = s.skin_matrices(sk, 0.3);
    assert!(
        m0.iter().zip(&m1).any(|(a, b)| !a.abs_diff_eq(*b, 1e-3)),
        "the skin does not move"
    );
    // The windmill turns, the boat sails, the palms sway.
    let find = |n: &str| {
        s.objects
            .iter()
            .position(|o| o.name == n)
            .unwrap_or_else(|| panic!("no object {n}"))
    };
    assert!(matches!(
        s.objects[find("windmill_spars")].animation,
        Animation::Spin { .. }
    ));
    assert_eq!(
        s.objects[find("windmill_spars")].parent,
        Some(find("windmill"))
    );
    assert!(matches!(
        s.objects[find("boat")].animation,
        Animation::Path { .. }
    ));
    for name in ["windmill_sails", "boat", "boat_cabin"] {
        let i = find(name);
        let a = s.object_transform(i, 0.0);
        let b = s.object_transform(i, 1.0);
        assert!(!a.abs_diff_eq(b, 1e-3), "{name} does not move");
    }
    let moving = (0..s.objects.len())
        .filter(|&i| {
            !s.object_transform(i, 0.0)
                .abs_diff_eq(s.object_transform(i, 1.5), 1e-4)
        })
        .count();
    assert!(moving >= 5, "only {moving} objects move");
    // The boat's lantern follows it.
    let lantern = s
        .point_lights
        .iter()
        .position(|l| l.name == "boat.lantern")
        .unwrap();
    assert!((s.light_position(lantern, 0.0) - s.light_position(lantern, 2.0)).length() > 1.0);
}

#[test]
fn island_uses_every_shading_model() {
    let s = scene();
    for model in [
        ShadingModel::BlinnPhong,
        ShadingModel::Ggx,
        ShadingModel::Foliage,
    ] {
        assert!(
            s.objects
                .iter()
                .any(|o| s.materials[o.material].model == model),
            "no object uses {model:?}"
        );
    }
    assert!(
        s.materials
            .iter()
            .any(|m| m.model == ShadingModel::Foliage && m.double_sided)
    );
}

#[test]
fn island_is_within_budget() {
    let s = scene();
    let tris: usize = s
        .objects
        .iter()
        .map(|o| s.meshes[o.mesh].triangle_count())
        .sum();
    assert!(
        (50..=175).contains(&s.objects.len()),
        "{} objects",
        s.objects.len()
    );
    assert!(tris <= 300_000, "{tris} triangles");
    let mut bytes = 0;
    for t in &s.textures {
        assert!(
            t.width <= 512 && t.height <= 512,
            "{} is {}x{}",
            t.name,
            t.width,
            t.height
        );
        bytes += t.rgba8.len();
    }
    assert!(bytes <= 8 << 20, "{bytes} bytes of textures");
    // Colour textures are sRGB, normal maps linear.
    for m in &s.materials {
        if let Some(t) = m.base_color_texture {
            assert!(s.textures[t].srgb, "{}", s.textures[t].name);
        }
        if let Some(t) = m.normal_texture {
            assert!(!s.textures[t].srgb, "{}", s.textures[t].name);
        }
    }
}

#[test]
fn terrain_tiles_meet_without_seams() {
    let mut t = island_terrain();
    t.resolution = 16;
    t.tiles = 2;
    let tiles = t.meshes();
    assert_eq!(tiles.len(), 4);
    assert_eq!(
        t.tile_names(),
        ["island.0.0", "island.0.1", "island.1.0", "island.1.1"]
    );
    let whole = {
        t.tiles = 1;
        t.mesh()
    };
    let tris: usize = tiles.iter().map(|m| m.triangle_count()).sum();
    assert_eq!(tris, whole.triangle_count());
    // Every tile vertex is a vertex of the whole grid, with the same normal.
    for m in &tiles {
        for (p, n) in m.positions.iter().zip(&m.normals) {
            let k = whole
                .positions
                .iter()
                .position(|q| q == p)
                .expect("tile vertex not on the grid");
            assert_eq!(*n, whole.normals[k]);
        }
    }
}

#[test]
fn island_scale_and_shape() {
    let t = island_terrain();
    let s = scene();
    assert!((15.0..=17.5).contains(&s.sun.time_of_day));
    // The peak is 30-40 m; the patch edges are under water; the coast is 150-250 m across.
    let mut peak = f32::MIN;
    let (mut minx, mut maxx) = (f32::MAX, f32::MIN);
    for i in 0..200 {
        for j in 0..200 {
            let (x, z) = (-200.0 + i as f32 * 2.0, -200.0 + j as f32 * 2.0);
            let h = t.height(x, z);
            peak = peak.max(h);
            if h > 0.0 {
                minx = minx.min(x);
                maxx = maxx.max(x);
            }
        }
    }
    assert!((28.0..=42.0).contains(&peak), "peak {peak}");
    assert!(
        (150.0..=250.0).contains(&(maxx - minx)),
        "{} m across",
        maxx - minx
    );
    for k in 0..64 {
        let a = k as f32 / 64.0 * std::f32::consts::TAU;
        assert!(t.height(195.0 * a.cos(), 195.0 * a.sin()) < -1.0);
    }
    // Sand at the waterline: the colour map is sandy where the height is ~1 m.
    let color = s
        .textures
        .iter()
        .find(|x| x.name == "island.color")
        .unwrap();
    let n = color.width as f32;
    let mut sandy = 0;
    let mut total = 0;
    for i in 0..color.width {
        for j in 0..color.height {
            let x = -t.size / 2.0 + (i as f32 + 0.5) / n * t.size;
            let z = -t.size / 2.0 + (j as f32 + 0.5) / n * t.size;
            let h = t.height(x, z);
            if (0.3..1.2).contains(&h) {
                let p = &color.rgba8[((j * color.width + i) * 4) as usize..][..3];
                total += 1;
                if p[0] > p[2] + 30 && p[0] > 120 {
                    sandy += 1;
                }
            }
        }
    }
    assert!(
        sandy * 10 > total * 8,
        "{sandy} of {total} waterline texels are sandy"
    );
}

/// The frozen corner (issue 7): reused props and a glTF asset frozen by the one switch, and
/// one object that freezes and thaws on a loop; the day-cycle looks (issue 5).
#[test]
fn island_has_a_frozen_corner_and_looks() {
    let s = scene();
    let frozen: Vec<&str> = s
        .objects
        .iter()
        .filter(|o| o.frost.amount >= 1.0)
        .map(|o| o.name.as_str())
        .collect();
    assert!(frozen.len() >= 5, "frozen objects: {frozen:?}");
    assert!(
        frozen.iter().any(|n| n.starts_with("frozen_flag/")),
        "no frozen glTF object in {frozen:?}"
    );
    let looping = s
        .objects
        .iter()
        .find(|o| o.name == "frozen.barrel.loop")
        .expect("the looping barrel");
    let m = &s.materials[looping.material];
    let amounts: Vec<f32> = [0.0f32, 1.5, 4.0, 9.0]
        .iter()
        .map(|&t| seafrost::frozen::object_amount(looping, m, t, &Default::default()))
        .collect();
    assert!(
        amounts[0] < 0.01
            && amounts[1] > 0.3
            && amounts[1] < 0.7
            && amounts[2] > 0.99
            && amounts[3] < 0.01,
        "loop amounts {amounts:?}"
    );
    let looks = island()
        .settings
        .grade
        .looks
        .expect("the island has looks by hour");
    assert!(looks.keys().len() >= 4);
}
