//! The scene: what is drawn, lit and animated.
//!
//! A [`Scene`] is plain CPU data. It is built in code ([`island`](crate::scene_file::island::island)), read from a TOML
//! scene file ([`file`]) or imported from glTF 2.0 ([`gltf_import`]), and handed to the
//! renderer, which uploads it once and then asks it each frame where things are
//! ([`Scene::object_transform`], [`Scene::camera_at`], [`Scene::skin_matrices`]).
//!
//! Everything moves every frame: no lighting is baked. All lengths are metres, y is up, and the
//! sea level is y = 0.

pub mod animation;
pub mod buoyant;
pub mod emitter;
pub mod frost;
pub mod gltf_export;
pub mod gltf_import;
mod gltf_parse;
mod gltf_place;
mod gltf_uri;
pub mod mesh;
pub mod noise;
pub mod procedural;
pub mod props;
pub mod terrain;
pub mod water_decal;

pub use animation::{Animation, CameraKey, CameraPath};
pub use buoyant::{Buoyant, Follow};
pub use emitter::Emitter;
pub use mesh::{Aabb, MeshData};
pub use water_decal::{DecalKind, WaterDecal};

use glam::{Mat4, Quat, Vec3};

/// Errors from building or loading a scene. Messages say where and what is wrong.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// A scene file that does not parse or whose values are out of range.
    /// `line` and `column` are 1-based.
    #[error("{path}:{line}:{column}: {message}")]
    Parse {
        path: String,
        line: usize,
        column: usize,
        message: String,
    },
    /// A file that could not be read.
    /// The cause is part of the message, and not also a `source()`, so that a chain of
    /// causes prints it once.
    #[error("{path}: {error}")]
    Io { path: String, error: std::io::Error },
    /// A glTF file that is missing, corrupt, or uses something we do not support.
    #[error("{path}: {message}")]
    Gltf { path: String, message: String },
    /// A scene that is inconsistent (an index out of range, an empty mesh, ...).
    #[error("invalid scene: {0}")]
    Invalid(String),
}

/// A translation, rotation and scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    pub translation: Vec3,
    pub rotation: Quat,
    pub scale: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            translation: Vec3::ZERO,
            rotation: Quat::IDENTITY,
            scale: Vec3::ONE,
        }
    }
}

impl Transform {
    /// `m` as a transform, when it is one: no shear (within 1e-4 of its largest entry) and
    /// finite. `None` when it is not, and vertices must be transformed by `m` instead.
    pub fn from_matrix(m: glam::Mat4) -> Option<Transform> {
        let (s, r, t) = m.to_scale_rotation_translation();
        let back = glam::Mat4::from_scale_rotation_translation(s, r, t);
        let largest = m
            .abs()
            .to_cols_array()
            .iter()
            .fold(0.0f32, |a, &b| a.max(b));
        (back.abs_diff_eq(m, 1e-4 * (1.0 + largest)) && s.is_finite() && r.is_finite()).then_some(
            Transform {
                translation: t,
                rotation: r,
                scale: s,
            },
        )
    }

    pub fn from_translation(t: Vec3) -> Self {
        Transform {
            translation: t,
            ..Default::default()
        }
    }
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }
}

/// An RGBA8 image, uploaded as a texture. `srgb` is true for colour data (base colour) and
/// false for data (normal maps).
#[derive(Clone, Debug)]
pub struct TextureData {
    pub name: String,
    pub width: u32,
    pub height: u32,
    /// `width * height * 4` bytes, row-major, top row first.
    pub rgba8: Vec<u8>,
    pub srgb: bool,
}

/// How a material turns light into colour. Each material picks one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ShadingModel {
    /// Blinn-Phong: Lambert diffuse plus a normalised (n+8)/8π Blinn specular lobe.
    BlinnPhong,
    /// Physically based: Lambert diffuse, GGX distribution, Smith height-correlated
    /// visibility, Schlick fresnel (Karis 2013, "Real Shading in Unreal Engine 4").
    #[default]
    Ggx,
    /// Thin surfaces and foliage: wrap lighting plus back-lit translucency.
    Foliage,
}

/// How a material's fragments combine with what is behind them (glTF's `alphaMode`, plus
/// additive). See `scene_pass::transparent` for how blended surfaces are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Blend {
    /// Written to depth, lit in `scene.opaque`.
    #[default]
    Opaque,
    /// Opaque where the base colour's alpha (texture × factor × opacity) is at least
    /// [`Material::alpha_cutoff`], absent elsewhere (glTF `MASK`): foliage cards, fences.
    Mask,
    /// Blended over the scene by its alpha, `c·α + dst·(1 − α)`, sorted back to front, no
    /// depth write (glTF `BLEND`).
    Alpha,
    /// Added to the scene, `c·α + dst`: glows, light shafts, where order does not matter.
    Additive,
}

