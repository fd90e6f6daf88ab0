//! The scene file's description types: what a scene file deserialises into ([`SceneFile`]),
//! before it is built into a [`crate::scene::Scene`]. Every table rejects unknown keys.

use super::render::RenderDesc;
use crate::scene::procedural::{
    HullParams, PalmFrondParams, PalmTrunkParams, RockParams, TextureKind,
};
use crate::scene::terrain::TerrainParams;
use crate::scene::{Blend, Camera, Material, PointLight, Sea, ShadingModel, Sun};
use glam::Vec3;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}
fn is_true(v: &bool) -> bool {
    *v
}
fn yes() -> bool {
    true
}

/// A reference to another entry: by name (`mesh = "post"`) or by index (`mesh = 3`).
#[derive(Clone, Debug, PartialEq)]
pub enum Ref {
    Name(String),
    Index(usize),
}

impl From<&str> for Ref {
    fn from(s: &str) -> Ref {
        Ref::Name(s.to_string())
    }
}

impl Serialize for Ref {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Ref::Name(n) => s.serialize_str(n),
            Ref::Index(i) => s.serialize_u64(*i as u64),
        }
    }
}

impl<'de> Deserialize<'de> for Ref {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Ref, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Ref;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a name (string) or an index (integer >= 0)")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Ref, E> {
                Ok(Ref::Name(v.to_string()))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Ref, E> {
                usize::try_from(v)
                    .map(Ref::Index)
                    .map_err(|_| E::custom(format!("index {v} must be >= 0")))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Ref, E> {
                Ok(Ref::Index(v as usize))
            }
        }
        d.deserialize_any(V)
    }
}

/// A scale: one number for all axes, or `[x, y, z]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scale {
    Uniform(f32),
    PerAxis([f32; 3]),
}

impl Default for Scale {
    fn default() -> Scale {
        Scale::Uniform(1.0)
    }
}

impl Scale {
    pub fn vec(&self) -> Vec3 {
        match self {
            Scale::Uniform(s) => Vec3::splat(*s),
            Scale::PerAxis(v) => Vec3::from(*v),
        }
    }
}

impl Serialize for Scale {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Scale::Uniform(v) => s.serialize_f32(*v),
            Scale::PerAxis(v) => v.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for Scale {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Scale, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Scale;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number or an array of 3 numbers")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Scale, E> {
                Ok(Scale::Uniform(v as f32))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Scale, E> {
                Ok(Scale::Uniform(v as f32))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Scale, E> {
                Ok(Scale::Uniform(v as f32))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, seq: A) -> Result<Scale, A::Error> {
                let v: [f32; 3] =
                    crate::schema::fixed::array(serde::de::value::SeqAccessDeserializer::new(seq))?;
                Ok(Scale::PerAxis(v))
            }
        }
        d.deserialize_any(V)
    }
}

/// A whole scene file. Arrays of tables (`[[objects]]`) keep their order; objects and lights
/// are added in the order they appear, glTF imports after the `[[objects]]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Format version; 1 if given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub version: Option<u32>,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub name: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sun: Option<SunDesc>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub camera: Option<CameraDesc>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sea: Option<SeaDesc>,
    /// Renderer settings; absent keys keep the renderer's defaults.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub render: Option<RenderDesc>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub textures: Vec<TextureDesc>,
    /// Procedural island terrains; each adds a mesh NAME (or tile meshes NAME.ROW.COL) and the
    /// textures NAME.color and NAME.normal.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub terrain: Vec<TerrainParams>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub meshes: Vec<MeshDesc>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub materials: Vec<MaterialDesc>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub objects: Vec<ObjectDesc>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gltf: Vec<GltfDesc>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lights: Vec<LightDesc>,
    /// `[[emitters]]`: particle emitters, every key of [`crate::scene::Emitter`] optional
    /// (absent keys keep its defaults).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub emitters: Vec<EmitterDesc>,
    /// `[[water_decals]]`: foam and oil on the sea, every key of [`crate::scene::WaterDecal`]
    /// optional.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub water_decals: Vec<WaterDecalDesc>,
    /// `[grade]`: colour grading by time of day.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grade: Option<GradeDesc>,
}

