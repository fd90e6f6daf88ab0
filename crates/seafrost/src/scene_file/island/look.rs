//! The island's look: the sun, the sea, the `[render]` and `[grade]` tables, the procedural
//! textures and the materials.

use crate::render::Tonemapper;
use crate::scene::ShadingModel;
use crate::scene::procedural::TextureKind;
use crate::scene_file::{GradeDesc, MaterialDesc, Ref, RenderDesc, SeaDesc, SunDesc, TextureDesc};

/// The afternoon sun, at 15:30 when the flight starts and going down: 0.02 h a second, so that
/// the 120 s flight ends at 17:54, near sunset (at 18 h), and a day takes 20 minutes (ten
/// flights).
pub(super) fn sun() -> SunDesc {
    SunDesc {
        time_of_day: 15.5,
        hours_per_second: 0.02,
        azimuth_deg: 180.0,
        max_elevation_deg: 65.0,
        intensity: 10.0,
    }
}

/// The sea, at level 0.
pub(super) fn sea() -> SeaDesc {
    SeaDesc {
        enabled: true,
        level: 0.0,
        color: [0.02, 0.08, 0.12],
    }
}

/// `[render]`: the renderer's defaults but for the tonemapper.
pub(super) fn render() -> RenderDesc {
    RenderDesc {
        tonemapper: Some(Tonemapper::AcesFitted),
        ..Default::default()
    }
}

/// `[grade]`: the day-cycle looks.
pub(super) fn grade() -> GradeDesc {
    // Night mood != day mood (the seed): the project's looks by hour of day.
    GradeDesc {
        looks: Some("looks/day-cycle.toml".into()),
        look: None,
    }
}

/// The procedural textures (the terrain's own, island.color and island.normal, come with it).
pub(super) fn textures() -> Vec<TextureDesc> {
    let tex = |name: &str, kind: TextureKind, size: u32, seed: u32| TextureDesc {
        name: name.into(),
        procedural: Some(kind),
        size,
        seed,
        path: None,
        srgb: None,
    };
    vec![
        tex("wood", TextureKind::Wood, 256, 3),
        tex("wood_normal", TextureKind::WoodNormal, 256, 3),
        tex("rock", TextureKind::Rock, 256, 5),
        tex("rock_normal", TextureKind::RockNormal, 256, 5),
        tex("bark", TextureKind::Bark, 128, 2),
        tex("bark_normal", TextureKind::BarkNormal, 128, 2),
        tex("plaster", TextureKind::Plaster, 128, 4),
        tex("roof", TextureKind::Roof, 128, 6),
        tex("roof_normal", TextureKind::RoofNormal, 128, 6),
        tex("canvas", TextureKind::Canvas, 64, 8),
    ]
}