impl Blend {
    /// Drawn by the transparent pass (blended), not the prepass and `scene.opaque`.
    pub fn is_blended(self) -> bool {
        matches!(self, Blend::Alpha | Blend::Additive)
    }
}

/// A surface description. Colours are linear RGB.
#[derive(Clone, Debug)]
pub struct Material {
    pub name: String,
    pub model: ShadingModel,
    /// Linear base colour (multiplied with the texture).
    pub base_color: [f32; 4],
    /// Index into [`Scene::textures`], sRGB.
    pub base_color_texture: Option<usize>,
    /// Index into [`Scene::textures`], tangent-space normal map (OpenGL convention, +y up).
    pub normal_texture: Option<usize>,
    /// Normal map strength, 1 = as authored.
    pub normal_scale: f32,
    /// GGX perceptual roughness in [0.02, 1]. Blinn-Phong derives its exponent from it.
    pub roughness: f32,
    /// Metalness in [0, 1] (GGX only).
    pub metallic: f32,
    /// Specular reflectance at normal incidence for dielectrics, usually 0.04.
    pub f0: f32,
    /// Foliage: how much light passes through, [0, 1].
    pub translucency: f32,
    /// Foliage: wrap lighting amount w in (N·L + w)/(1 + w), [0, 1].
    pub wrap: f32,
    /// Emitted radiance, linear, in the same units as light intensity.
    pub emissive: [f32; 3],
    /// Draw both faces (no back-face culling).
    pub double_sided: bool,
    /// Frost amount in [0, 1] of every object with this material (see [`crate::frozen`]);
    /// an object's own [`Object::frost`] can add to it.
    pub frozen: f32,
    /// How its fragments combine with the scene behind.
    pub blend: Blend,
    /// Multiplies the base colour's alpha, [0, 1].
    pub opacity: f32,
    /// [`Blend::Mask`]: fragments whose alpha is below this are discarded, [0, 1].
    pub alpha_cutoff: f32,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            name: "default".into(),
            model: ShadingModel::Ggx,
            base_color: [0.8, 0.8, 0.8, 1.0],
            base_color_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            roughness: 0.6,
            metallic: 0.0,
            f0: 0.04,
            translucency: 0.0,
            wrap: 0.0,
            emissive: [0.0; 3],
            double_sided: false,
            frozen: 0.0,
            blend: Blend::Opaque,
            opacity: 1.0,
            alpha_cutoff: 0.5,
        }
    }
}

/// One joint of a skin.
#[derive(Clone, Debug)]
pub struct Joint {
    pub name: String,
    /// Parent joint index within the same skin, or `None` for a root.
    pub parent: Option<usize>,
    /// Local rest transform relative to the parent (or to the object for a root).
    pub rest: Transform,
    /// Inverse bind matrix (object space to joint space at bind time).
    pub inverse_bind: Mat4,
}

/// A keyframed channel of a skin animation, linear (slerp for rotations) interpolation.
#[derive(Clone, Debug)]
pub struct JointChannel {
    pub joint: usize,
    pub times: Vec<f32>,
    pub values: ChannelValues,
}

#[derive(Clone, Debug)]
pub enum ChannelValues {
    Translation(Vec<Vec3>),
    Rotation(Vec<Quat>),
    Scale(Vec<Vec3>),
}

/// A looping skeletal animation.
#[derive(Clone, Debug, Default)]
pub struct SkinAnimation {
    pub name: String,
    /// Loop length in seconds.
    pub duration: f32,
    pub channels: Vec<JointChannel>,
}

/// A skeleton with an optional looping animation.
#[derive(Clone, Debug, Default)]
pub struct Skin {
    pub name: String,
    pub joints: Vec<Joint>,
    pub animation: Option<SkinAnimation>,
}