/// One `[[emitters]]` table: the keys of [`crate::scene::Emitter`], each optional.
pub type EmitterDesc = crate::schema::Overrides<crate::scene::Emitter>;

/// One `[[water_decals]]` table: the keys of [`crate::scene::WaterDecal`], each optional.
pub type WaterDecalDesc = crate::schema::Overrides<crate::scene::WaterDecal>;

/// `[grade]`: `looks` names a look schedule file (keyframes by hour, see
/// [`crate::post::grade::LookSchedule`]) or `look` a single look file, relative to the scene
/// file; the renderer grades each frame with the look of the sun's hour.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GradeDesc {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub looks: Option<PathBuf>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub look: Option<PathBuf>,
}

/// `[sun]`: see [`Sun`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SunDesc {
    pub time_of_day: f32,
    pub hours_per_second: f32,
    pub azimuth_deg: f32,
    pub max_elevation_deg: f32,
    pub intensity: f32,
}

impl Default for SunDesc {
    fn default() -> Self {
        let s = Sun::default();
        SunDesc {
            time_of_day: s.time_of_day,
            hours_per_second: s.hours_per_second,
            azimuth_deg: s.azimuth_deg,
            max_elevation_deg: s.max_elevation_deg,
            intensity: s.intensity,
        }
    }
}

/// One key of the camera flight.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KeyDesc {
    #[serde(deserialize_with = "crate::schema::fixed::array")]
    pub position: [f32; 3],
    #[serde(deserialize_with = "crate::schema::fixed::array")]
    pub target: [f32; 3],
}

/// `[camera]`: optics and a looping flight through `keys` in `duration` seconds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraDesc {
    pub fov_y_deg: f32,
    pub near: f32,
    pub far: f32,
    /// The nominal frame rate (see [`Camera::fps`]); absent: 30.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fps: Option<f32>,
    pub duration: f32,
    pub keys: Vec<KeyDesc>,
}

impl Default for CameraDesc {
    fn default() -> Self {
        let c = Camera::default();
        CameraDesc {
            fov_y_deg: c.fov_y_deg,
            near: c.near,
            far: c.far,
            fps: None,
            duration: c.path.duration,
            keys: c
                .path
                .keys
                .iter()
                .map(|k| KeyDesc {
                    position: k.position.into(),
                    target: k.target.into(),
                })
                .collect(),
        }
    }
}

/// `[sea]`: see [`Sea`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SeaDesc {
    pub enabled: bool,
    pub level: f32,
    #[serde(deserialize_with = "crate::schema::fixed::array")]
    pub color: [f32; 3],
}

impl Default for SeaDesc {
    fn default() -> Self {
        let s = Sea::default();
        SeaDesc {
            enabled: s.enabled,
            level: s.level,
            color: s.color,
        }
    }
}

/// `[[textures]]`: a procedural texture (`procedural = "wood"`, with `size` and `seed`) or an
/// image file (`path = "bricks.png"`, relative to the scene file, `srgb` true for colour).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TextureDesc {
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub procedural: Option<TextureKind>,
    #[serde(default = "default_tex_size")]
    pub size: u32,
    #[serde(default = "default_seed")]
    pub seed: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub srgb: Option<bool>,
}

fn default_tex_size() -> u32 {
    256
}
fn default_seed() -> u32 {
    1
}

/// `box = { size = [x, y, z] }`: a box centred on the origin with full side lengths `size`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxDesc {
    #[serde(deserialize_with = "crate::schema::fixed::array")]
    pub size: [f32; 3],
}

/// `plane = { size, subdivisions }`: a square in xz facing +y.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneDesc {
    pub size: f32,
    #[serde(default = "one")]
    pub subdivisions: u32,
}

fn one() -> u32 {
    1
}

/// `sphere = { radius, segments, rings }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereDesc {
    pub radius: f32,
    #[serde(default = "default_segments")]
    pub segments: u32,
    #[serde(default = "default_rings")]
    pub rings: u32,
}

fn default_segments() -> u32 {
    16
}
fn default_rings() -> u32 {
    8
}

