//! Underwater (seed: "Underwater light-scattering", "Underwater god-rays", "Camera and water
//! surface intersection").
//!
//! * [`medium`]: the water as a participating medium (absorption, in-scattering, the light's
//!   falloff with depth) and its CPU twin; the same model is used by the surface seen from
//!   above (the water shader) and by `water.underwater`, so the two views agree at the surface.
//! * `water.underwater` ([`pass`]): a full-screen pass after the water surface. For each pixel
//!   it decides on which side of the *animated* water the pixel's point on the near plane
//!   lies (the per-pixel waterline, with the displacement the surface itself uses), applies
//!   the medium from the near plane to what the pixel sees when that point is in the water,
//!   and draws a thin meniscus along the waterline.
//! * `water.god_rays` ([`god_rays`]): the seed's god rays, the procedural caustics projected
//!   along the refracted sun direction onto planes in front of the camera, at reduced size,
//!   added to the frame; the sun's shadow map cuts shafts behind underwater occluders.
//! * `post.lens_water` (`water/lens_water`): drops running down the lens after the camera
//!   leaves the water, and a subtle distortion while inside.
//!
//! All three are skipped (and run on 0 frames) unless the camera is under or at the water
//! ([`crate::frame::WaterCamera`]).

pub mod god_rays;
pub mod medium;
pub mod pass;

pub use medium::Medium;

use glam::Vec3;

/// Which water: a Jerlov-style preset, the water settings' own absorption and deep colour, or
/// custom coefficients.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WaterType {
    /// `[render.water] absorption` as the extinction and its `scatter_color` as the in-scatter
    /// colour: what the surface has always shown from above.
    #[default]
    Scene,
    /// Clear open ocean (Jerlov type I): blue, tens of metres of visibility.
    ClearOcean,
    /// Coastal water (Jerlov coastal type 3): green, a few metres of visibility.
    Coastal,
    /// `absorption` and `scattering` below.
    Custom,
}

crate::settings_choice!(WaterType {
    Scene = "scene",
    ClearOcean = "clear_ocean",
    Coastal = "coastal",
    Custom = "custom",
});

crate::settings_struct! {
    /// Underwater settings (`[render.underwater]`): the medium, the waterline, god rays and the
    /// lens.
    #[derive(Clone, Debug, PartialEq)]
    pub struct UnderwaterSettings in "underwater" {
        /// The underwater passes (scattering, god rays, lens water) and the surface seen from
        /// below; off: the surface is drawn from above only.
        pub enabled: bool = true => "enabled";
        /// The medium: "scene" (the water's absorption and deep colour), "clear_ocean",
        /// "coastal" or "custom".
        pub water_type: WaterType = WaterType::Scene => "water type";
        /// Custom absorption `a` per metre, linear RGB (`water_type = "custom"`).
        pub absorption: [f32; 3] = [0.45, 0.07, 0.03] => "custom absorption (1/m)",
            range(0.0, 10.0), log(1e-4);
        /// Custom scattering `b` per metre, linear RGB (`water_type = "custom"`).
        pub scattering: [f32; 3] = [0.02, 0.03, 0.05] => "custom scattering (1/m)",
            range(0.0, 10.0), log(1e-4);
        /// Scale of the light's falloff with depth (× Kd), [0, 4]: 0 keeps the surface light at
        /// every depth.
        pub depth_darkening: f32 = 1.0 => "darkening with depth (× Kd)", range(0.0, 4.0);
        /// Width of the meniscus band along the waterline, pixels at 720 lines, [0, 32].
        pub meniscus_width: f32 = 3.0 => "meniscus width (px at 720p)", range(0.0, 32.0);
        /// How dark the meniscus is at its centre, [0, 1].
        pub meniscus_darkness: f32 = 0.6 => "meniscus darkness", range(0.0, 1.0);
        /// God rays under the water (`water.god_rays`).
        pub god_rays: bool = true => "god rays";
        /// Planes in front of the camera that the rays are projected into, 1..=64.
        pub god_ray_planes: u32 = 32 => "planes", range(1, 64);
        /// Multiplier of the added rays (1: the medium's own single scattering of the
        /// caustics' ridges, faint; the default exaggerates them, as games do), [0, 100].
        pub god_ray_intensity: f32 = 8.0 => "intensity", range(0.0, 100.0);
        /// Distance from the camera to the farthest plane (m), [1, 500].
        pub god_ray_distance: f32 = 15.0 => "reach (m)", range(1.0, 500.0);
        /// Resolution divisor of the rays' target, 1..=8 (the seed: 4).
        pub god_ray_downsample: u32 = 4 => "resolution divisor", range(1, 8);
        /// Drops and streaks on the lens after the camera leaves the water (`post.lens_water`).
        pub droplets: bool = true => "droplets";
        /// Seconds over which the drops fade after leaving the water, [0.1, 30].
        pub droplet_seconds: f32 = 3.0 => "droplets fade over (s)", range(0.1, 30.0);
        /// Strength of the drops' refraction, [0, 4].
        pub droplet_amount: f32 = 1.0 => "droplet strength", range(0.0, 4.0);
        /// Screen-space wobble while the camera is in the water, in uv units, [0, 0.05].
        pub distortion: f32 = 0.003 => "distortion inside", range(0.0, 0.05);
    }
}