/// One drawable instance: a mesh with a material, a transform and how it moves.
#[derive(Clone, Debug)]
pub struct Object {
    pub name: String,
    /// Index into [`Scene::meshes`].
    pub mesh: usize,
    /// Index into [`Scene::materials`].
    pub material: usize,
    /// Placement at time 0 (before `animation`).
    pub transform: Transform,
    /// How the object moves over time; applied on top of `transform`.
    pub animation: Animation,
    /// Index into [`Scene::skins`] for skinned meshes (the mesh has joints and weights).
    pub skin: Option<usize>,
    pub cast_shadows: bool,
    /// Attached to the camera (a held lantern): `transform` is in view space, and motion blur
    /// masks it out.
    pub first_person: bool,
    /// Optional parent object: this object's matrix is parent * own.
    pub parent: Option<usize>,
    /// The frost layer: amount (the one switch), snow space, freeze schedule.
    pub frost: frost::Frost,
    /// Rides the waves: when the scene has water, the renderer places the object on the
    /// plane that best fits its footprint on the simulated surface (physics queries of
    /// `seafrost-ocean`, the same data the water is drawn from).
    pub floating: Option<Floating>,
    /// How the object appears in the water's planar reflection: drawn as usual, hidden, or
    /// only there (a cheaper stand-in, e.g. a coarse terrain for the tiles it replaces).
    pub in_reflection: InReflection,
}

/// See [`Object::in_reflection`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InReflection {
    /// In the main view and the reflection.
    #[default]
    Drawn,
    /// In the main view only.
    Hidden,
    /// In the reflection only (a reflection LOD): no main-view pass, no shadows.
    Only,
}

/// How an object floats (see [`Object::floating`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Floating {
    /// Half sizes (along the object's local x and z) of the footprint sampled on the water.
    pub half_extents: [f32; 2],
    /// How far the object's origin sits below the fitted water plane, metres.
    pub draft: f32,
    /// How much it tilts with the plane, 0 (stays upright) ..= 1 (follows fully).
    pub tilt: f32,
    /// Simulated instead of posed (`mode = "dynamic"`): a buoyant box moved by the water
    /// (`crate::water::float::bodies`). `half_extents` and `draft` are then the box's
    /// footprint and its waterline at rest, for the spray along its hull.
    pub dynamic: Option<Buoyant>,
}

impl Default for Object {
    fn default() -> Self {
        Object {
            name: String::new(),
            mesh: 0,
            material: 0,
            transform: Transform::default(),
            animation: Animation::None,
            skin: None,
            cast_shadows: true,
            first_person: false,
            parent: None,
            frost: frost::Frost::default(),
            floating: None,
            in_reflection: InReflection::Drawn,
        }
    }
}

/// A point light. Radiance falls off with inverse square, windowed to reach zero at `radius`
/// (Karis 2013): E = I / max(d², 0.01²) · saturate(1 − (d/r)⁴)².
#[derive(Clone, Debug)]
pub struct PointLight {
    pub name: String,
    pub position: Vec3,
    /// Linear colour.
    pub color: [f32; 3],
    /// Luminous intensity scale (candela-like units, same scale as the sun's illuminance).
    pub intensity: f32,
    /// Range in metres beyond which the light contributes nothing.
    pub radius: f32,
    pub cast_shadows: bool,
    /// Moves like an object does.
    pub animation: Animation,
    /// Optional object this light follows (a lamp on a moving boat).
    pub parent: Option<usize>,
}

impl Default for PointLight {
    fn default() -> Self {
        PointLight {
            name: String::new(),
            position: Vec3::ZERO,
            color: [1.0, 0.8, 0.6],
            intensity: 20.0,
            radius: 10.0,
            cast_shadows: false,
            animation: Animation::None,
            parent: None,
        }
    }
}

crate::settings_struct! {
    /// The sun, driven by a time of day (`[sun]` in a scene file; the viewer's "Sun" section).
    #[derive(Clone, Debug, PartialEq)]
    pub struct Sun in "sun" {
        /// Hour of day at t = 0.
        pub time_of_day: f32 = 15.0 => "time of day (h)", range(0.0, 24.0);
        /// Hours advanced per second of scene time (0 = fixed).
        pub hours_per_second: f32 = 0.0 => "hours per second", range(-100.0, 100.0);
        /// Compass direction (degrees from +z toward +x) of the sun at noon.
        pub azimuth_deg: f32 = 180.0 => "noon azimuth (°)", range(-360.0, 360.0);
        /// Highest elevation of the sun at noon, degrees.
        pub max_elevation_deg: f32 = 60.0 => "noon elevation (°)", range(0.0, 90.0);
        /// Illuminance scale of the sun at zenith.
        pub intensity: f32 = 10.0 => "intensity", range(0.0, 1e6), log(0.01);
    }
}

impl Sun {
    /// Hour of day at scene time `t` seconds.
    pub fn hour_at(&self, t: f32) -> f32 {
        (self.time_of_day + self.hours_per_second * t).rem_euclid(24.0)
    }