/// `cylinder = { radius, height, segments, top_radius }`: along +y from 0 to `height`;
/// `top_radius` (default `radius`) makes a tapered cylinder or, at 0, a cone.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CylinderDesc {
    pub radius: f32,
    pub height: f32,
    #[serde(default = "default_segments")]
    pub segments: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub top_radius: Option<f32>,
}

/// `[[meshes]]`: exactly one shape (`box`, `plane`, `sphere`, `cylinder`, `rock`,
/// `palm_trunk`, `palm_fronds`, `hull`) or `parts`, a list of shapes each with its own
/// transform, merged into one mesh. A transform on the mesh itself is applied to its vertices.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshDesc {
    /// Required for `[[meshes]]`, ignored inside `parts`.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub name: String,
    #[serde(rename = "box", default, skip_serializing_if = "Option::is_none")]
    pub cuboid: Option<BoxDesc>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plane: Option<PlaneDesc>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sphere: Option<SphereDesc>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cylinder: Option<CylinderDesc>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rock: Option<RockParams>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub palm_trunk: Option<PalmTrunkParams>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub palm_fronds: Option<PalmFrondParams>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hull: Option<HullParams>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub parts: Vec<MeshDesc>,
    #[serde(default, skip_serializing_if = "is_default")]
    #[serde(deserialize_with = "crate::schema::fixed::array")]
    pub translation: [f32; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::schema::fixed::option")]
    pub rotation_deg: Option<[f32; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::schema::fixed::option")]
    pub rotation: Option<[f32; 4]>,
    #[serde(default, skip_serializing_if = "is_unit_scale")]
    pub scale: Scale,
}

pub(super) fn is_unit_scale(s: &Scale) -> bool {
    s.vec() == Vec3::ONE
}

/// `[[materials]]`: see [`Material`]. Textures are referenced by name or index.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MaterialDesc {
    pub name: String,
    pub model: ShadingModel,
    /// Linear RGB or RGBA.
    pub base_color: Vec<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub base_color_texture: Option<Ref>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub normal_texture: Option<Ref>,
    pub normal_scale: f32,
    pub roughness: f32,
    pub metallic: f32,
    pub f0: f32,
    pub translucency: f32,
    pub wrap: f32,
    #[serde(deserialize_with = "crate::schema::fixed::array")]
    pub emissive: [f32; 3],
    pub double_sided: bool,
    /// Frost amount of everything with this material, [0, 1] (see [`crate::frozen`]).
    #[serde(skip_serializing_if = "is_default")]
    pub frozen: f32,
    /// `"opaque"`, `"mask"` (cut out below `alpha_cutoff`), `"alpha"` (blended, sorted) or
    /// `"additive"`.
    #[serde(skip_serializing_if = "is_default")]
    pub blend: Blend,
    /// Multiplies the base colour's alpha, [0, 1].
    #[serde(skip_serializing_if = "is_one")]
    pub opacity: f32,
    /// `blend = "mask"`: fragments with alpha below this are cut, [0, 1].
    #[serde(skip_serializing_if = "is_half")]
    pub alpha_cutoff: f32,
}

fn is_one(v: &f32) -> bool {
    *v == 1.0
}

fn is_half(v: &f32) -> bool {
    *v == 0.5
}

impl Default for MaterialDesc {
    fn default() -> Self {
        let m = Material::default();
        MaterialDesc {
            name: String::new(),
            model: m.model,
            base_color: m.base_color.to_vec(),
            base_color_texture: None,
            normal_texture: None,
            normal_scale: m.normal_scale,
            roughness: m.roughness,
            metallic: m.metallic,
            f0: m.f0,
            translucency: m.translucency,
            wrap: m.wrap,
            emissive: m.emissive,
            double_sided: m.double_sided,
            frozen: m.frozen,
            blend: m.blend,
            opacity: m.opacity,
            alpha_cutoff: m.alpha_cutoff,
        }
    }
}