impl crate::schema::Panel for UnderwaterSettings {
    const TITLE: &'static str = "Underwater";
    const ROWS: &'static [crate::schema::Row] = {
        use crate::schema::Row;
        &[
            Row::Keys(&[
                "enabled",
                "water_type",
                "absorption",
                "scattering",
                "depth_darkening",
            ]),
            Row::Keys(&["meniscus_width", "meniscus_darkness", "distortion"]),
            Row::Keys(&["god_rays"]),
            Row::When {
                key: "god_rays",
                on: true,
                rows: &[Row::Keys(&[
                    "god_ray_planes",
                    "god_ray_intensity",
                    "god_ray_distance",
                    "god_ray_downsample",
                ])],
            },
            Row::Keys(&["droplets"]),
            Row::When {
                key: "droplets",
                on: true,
                rows: &[Row::Keys(&["droplet_seconds", "droplet_amount"])],
            },
        ]
    };
}

impl UnderwaterSettings {
    /// The medium these settings describe; `scene` takes the water settings' absorption (as
    /// the extinction and the light's falloff) and deep colour.
    pub fn medium(&self, water: &crate::water::WaterSettings) -> Medium {
        let mut m = match self.water_type {
            WaterType::Scene => {
                let c = Vec3::from(water.absorption);
                Medium {
                    extinction: c,
                    inscatter: Vec3::from(water.scatter_color),
                    kd: c,
                }
            }
            // Jerlov type I: pure sea water's absorption (Smith & Baker 1981 at 650, 550 and
            // 450 nm) and little scattering.
            WaterType::ClearOcean => {
                Medium::from_ab(Vec3::new(0.35, 0.064, 0.016), Vec3::new(0.004, 0.012, 0.03))
            }
            // Coastal type 3: dissolved matter and chlorophyll absorb blue, particles scatter.
            WaterType::Coastal => {
                Medium::from_ab(Vec3::new(0.45, 0.12, 0.35), Vec3::new(0.15, 0.2, 0.18))
            }
            WaterType::Custom => {
                Medium::from_ab(Vec3::from(self.absorption), Vec3::from(self.scattering))
            }
        };
        m.kd *= self.depth_darkening;
        m
    }
}

/// The camera against the water, from the surface physics samples (`surface`, heights
/// relative to `sea_level`) and the view. `last_below` is the time the eye was last seen
/// below (the renderer's state, updated here); time going backwards forgets it.
pub fn water_camera(
    surface: &dyn seafrost_ocean::WaterSurface,
    sea_level: f32,
    view: &crate::frame::View,
    time: f32,
    last_below: &mut Option<f32>,
) -> crate::frame::WaterCamera {
    let p = view.position;
    let h = |x: f32, z: f32| sea_level + surface.height_at(x, z);
    let here = h(p.x, p.z);
    let below = p.y < here;
    // The near plane's corners: the waterline crosses the screen when they do not all lie on
    // one side of the surface (with 2 cm to spare for the surface's curvature between them).
    let inv = view.inv_view;
    let half_h = view.near * (view.fov_y_deg.to_radians() * 0.5).tan();
    let half_w = half_h * view.aspect;
    let mut above = 0;
    let mut under = 0;
    for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
        let c = inv.transform_point3(Vec3::new(sx * half_w, sy * half_h, -view.near));
        let d = c.y - h(c.x, c.z);
        if d < 0.02 {
            under += 1;
        }
        if d > -0.02 {
            above += 1;
        }
    }
    let at_surface = above > 0 && under > 0;
    if last_below.is_some_and(|t0| t0 > time) {
        *last_below = None;
    }
    if below {
        *last_below = Some(time);
    }
    crate::frame::WaterCamera {
        present: true,
        surface: here,
        below,
        at_surface,
        since_surfaced: if below {
            None
        } else {
            last_below.map(|t0| time - t0)
        },
    }
}