    /// Unit vector toward the sun at scene time `t`. The sun rises at 6 h in the east (+x... the
    /// azimuth rotates it), culminates at 12 h at `max_elevation_deg`, and sets at 18 h.
    pub fn direction_at(&self, t: f32) -> Vec3 {
        let h = self.hour_at(t);
        // Hour angle: 0 at noon, ±π at midnight.
        let ha = (h - 12.0) / 12.0 * std::f32::consts::PI;
        let max_el = self.max_elevation_deg.to_radians();
        // Circle tilted so that the top is at max elevation: elevation = asin(cos(ha)·sin(max)).
        let up = ha.cos() * max_el.sin();
        let east = -ha.sin();
        let south = ha.cos() * max_el.cos();
        let az = self.azimuth_deg.to_radians();
        // Local frame: "south" axis points toward the noon azimuth, "east" perpendicular.
        let fwd = Vec3::new(az.sin(), 0.0, az.cos());
        let right = Vec3::new(az.cos(), 0.0, -az.sin());
        (fwd * south + right * east + Vec3::Y * up).normalize()
    }
}

crate::settings_struct! {
    /// Camera optics and its path (`[camera]` in a scene file; its flight is `keys` and
    /// `duration` there). `far > near` is checked after the ranges.
    #[derive(Clone, Debug)]
    pub struct Camera in "camera" {
        /// Vertical field of view in degrees.
        pub fov_y_deg: f32 = 60.0 => "vertical fov (°)", range(1.0, 179.0);
        /// Near plane distance, metres (reversed-z depth keeps precision far away).
        pub near: f32 = 0.1 => "near plane (m)", range(0.001, 1000.0), log(0.001);
        /// Far plane distance, metres: the sky and the culling's reach.
        pub far: f32 = 2000.0 => "far plane (m)", range(0.01, 1e7), log(0.01);
        /// The frame rate the scene is made for: a viewer renders motion (blur, velocities,
        /// eye adaptation) over `1 / fps` seconds, as a game at that rate would.
        pub fps: f32 = 30.0 => "nominal fps", range(1.0, 240.0);
    }
    nested {
        /// The flight through keyframes.
        pub path: CameraPath = CameraPath::fixed(Vec3::new(0.0, 5.0, 20.0), Vec3::ZERO);
    }
}

/// A camera pose in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraPose {
    pub position: Vec3,
    pub target: Vec3,
    /// Roll about the view axis, radians.
    pub roll: f32,
}

impl CameraPose {
    /// World-to-view matrix (right-handed, looking down −z).
    pub fn view(&self) -> Mat4 {
        let fwd = (self.target - self.position).normalize_or(Vec3::NEG_Z);
        let mut up = if fwd.y.abs() > 0.999 {
            Vec3::Z
        } else {
            Vec3::Y
        };
        if self.roll != 0.0 {
            up = Quat::from_axis_angle(fwd, self.roll) * up;
        }
        Mat4::look_at_rh(self.position, self.position + fwd, up)
    }
}

/// The sea, a flat plane until the water work lands.
#[derive(Clone, Debug)]
pub struct Sea {
    pub enabled: bool,
    /// Height of the water plane.
    pub level: f32,
    /// Linear colour of the flat placeholder plane.
    pub color: [f32; 3],
}

impl Default for Sea {
    fn default() -> Self {
        Sea {
            enabled: true,
            level: 0.0,
            color: [0.02, 0.08, 0.12],
        }
    }
}

/// Everything the renderer draws.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    pub name: String,
    pub meshes: Vec<MeshData>,
    pub textures: Vec<TextureData>,
    pub materials: Vec<Material>,
    pub skins: Vec<Skin>,
    pub objects: Vec<Object>,
    pub point_lights: Vec<PointLight>,
    pub sun: Sun,
    pub camera: Camera,
    pub sea: Sea,
    /// The procedural terrains the scene's meshes were made from: their height functions
    /// are the sea floor the shore waves feel (`crate::water::shore`).
    pub terrains: Vec<terrain::TerrainParams>,
    /// Particle emitters (`crate::particles` simulates and draws them).
    pub emitters: Vec<Emitter>,
    /// Foam and oil lying on the sea (`crate::water::decals`).
    pub water_decals: Vec<WaterDecal>,
}

impl Scene {
    /// The vertices and indices of all the meshes.
    pub fn geometry_totals(&self) -> (u64, u64) {
        self.meshes.iter().fold((0, 0), |(v, i), m| {
            (v + m.positions.len() as u64, i + m.indices.len() as u64)
        })
    }

