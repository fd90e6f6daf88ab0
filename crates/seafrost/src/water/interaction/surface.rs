//! The water surface the physics samples: the waves (FFT frame or sum of sines) plus the
//! interaction field's CPU twin, composed by `seafrost_ocean::Disturbed` (heights add, normals
//! tilt by the field's slope). Floating objects, the spray and the waterline camera all read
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

/// The water surface of one instant for physics queries: the waves and the wave field (None:
/// flat, or no field).
pub struct WaterNow<'a> {
    pub waves: Waves<'a>,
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
        WaterNow { waves, field }
    }
}

impl WaterSurface for WaterNow<'_> {
    fn sample(&self, x: f32, z: f32) -> SurfaceSample {
        match self.field {
            Some(f) => seafrost_ocean::Disturbed {
                base: &self.waves,
                field: f,
            }
            .sample(x, z),
            None => self.waves.sample(x, z),
        }
    }
}
