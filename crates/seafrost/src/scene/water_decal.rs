//! A water decal (`[[water_decals]]` in a scene file): a patch of foam or an oil slick lying
//! on the sea, plain CPU data. `crate::water::decals` draws the decals of a frame into a
//! world-space map around the camera that the water's shading reads. The seed lists "special
//! animated water decal geometry" among its things for the future; what these decals do is
//! described there.

/// What a decal puts on the water.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DecalKind {
    /// Foam, lit and broken up like the water's own wave and shore foam: trails, patches
    /// around rocks and hulls.
    #[default]
    Foam,
    /// A thin film of oil: a darker sea and an iridescent (thin-film) tint on its reflection.
    Oil,
}

crate::settings_choice!(DecalKind { Foam = "foam", Oil = "oil" });

crate::settings_struct! {
    /// One decal: a rounded rectangle (foam) or an ellipse (oil) of `size` at `position`,
    /// turned by `rotation_deg`, drifting at `velocity` and growing by `growth` from `start`
    /// for `lifetime` s, fading in and out over `fade` s.
    #[derive(Clone, Debug, PartialEq)]
    pub struct WaterDecal in "water_decals" {
        /// Foam or oil.
        pub kind: DecalKind = DecalKind::Foam => "kind";
        /// Centre at `start`, world x and z (m).
        pub position: [f32; 2] = [0.0, 0.0] => "position x, z (m)", range(-1e5, 1e5);
        /// Width (along the decal's x) and length (along its z), m.
        pub size: [f32; 2] = [4.0, 4.0] => "size (m)", range(0.1, 2000.0);
        /// Turn about the vertical, degrees, from +x toward +z.
        pub rotation_deg: f32 = 0.0 => "rotation (°)", range(-360.0, 360.0);
        /// Drift, world x and z (m/s).
        pub velocity: [f32; 2] = [0.0, 0.0] => "drift (m/s)", range(-100.0, 100.0);
        /// Widening and lengthening (m/s each), as foam and slicks spread.
        pub growth: f32 = 0.0 => "growth (m/s)", range(0.0, 100.0);
        /// Scene time it appears, s.
        pub start: f32 = 0.0 => "start (s)", range(0.0, 1e6);
        /// Seconds it lasts after `start`; 0: for ever.
        pub lifetime: f32 = 0.0 => "lifetime (s)", range(0.0, 1e6);
        /// Seconds of fading in after `start` and out before the end.
        pub fade: f32 = 1.0 => "fade (s)", range(0.0, 1e4);
        /// Foam amount or oil thickness at the centre, 0..=1.
        pub strength: f32 = 1.0 => "strength", range(0.0, 1.0);
        /// The soft edge, a fraction of the half size (0: a hard edge).
        pub softness: f32 = 0.35 => "softness", range(0.0, 1.0);
    }
}

/// Most water decals in a scene.
pub const MAX_WATER_DECALS: usize = 256;

impl WaterDecal {
    /// Whether it is on the water at scene time `t`.
    pub fn alive(&self, t: f32) -> bool {
        t >= self.start && (self.lifetime <= 0.0 || t <= self.start + self.lifetime)
    }
}