    /// Add a mesh and return its index.
    pub fn add_mesh(&mut self, m: MeshData) -> usize {
        self.meshes.push(m);
        self.meshes.len() - 1
    }
    /// Add a material and return its index.
    pub fn add_material(&mut self, m: Material) -> usize {
        self.materials.push(m);
        self.materials.len() - 1
    }
    /// Add an object and return its index.
    pub fn add_object(&mut self, o: Object) -> usize {
        self.objects.push(o);
        self.objects.len() - 1
    }

    /// Check that every index points at something and every mesh is drawable.
    pub fn validate(&self) -> Result<(), SceneError> {
        let mut total = (0, 0);
        for (i, m) in self.meshes.iter().enumerate() {
            m.validate()
                .map_err(|e| SceneError::Invalid(format!("mesh {i}: {e}")))?;
            let (v, n) = (m.positions.len() as u64, m.indices.len() as u64);
            crate::limits::check_geometry(v, n, total)
                .map_err(|e| SceneError::Invalid(format!("mesh {i} '{}': {e}", m.name)))?;
            total = (total.0 + v, total.1 + n);
        }
        for (i, t) in self.textures.iter().enumerate() {
            if t.width == 0 || t.height == 0 || t.rgba8.len() != (t.width * t.height * 4) as usize {
                return Err(SceneError::Invalid(format!(
                    "texture {i} '{}': {}x{} with {} bytes",
                    t.name,
                    t.width,
                    t.height,
                    t.rgba8.len()
                )));
            }
        }
        for (i, m) in self.materials.iter().enumerate() {
            for t in [m.base_color_texture, m.normal_texture]
                .into_iter()
                .flatten()
            {
                if t >= self.textures.len() {
                    return Err(SceneError::Invalid(format!(
                        "material {i} '{}' uses texture {t}, but there are {}",
                        m.name,
                        self.textures.len()
                    )));
                }
            }
            if !(0.0..=1.0).contains(&m.frozen) {
                return Err(SceneError::Invalid(format!(
                    "material {i} '{}': frozen = {} is out of range [0, 1]",
                    m.name, m.frozen
                )));
            }
        }
        for (i, o) in self.objects.iter().enumerate() {
            let bad = |what: &str| {
                Err(SceneError::Invalid(format!(
                    "object {i} '{}': {what}",
                    o.name
                )))
            };
            if o.mesh >= self.meshes.len() {
                return bad("mesh index out of range");
            }
            if o.material >= self.materials.len() {
                return bad("material index out of range");
            }
            if let Some(s) = o.skin {
                if s >= self.skins.len() {
                    return bad("skin index out of range");
                }
                if self.meshes[o.mesh].joints.is_none() {
                    return bad("has a skin but its mesh has no joints/weights");
                }
            }
            if let Some(p) = o.parent
                && p >= i
            {
                return bad("parent must come before the child");
            }
            if let Err(e) = o.frost.validate() {
                return bad(&e);
            }
        }
        for (i, l) in self.point_lights.iter().enumerate() {
            if let Some(p) = l.parent
                && p >= self.objects.len()
            {
                return Err(SceneError::Invalid(format!(
                    "light {i}: parent out of range"
                )));
            }
        }
        emitter::validate(&self.emitters).map_err(SceneError::Invalid)?;
        Ok(())
    }

    /// World matrix of object `i` at scene time `t` seconds (parents applied). First-person
    /// objects return their view-space matrix.
    pub fn object_transform(&self, i: usize, t: f32) -> Mat4 {
        let o = &self.objects[i];
        let own = o.animation.apply(o.transform.matrix(), t);
        match o.parent {
            Some(p) => self.object_transform(p, t) * own,
            None => own,
        }
    }

    /// World position of point light `i` at time `t`.
    pub fn light_position(&self, i: usize, t: f32) -> Vec3 {
        let l = &self.point_lights[i];
        let m = l.animation.apply(Mat4::from_translation(l.position), t);
        let m = match l.parent {
            Some(p) => self.object_transform(p, t) * m,
            None => m,
        };
        m.w_axis.truncate()
    }

    /// The camera pose at time `t`.
    pub fn camera_at(&self, t: f32) -> CameraPose {
        self.camera.path.eval(t)
    }

    /// Joint matrices (object space, `global * inverse_bind`) of skin `s` at time `t`.
    pub fn skin_matrices(&self, s: usize, t: f32) -> Vec<Mat4> {
        animation::skin_matrices(&self.skins[s], t)
    }
}
