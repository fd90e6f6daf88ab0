//! Fault injection for the reliability tests: `SEAFROST_FAULTS` makes a command meet, at a
//! frame of its choosing, what a driver, a window system or a user can do to it.
//!
//! A comma-separated list of `NAME@FRAME` or `NAME`. FRAME counts from 0: frames in `render`
//! and `bench` (warm-up included), redraws in the viewer (presented or not).
//!
//! | fault              | where           | what it does                                           |
//! |--------------------|-----------------|--------------------------------------------------------|
//! | `lose-device@N`    | render, bench, view | `wgpu::Device::destroy` before frame N: the device is lost as in a driver reset |
//! | `lose-surface@N`   | view            | the window's surface is dropped and re-made at frame N, as when the compositor reports it lost |
//! | `outdated@N`       | view            | the surface is treated as outdated at frame N (re-configured before the next frame) |
//! | `zero-size@N`      | view            | the window reads as 0×0 (as Windows reports a minimised window) for 30 redraws from N |
//! | `resize-storm`     | view            | every redraw asks the window system for another size, from 1×1 up |
//!
//! Nothing here runs unless the variable is set; an unknown or malformed entry is bad input
//! (exit 2). See `docs/RELIABILITY.md`, "Device loss and surfaces".

use crate::error::{CliError, CliResult};

/// The faults asked for, parsed from `SEAFROST_FAULTS`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Faults {
    pub lose_device_at: Option<u64>,
    pub lose_surface_at: Option<u64>,
    pub outdated_at: Option<u64>,
    pub zero_size_at: Option<u64>,
    pub resize_storm: bool,
}

/// Redraws for which `zero-size` holds the window at 0×0.
pub const ZERO_SIZE_REDRAWS: u64 = 30;

/// Redraws during which `resize-storm` asks for a new size each time; after them it asks for
/// the size the window started with.
pub const STORM_REDRAWS: u64 = 24;

/// The sizes a storm cycles through (physical pixels): degenerate, thin, odd and large.
const STORM_SIZES: [(u32, u32); 8] = [
    (1, 1),
    (333, 2),
    (2, 333),
    (1000, 700),
    (17, 19),
    (640, 1),
    (1279, 719),
    (8, 8),
];

/// The size a storm asks for at redraw `call`: `Some` while the storm lasts, then once the
/// window's first size.
pub fn storm_size(call: u64, first: (u32, u32)) -> Option<(u32, u32)> {
    match call {
        c if c < STORM_REDRAWS => Some(STORM_SIZES[(c % STORM_SIZES.len() as u64) as usize]),
        c if c == STORM_REDRAWS => Some(first),
        _ => None,
    }
}

impl Faults {
    pub fn from_env() -> CliResult<Faults> {
        match std::env::var("SEAFROST_FAULTS") {
            Ok(v) => Faults::parse(&v),
            Err(std::env::VarError::NotPresent) => Ok(Faults::default()),
            Err(e) => Err(CliError::input_msg(format!("SEAFROST_FAULTS: {e}"))),
        }
    }

    pub fn parse(text: &str) -> CliResult<Faults> {
        let mut f = Faults::default();
        for entry in text.split(',').map(str::trim).filter(|e| !e.is_empty()) {
            let bad = |why: &str| CliError::input_msg(format!("SEAFROST_FAULTS: '{entry}': {why}"));
            let (name, at) = match entry.split_once('@') {
                Some((n, a)) => {
                    let frame = a
                        .parse::<u64>()
                        .map_err(|_| bad("the frame after '@' must be a whole number"))?;
                    (n, Some(frame))
                }
                None => (entry, None),
            };
            let slot = match name {
                "lose-device" => &mut f.lose_device_at,
                "lose-surface" => &mut f.lose_surface_at,
                "outdated" => &mut f.outdated_at,
                "zero-size" => &mut f.zero_size_at,
                "resize-storm" if at.is_none() => {
                    f.resize_storm = true;
                    continue;
                }
                "resize-storm" => return Err(bad("resize-storm takes no frame")),
                _ => {
                    return Err(bad(
                        "unknown fault (lose-device@N, lose-surface@N, outdated@N, zero-size@N, resize-storm)",
                    ));
                }
            };
            *slot = Some(at.ok_or_else(|| bad("needs a frame: NAME@N"))?);
        }
        Ok(f)
    }

    /// What the viewer's surface "returns" at redraw `call` instead of a texture, if a fault
    /// says so (the same branches a real lost or outdated surface takes).
    pub fn surface_fault(&self, call: u64) -> Option<wgpu::CurrentSurfaceTexture> {
        if self.lose_surface_at == Some(call) {
            log::warn!("SEAFROST_FAULTS: the surface reads as lost at redraw {call}");
            Some(wgpu::CurrentSurfaceTexture::Lost)
        } else if self.outdated_at == Some(call) {
            Some(wgpu::CurrentSurfaceTexture::Outdated)
        } else {
            None
        }
    }

    /// Before frame `i` of `render` or `bench` (redraw `i` in the viewer): destroy the device
    /// if asked to.
    pub fn before_frame(&self, gpu: &seafrost::gpu::Gpu, i: u64) {
        if self.lose_device_at == Some(i) {
            log::warn!("SEAFROST_FAULTS: destroying the GPU device before frame {i}");
            gpu.device.destroy();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_documented_forms() {
        let f = Faults::parse("lose-device@3, resize-storm,zero-size@0")
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(f.lose_device_at, Some(3));
        assert_eq!(f.zero_size_at, Some(0));
        assert!(f.resize_storm);
        assert_eq!(Faults::parse("").ok(), Some(Faults::default()));
    }

    #[test]
    fn refuses_what_it_does_not_know() {
        for bad in [
            "lose-device",
            "lose-device@x",
            "melt@1",
            "resize-storm@2",
            "outdated@-1",
        ] {
            let e = Faults::parse(bad).err().expect("refused").to_string();
            assert!(e.contains(bad.split(',').next().unwrap()), "{bad}: {e}");
        }
    }
}
