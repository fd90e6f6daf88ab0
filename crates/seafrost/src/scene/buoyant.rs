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