/// `animation = { kind = "...", ... }` on an object or light. Angles are in degrees.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum AnimDesc {
    /// Spin about `axis` (object space) at `speed_deg` degrees per second.
    Spin {
        #[serde(deserialize_with = "crate::schema::fixed::array")]
        axis: [f32; 3],
        speed_deg: f32,
    },
    /// angle = amplitude_deg · sin(2π t / period + phase_deg).
    Swing {
        #[serde(deserialize_with = "crate::schema::fixed::array")]
        axis: [f32; 3],
        amplitude_deg: f32,
        period: f32,
        #[serde(default)]
        phase_deg: f32,
    },
    /// y += amplitude · sin(2π t / period + phase_deg).
    Bob {
        amplitude: f32,
        period: f32,
        #[serde(default)]
        phase_deg: f32,
    },
    /// A closed Catmull-Rom loop through world offsets `points` in `duration` seconds.
    Path {
        #[serde(deserialize_with = "crate::schema::fixed::vec")]
        points: Vec<[f32; 3]>,
        duration: f32,
        #[serde(default = "yes")]
        face: bool,
    },
}

/// `[[objects]]`: a mesh with a material, placed and animated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectDesc {
    pub name: String,
    pub mesh: Ref,
    pub material: Ref,
    #[serde(default)]
    #[serde(deserialize_with = "crate::schema::fixed::array")]
    pub translation: [f32; 3],
    /// Euler angles in degrees, applied yaw (y), pitch (x), roll (z).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::schema::fixed::option")]
    pub rotation_deg: Option<[f32; 3]>,
    /// A quaternion `[x, y, z, w]` (normalised on load). Give this or `rotation_deg`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::schema::fixed::option")]
    pub rotation: Option<[f32; 4]>,
    #[serde(default, skip_serializing_if = "is_unit_scale")]
    pub scale: Scale,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub animation: Option<AnimDesc>,
    /// An object earlier in the file (by name or index).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parent: Option<Ref>,
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub cast_shadows: bool,
    #[serde(default, skip_serializing_if = "is_default")]
    pub first_person: bool,
    /// The frost layer (see [`crate::frozen`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frost: Option<FrostDesc>,
    /// Ride the waves (see [`crate::scene::Floating`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floating: Option<FloatingDesc>,
    /// `"drawn"` (default), `"hidden"` or `"only"`: see [`crate::scene::InReflection`].
    #[serde(default, skip_serializing_if = "is_default")]
    pub in_reflection: crate::scene::InReflection,
}

/// `floating = { half_extents = [x, z], draft, tilt }`: the renderer places the object on the
/// plane that best fits its footprint on the simulated water, see [`crate::scene::Floating`].
/// `half_extents` are along the object's local x and z; `draft` is how far the origin sits
/// below the water plane (negative: above); `tilt` in [0, 1].
///
/// `floating = { mode = "dynamic", mass, half_extents = [x, y, z], centre, centre_of_mass,
/// drag = { linear, quadratic, angular }, follow = "animation" | "free", release }`: a
/// buoyant box simulated on the water instead ([`crate::scene::Buoyant`]); `draft` and `tilt`
/// are then not given.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FloatingDesc {
    /// `"kinematic"` (default) or `"dynamic"`.
    #[serde(default, skip_serializing_if = "is_default")]
    pub mode: FloatMode,
    /// Two values `[x, z]` (kinematic) or three `[x, y, z]` (dynamic).
    pub half_extents: Vec<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub draft: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tilt: Option<f32>,
    /// Dynamic: kg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f32>,
    /// Dynamic: the box's centre in the object's frame (default the origin).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre: Option<[f32; 3]>,
    /// Dynamic: the centre of mass relative to the box's centre (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre_of_mass: Option<[f32; 3]>,
    /// Dynamic: drag coefficients (defaults [`seafrost_ocean::Drag::default`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag: Option<DragDesc>,
    /// Dynamic: `"animation"` (default) or `"free"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub follow: Option<crate::scene::Follow>,
    /// Dynamic, free: the scene time it is let go, seconds (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub release: Option<f32>,
}

/// See [`FloatingDesc::mode`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FloatMode {
    #[default]
    Kinematic,
    Dynamic,
}

/// `drag = { linear, quadratic, angular }` of a dynamic floating object (1/s, 1/m, 1/s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragDesc {
    #[serde(default = "drag_linear")]
    pub linear: f32,
    #[serde(default = "drag_quadratic")]
    pub quadratic: f32,
    #[serde(default = "drag_angular")]
    pub angular: f32,
}

