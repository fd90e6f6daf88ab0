//! Dynamic floating objects (issue 14 part 2): the description of a buoyant box the renderer
//! simulates on the water (`crate::water::float::bodies`) with `seafrost_ocean`'s
//! [`seafrost_ocean::FloatingBody`], instead of posing it on the best-fit plane.

/// Water density the scene's bodies float in, kg/m³ (sea water; `BuoyancyParams::default`).
pub const WATER_DENSITY: f32 = 1025.0;

/// What moves a dynamic body horizontally.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Follow {
    /// Its horizontal position and heading are the object's animated ones (its path, or its
    /// fixed place: a mooring); heave, pitch and roll are simulated.
    #[default]
    Animation,
    /// All six degrees of freedom are simulated, from the object's pose at its release.
    Free,
}

/// A buoyant box (see [`crate::scene::Floating::dynamic`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Buoyant {
    /// Half sizes of the box along the object's local axes, metres (times the object's scale).
    pub half_extents: [f32; 3],
    /// The box's centre in the object's frame.
    pub centre: [f32; 3],
    /// The centre of mass relative to the box's centre, along its axes (inside the box).
    pub centre_of_mass: [f32; 3],
    /// kg: less than the box's displacement `ρ · 8 x y z`, or it sinks.
    pub mass: f32,
    pub drag: seafrost_ocean::Drag,
    pub follow: Follow,
    /// [`Follow::Free`]: the scene time it is let go; before it, it holds its animated pose.
    pub release: f32,
}

impl Buoyant {
    /// The wooden crate the viewer drops and the tests float: [`CRATE_HALF_EXTENTS`] of
    /// [`CRATE_MASS`], its centre of mass at its middle, the default drag. It floats 0.2 m deep,
    /// upright (its metacentre 0.69 m above its bottom, its centre of mass 0.3 m); a cube of this
    /// density would float tilted, one of several ways, and two runs need not agree on which.
    pub fn crate_box(follow: Follow, release: f32) -> Buoyant {
        Buoyant {
            half_extents: CRATE_HALF_EXTENTS,
            centre: [0.0; 3],
            centre_of_mass: [0.0; 3],
            mass: CRATE_MASS,
            drag: seafrost_ocean::Drag::default(),
            follow,
            release,
        }
    }

    /// How deep the box floats at rest on a calm sea, `m / (ρ · 4 x z)`, metres (unscaled).
    pub fn equilibrium_draft(&self) -> f32 {
        let [x, _, z] = self.half_extents;
        self.mass / (WATER_DENSITY * 4.0 * x * z)
    }

    /// The waterline at rest in the object's frame: the box's bottom plus its draft.
    pub fn waterline(&self) -> f32 {
        self.centre[1] - self.half_extents[1] + self.equilibrium_draft()
    }
}

/// The crate [`add_dropped_crate`] drops: 1.2 m × 0.6 m × 1.2 m of 300 kg (it floats 0.2 m
/// deep, upright: flat enough to have one way to float).
pub const CRATE_HALF_EXTENTS: [f32; 3] = [0.6, 0.3, 0.6];
/// See [`CRATE_HALF_EXTENTS`].
pub const CRATE_MASS: f32 = 300.0;

/// Add a wooden crate to `scene` (a box mesh, a wood material, a free dynamic object) whose
/// centre is at `centre` turned `yaw` radians about the vertical, held there until scene time
/// `release` and then let fall (the viewer's "drop a crate"). Returns the object's index.
pub fn add_dropped_crate(
    scene: &mut crate::scene::Scene,
    centre: glam::Vec3,
    yaw: f32,
    release: f32,
) -> usize {
    let n = scene
        .objects
        .iter()
        .filter(|o| o.name.starts_with("dropped_crate."))
        .count();
    let mesh = scene.meshes.len();
    scene.meshes.push(crate::scene::MeshData::cuboid(
        &format!("dropped_crate.{n}"),
        glam::Vec3::from(CRATE_HALF_EXTENTS),
    ));
    let material = scene.materials.len();
    scene.materials.push(crate::scene::Material {
        name: format!("dropped_crate.{n}"),
        base_color: [0.45, 0.3, 0.16, 1.0],
        roughness: 0.8,
        ..Default::default()
    });
    let b = Buoyant::crate_box(Follow::Free, release.max(0.0));
    let mut o = crate::scene::Object {
        name: format!("dropped_crate.{n}"),
        mesh,
        material,
        ..Default::default()
    };
    o.transform.translation = centre;
    o.transform.rotation = glam::Quat::from_rotation_y(yaw);
    o.floating = Some(crate::scene::Floating {
        half_extents: [b.half_extents[0], b.half_extents[2]],
        draft: b.waterline(),
        tilt: 1.0,
        dynamic: Some(b),
    });
    scene.objects.push(o);
    scene.objects.len() - 1
}