/// The materials, by name.
pub(super) fn materials() -> Vec<MaterialDesc> {
    let textured = |m: MaterialDesc, color: &str, normal: Option<&str>| MaterialDesc {
        base_color_texture: Some(Ref::from(color)),
        normal_texture: normal.map(Ref::from),
        ..m
    };
    vec![
        textured(
            material("terrain", ShadingModel::Ggx, [1.0, 1.0, 1.0], 0.92),
            "island.color",
            Some("island.normal"),
        ),
        textured(
            material("rock", ShadingModel::Ggx, [0.95, 0.93, 0.9], 0.85),
            "rock",
            Some("rock_normal"),
        ),
        textured(
            material("wood", ShadingModel::Ggx, [1.0, 1.0, 1.0], 0.8),
            "wood",
            Some("wood_normal"),
        ),
        textured(
            material("wood_dark", ShadingModel::Ggx, [0.55, 0.5, 0.45], 0.85),
            "wood",
            Some("wood_normal"),
        ),
        textured(
            material("barrel_wood", ShadingModel::Ggx, [0.8, 0.6, 0.42], 0.7),
            "wood",
            Some("wood_normal"),
        ),
        MaterialDesc {
            f0: 0.05,
            ..material(
                "lamp_paint",
                ShadingModel::BlinnPhong,
                [0.03, 0.12, 0.08],
                0.35,
            )
        },
        MaterialDesc {
            emissive: [18.0, 12.5, 6.5],
            ..material("lamp_glass", ShadingModel::Ggx, [1.0, 0.92, 0.75], 0.15)
        },
        MaterialDesc {
            metallic: 1.0,
            ..material("iron", ShadingModel::Ggx, [0.56, 0.57, 0.58], 0.45)
        },
        // Green glass: blended at 45 %, both faces (the far side shows through the near).
        MaterialDesc {
            blend: crate::scene::Blend::Alpha,
            opacity: 0.45,
            double_sided: true,
            ..material("float_glass", ShadingModel::Ggx, [0.2, 0.55, 0.4], 0.06)
        },
        textured(
            material("plaster", ShadingModel::Ggx, [1.0, 1.0, 1.0], 0.9),
            "plaster",
            None,
        ),
        textured(
            material("roof_tiles", ShadingModel::Ggx, [1.0, 1.0, 1.0], 0.7),
            "roof",
            Some("roof_normal"),
        ),
        MaterialDesc {
            translucency: 0.45,
            wrap: 0.3,
            double_sided: true,
            base_color_texture: Some(Ref::from("canvas")),
            ..material("sail_cloth", ShadingModel::Foliage, [1.0, 1.0, 1.0], 0.9)
        },
        textured(
            material("bark", ShadingModel::Ggx, [1.0, 1.0, 1.0], 0.9),
            "bark",
            Some("bark_normal"),
        ),
        MaterialDesc {
            translucency: 0.55,
            wrap: 0.5,
            double_sided: true,
            ..material("palm_leaf", ShadingModel::Foliage, [0.16, 0.33, 0.07], 0.6)
        },
        MaterialDesc {
            translucency: 0.3,
            wrap: 0.45,
            ..material("bush_leaf", ShadingModel::Foliage, [0.12, 0.27, 0.06], 0.75)
        },
        MaterialDesc {
            f0: 0.05,
            ..material(
                "hull_paint",
                ShadingModel::BlinnPhong,
                [0.78, 0.78, 0.75],
                0.3,
            )
        },
        MaterialDesc {
            f0: 0.05,
            ..material(
                "cabin_paint",
                ShadingModel::BlinnPhong,
                [0.06, 0.17, 0.4],
                0.35,
            )
        },
        // Under the water (seabed.rs): weed and kelp (foliage: the light through the blades),
        // coral on the reefs, the wreck's algae-stained planks, the boat's antifouling red.
        MaterialDesc {
            translucency: 0.5,
            wrap: 0.4,
            double_sided: true,
            ..material("seaweed", ShadingModel::Foliage, [0.1, 0.22, 0.05], 0.7)
        },
        MaterialDesc {
            translucency: 0.45,
            wrap: 0.4,
            double_sided: true,
            ..material("kelp", ShadingModel::Foliage, [0.2, 0.15, 0.04], 0.6)
        },
        textured(
            material("coral", ShadingModel::Ggx, [0.95, 0.42, 0.34], 0.85),
            "rock",
            Some("rock_normal"),
        ),
        textured(
            material("wreck_wood", ShadingModel::Ggx, [0.36, 0.4, 0.3], 0.9),
            "wood",
            Some("wood_normal"),
        ),
        MaterialDesc {
            f0: 0.04,
            ..material(
                "antifouling",
                ShadingModel::BlinnPhong,
                [0.4, 0.07, 0.05],
                0.6,
            )
        },
    ]
}

/// A material of `model` with a base colour and roughness, the rest default.
fn material(name: &str, model: ShadingModel, base: [f32; 3], roughness: f32) -> MaterialDesc {
    MaterialDesc {
        name: name.into(),
        model,
        base_color: base.to_vec(),
        roughness,
        ..Default::default()
    }
}