fn drag_linear() -> f32 {
    seafrost_ocean::Drag::default().linear
}
fn drag_quadratic() -> f32 {
    seafrost_ocean::Drag::default().quadratic
}
fn drag_angular() -> f32 {
    seafrost_ocean::Drag::default().angular
}

impl FloatingDesc {
    /// A kinematic float: footprint `[x, z]`, draft and tilt.
    pub fn kinematic(half_extents: [f32; 2], draft: f32, tilt: f32) -> FloatingDesc {
        FloatingDesc {
            mode: FloatMode::Kinematic,
            half_extents: half_extents.to_vec(),
            draft: Some(draft),
            tilt: Some(tilt),
            mass: None,
            centre: None,
            centre_of_mass: None,
            drag: None,
            follow: None,
            release: None,
        }
    }

    /// A dynamic float: a box of `half_extents` and `mass` (the rest at its defaults).
    pub fn dynamic(half_extents: [f32; 3], mass: f32) -> FloatingDesc {
        FloatingDesc {
            mode: FloatMode::Dynamic,
            half_extents: half_extents.to_vec(),
            mass: Some(mass),
            draft: None,
            tilt: None,
            ..FloatingDesc::kinematic([1.0; 2], 0.0, 1.0)
        }
    }
}

/// `frost = { amount, snow_space, schedule = { mode, start, duration, hold } }` on an object:
/// the frozen-surface layer, see [`crate::frozen::Frost`]. `snow_space` is `world` (default)
/// or `object`; `mode` is `freeze`, `thaw` or `loop`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrostDesc {
    pub amount: f32,
    #[serde(default)]
    pub snow_space: crate::frozen::SnowSpace,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub schedule: Option<ScheduleDesc>,
}

/// A freeze schedule, see [`crate::frozen::FreezeSchedule`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScheduleDesc {
    pub mode: crate::frozen::FreezeMode,
    pub start: f32,
    pub duration: f32,
    pub hold: f32,
}

impl Default for ScheduleDesc {
    fn default() -> Self {
        let s = crate::frozen::FreezeSchedule::default();
        ScheduleDesc {
            mode: s.mode,
            start: s.start,
            duration: s.duration,
            hold: s.hold,
        }
    }
}

impl ObjectDesc {
    pub fn new(name: &str, mesh: &str, material: &str, translation: [f32; 3]) -> ObjectDesc {
        ObjectDesc {
            name: name.into(),
            mesh: mesh.into(),
            material: material.into(),
            translation,
            rotation_deg: None,
            rotation: None,
            scale: Scale::default(),
            animation: None,
            parent: None,
            cast_shadows: true,
            first_person: false,
            frost: None,
            floating: None,
            in_reflection: crate::scene::InReflection::Drawn,
        }
    }
}

/// `[[gltf]]`: import a glTF file. Objects are named `NAME/node`, where NAME defaults to
/// the file stem. `parent` attaches the imported root objects to an object of this file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GltfDesc {
    /// Relative to the scene file.
    pub path: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(default)]
    #[serde(deserialize_with = "crate::schema::fixed::array")]
    pub translation: [f32; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::schema::fixed::option")]
    pub rotation_deg: Option<[f32; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "crate::schema::fixed::option")]
    pub rotation: Option<[f32; 4]>,
    #[serde(default, skip_serializing_if = "is_unit_scale")]
    pub scale: Scale,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parent: Option<Ref>,
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub cast_shadows: bool,
    /// The frost layer on every imported object (see [`crate::frozen`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frost: Option<FrostDesc>,
}

/// `[[lights]]`: a point light, see [`PointLight`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightDesc {
    #[serde(default)]
    pub name: String,
    #[serde(deserialize_with = "crate::schema::fixed::array")]
    pub position: [f32; 3],
    #[serde(default = "warm")]
    #[serde(deserialize_with = "crate::schema::fixed::array")]
    pub color: [f32; 3],
    pub intensity: f32,
    pub radius: f32,
    #[serde(default, skip_serializing_if = "is_default")]
    pub cast_shadows: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parent: Option<Ref>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub animation: Option<AnimDesc>,
}

fn warm() -> [f32; 3] {
    PointLight::default().color
}
