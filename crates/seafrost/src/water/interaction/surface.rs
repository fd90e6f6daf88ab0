//! The water surface the physics samples: the waves (FFT frame or sum of sines), near the shore
//! faded and with the swell as drawn (`crate::water::shore::surface`), plus the interaction
//! field's CPU twin, composed by `seafrost_ocean::Disturbed` (heights add, normals tilt by the
//! field's slope). Floating objects, the spray and the waterline camera all read
//! it, so a body behind the boat rides the wake that is drawn.

use super::Snapshot;
use seafrost_ocean::{OceanFrame, SurfaceSample, WaterSurface};

/// The waves of one instant: the FFT frame or the sum of sines.
pub enum Waves<'a> {
    Fft(&'a OceanFrame),
    Sines(seafrost_ocean::SinesSurface<'a>),
}

impl WaterSurface for Waves<'_> {
    fn sample(&self, x: f32, z: f32) -> SurfaceSample {
        match self {
            Waves::Fft(f) => f.sample(x, z),
            Waves::Sines(s) => s.sample(x, z),
        }
    }
}

/// The shore's swell at one instant for physics queries: the waves, the hand-over depth and
/// the water's time (`crate::water::shore::surface::Shored`).
pub type ShoreAt<'a> = (&'a seafrost_ocean::shore::ShoreWaves, f32, f64);

/// The water surface of one instant for physics queries: the waves, near the shore faded and
/// with the swell as drawn (None: no shore field), and the wave field (None: flat, or no
/// field).
pub struct WaterNow<'a> {
    pub waves: Waves<'a>,
    pub shore: Option<ShoreAt<'a>>,
    pub field: Option<&'a Snapshot>,
}

impl<'a> WaterNow<'a> {
    /// The sum of sines when the water has one, else the FFT frame; plus the field.
    pub fn of(
        sines: Option<seafrost_ocean::SinesSurface<'a>>,
        fft: &'a OceanFrame,
        field: Option<&'a Snapshot>,
    ) -> WaterNow<'a> {
        let waves = match sines {
            Some(s) => Waves::Sines(s),
            None => Waves::Fft(fft),
        };
        WaterNow {
            waves,
            shore: None,
            field,
        }
    }

    /// The same near the shore as drawn there.
    pub fn with_shore(mut self, shore: Option<ShoreAt<'a>>) -> WaterNow<'a> {
        self.shore = shore;
        self
    }
}

impl WaterNow<'_> {
    /// `f` on the waves with the shore (if any) and the field (if any).
    fn with<R>(&self, f: impl FnOnce(&dyn WaterSurface) -> R) -> R {
        let shored;
        let base: &dyn WaterSurface = match self.shore {
            Some((shore, fft_depth, t)) => {
                shored = crate::water::shore::surface::Shored {
                    base: &self.waves,
                    shore,
                    fft_depth,
                    t,
                };
                &shored
            }
            None => &self.waves,
        };
        match self.field {
            Some(field) => f(&seafrost_ocean::Disturbed { base, field }),
            None => f(base),
        }
    }
}

impl WaterSurface for WaterNow<'_> {
    fn sample(&self, x: f32, z: f32) -> SurfaceSample {
        self.with(|w| w.sample(x, z))
    }

    fn height_at(&self, x: f32, z: f32) -> f32 {
        self.with(|w| w.height_at(x, z))
    }
}
