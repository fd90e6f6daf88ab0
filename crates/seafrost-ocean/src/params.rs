//! Simulation settings and their validation.

use crate::error::{OceanError, check};

/// Smallest grid size N.
pub const MIN_SIZE: usize = 16;
/// Largest grid size N.
pub const MAX_SIZE: usize = 1024;
/// Default grid size N (Crysis simulated 64×64 on the CPU).
pub const DEFAULT_SIZE: usize = 64;
/// Largest accepted worker-thread count.
pub const MAX_THREADS: usize = 64;
/// Standard gravity used by default, m/s².
pub const GRAVITY: f64 = 9.81;

/// Phillips amplitude used by default: with it, and without the small-wave cutoff, the
/// significant wave height 4σ equals the fully developed Pierson–Moskowitz value
/// H_s = 0.21·V²/g. (With our normalisation ⟨h²⟩ = ∫S d²k = A·π·L²/2, L = V²/g.)
pub const PHILLIPS_PM_AMPLITUDE: f64 = 2.0 * (0.21 / 4.0) * (0.21 / 4.0) / core::f64::consts::PI;

/// The wave spectrum the initial amplitudes are drawn from.
///
/// Every spectrum is evaluated as a *variance density over the wavenumber plane*,
/// S(k) in m⁴, of waves travelling in the direction of k, normalised so that
/// ∫S(k) d²k = ⟨h²⟩ (the height variance). The small-wave cutoff e^{−k²l²}
/// ([`Cutoff`]) multiplies all of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spectrum {
    /// Tessendorf's Phillips spectrum ("Simulating Ocean Water"):
    /// S(k) = A·exp(−1/(kL)²)/k⁴·|k̂·ŵ|², L = V²/g.
    Phillips {
        /// The amplitude A (dimensionless with our normalisation); default
        /// [`PHILLIPS_PM_AMPLITUDE`].
        amplitude: f64,
        /// Factor in `[0, 1]` applied to waves travelling against the wind (k̂·ŵ < 0).
        /// 1 keeps Tessendorf's symmetric spectrum (the default); 0 removes those waves.
        against_wind: f64,
    },
    /// The JONSWAP fetch-limited deep-water spectrum (Hasselmann et al. 1973), in the form
    /// given by Horvath, "Empirical directional wave spectra for computer graphics"
    /// (DigiPro 2015): S(ω) = α g²/ω⁵ · exp(−5/4 (ω_p/ω)⁴) · γ^r, with
    /// α = 0.076 (U²/(F g))^0.22, ω_p = 22 (g²/(U F))^{1/3},
    /// r = exp(−(ω−ω_p)²/(2σ²ω_p²)), σ = 0.07 (ω ≤ ω_p) or 0.09.
    Jonswap {
        /// Fetch F in metres (distance over which the wind has blown); default 100 km.
        fetch: f64,
        /// Peak enhancement γ ≥ 1; default 3.3.
        gamma: f64,
        /// Directional spreading D(ω, θ).
        spreading: Spreading,
    },
    /// TMA (Texel, MARSEN, ARSLOE; Bouws et al. 1985): JONSWAP times the Kitaigorodskii
    /// depth attenuation Φ(ω, h), as in Horvath 2015. Needs a finite
    /// [`OceanParams::depth`], which also enters the dispersion relation.
    Tma {
        /// Fetch F in metres; default 100 km.
        fetch: f64,
        /// Peak enhancement γ ≥ 1; default 3.3.
        gamma: f64,
        /// Directional spreading D(ω, θ).
        spreading: Spreading,
    },
}

impl Spectrum {
    /// Phillips with the default amplitude and no against-wind suppression.
    pub const fn phillips() -> Self {
        Spectrum::Phillips {
            amplitude: PHILLIPS_PM_AMPLITUDE,
            against_wind: 1.0,
        }
    }
    /// JONSWAP with fetch 100 km, γ = 3.3, Donelan–Banner spreading.
    pub const fn jonswap() -> Self {
        Spectrum::Jonswap {
            fetch: 100_000.0,
            gamma: 3.3,
            spreading: Spreading::DonelanBanner,
        }
    }
    /// TMA with fetch 100 km, γ = 3.3, Donelan–Banner spreading.
    pub const fn tma() -> Self {
        Spectrum::Tma {
            fetch: 100_000.0,
            gamma: 3.3,
            spreading: Spreading::DonelanBanner,
        }
    }
}

/// Directional spreading functions D(ω, θ) for JONSWAP and TMA, each normalised so that
/// ∫_{−π}^{π} D dθ = 1 (θ is the angle between the wave direction and the wind). The forms and
/// the swell term follow Horvath 2015.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spreading {
    /// D = (2/π)·cos²θ for |θ| < π/2, else 0 (no waves against the wind).
    PositiveCosSquared,
    /// Mitsuyasu et al. 1975 cos-2s: D = Q(s)·|cos(θ/2)|^{2s},
    /// s = s_p (ω/ω_p)^5 below the peak and s_p (ω/ω_p)^{−2.5} above,
    /// s_p = 11.5 (g/(ω_p U))^{2.5}; plus Horvath's swell term.
    Mitsuyasu {
        /// Horvath's swell ξ ≥ 0: adds 16·tanh(ω_p/ω)·ξ² to s, stretching long waves into
        /// parallel trains. 0 = none.
        swell: f64,
    },
    /// Hasselmann et al. 1980 cos-2s: s = 6.97 (ω/ω_p)^{4.06} below the peak and
    /// 9.77 (ω/ω_p)^{−2.33−1.45(U ω_p/g − 1.17)} above; plus the swell term.
    Hasselmann {
        /// Horvath's swell ξ ≥ 0 (see [`Spreading::Mitsuyasu`]).
        swell: f64,
    },
    /// Donelan, Hamilton & Hui 1985 with Banner's 1990 high-frequency extension:
    /// D = β/(2 tanh(βπ))·sech²(βθ). The default.
    DonelanBanner,
}

/// The small-wave cutoff: the spectrum is multiplied by e^{−k²l²}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cutoff {
    /// l = L/(πN), a third of a texel: the spectrum is damped by e^{−1} at the Nyquist
    /// wavenumber πN/L (amplitudes by e^{−1/2}), which keeps the texture from aliasing. The
    /// default.
    Auto,
    /// No cutoff (l = 0).
    Off,
    /// An explicit l in metres (0 is the same as [`Cutoff::Off`]).
    Length(f64),
}

/// All settings of one ocean simulation. Build with [`OceanParams::default`] and adjust;
/// [`OceanParams::validate`] (called by [`crate::Ocean::new`]) checks every field.
#[derive(Debug, Clone, PartialEq)]
pub struct OceanParams {
    /// Grid size N (N×N), a power of two in `16..=1024`. Default 64.
    pub size: usize,
    /// Patch size L in metres (the grid covers L×L and tiles periodically). Default 128.
    pub patch: f64,
    /// Wind speed V in m/s, ≥ 0 (0 gives a flat sea). Default 10.
    pub wind_speed: f64,
    /// Wind direction (x, z) in the horizontal plane; any non-zero length. Default (1, 0).
    pub wind_dir: [f64; 2],
    /// The spectrum. Default [`Spectrum::phillips`].
    pub spectrum: Spectrum,
    /// Choppiness λ ≥ 0 of the horizontal displacement λ·D. 0 gives a pure height field.
    /// Default 1.
    pub choppiness: f64,
    /// Small-wave cutoff. Default [`Cutoff::Auto`].
    pub cutoff: Cutoff,
    /// Water depth D in metres for the dispersion ω² = gk·tanh(kD) (and for TMA).
    /// `None` (the default) is deep water, ω² = gk.
    pub depth: Option<f64>,
    /// Gravity g in m/s². Default 9.81.
    pub gravity: f64,
    /// Seed of the Gaussian amplitudes. Default 0.
    pub seed: u64,
    /// If set, every ω is rounded to a multiple of 2π/T so the animation repeats with
    /// period T seconds (Tessendorf's looping trick). Default `None`.
    pub loop_period: Option<f64>,
    /// Worker threads for [`crate::Ocean::step`], `1..=MAX_THREADS`. The output does not
    /// depend on it. Default 1.
    pub threads: usize,
    /// Also compute the surface velocity fields (two more packed FFTs per step), needed by
    /// [`crate::WaterSurface::velocity_at`] on a frame. Default `false`.
    pub velocity: bool,
}

impl Default for OceanParams {
    fn default() -> Self {
        Self {
            size: DEFAULT_SIZE,
            patch: 128.0,
            wind_speed: 10.0,
            wind_dir: [1.0, 0.0],
            spectrum: Spectrum::phillips(),
            choppiness: 1.0,
            cutoff: Cutoff::Auto,
            depth: None,
            gravity: GRAVITY,
            seed: 0,
            loop_period: None,
            threads: 1,
            velocity: false,
        }
    }
}

impl OceanParams {
    /// Checks every field; the first problem found is returned.
    pub fn validate(&self) -> Result<(), OceanError> {
        let n = self.size;
        if !(MIN_SIZE..=MAX_SIZE).contains(&n) || !n.is_power_of_two() {
            return Err(OceanError::InvalidSize(n));
        }
        // Physically sensible ranges, wide enough for any sea (a patch of a puddle to a
        // 100 km swell field, wind to the strongest gust measured): values past them made
        // the water NaN (patch = 1e-300, amplitude = 1e300) rather than an error.
        check(
            "patch",
            self.patch,
            (1.0e-3..=1.0e5).contains(&self.patch),
            "must be a length in [0.001, 100000] m",
        )?;
        check(
            "wind_speed",
            self.wind_speed,
            (0.0..=120.0).contains(&self.wind_speed),
            "must be in [0, 120] m/s",
        )?;
        let [wx, wz] = self.wind_dir;
        check("wind_dir.x", wx, true, "must be finite")?;
        check("wind_dir.z", wz, true, "must be finite")?;
        let len = (wx * wx + wz * wz).sqrt();
        check(
            "wind_dir",
            len,
            len > 1e-12 && len.is_finite(),
            "must have a non-zero length",
        )?;
        check(
            "choppiness",
            self.choppiness,
            (0.0..=50.0).contains(&self.choppiness),
            "must be in [0, 50]",
        )?;
        if let Cutoff::Length(l) = self.cutoff {
            check(
                "cutoff",
                l,
                (0.0..=1.0e4).contains(&l),
                "must be a length in [0, 10000] m (0 = off)",
            )?;
        }
        if let Some(d) = self.depth {
            // +inf is accepted and means deep water.
            if !(d > 0.0 && (d <= 1.0e5 || d == f64::INFINITY)) {
                return Err(OceanError::InvalidParameter {
                    name: "depth",
                    value: d,
                    requirement: "must be in (0, 100000] m (omit it for deep water)",
                });
            }
        }
        check(
            "gravity",
            self.gravity,
            self.gravity > 0.0 && self.gravity <= 1000.0,
            "must be in (0, 1000] m/s²",
        )?;
        if let Some(t) = self.loop_period {
            check(
                "loop_period",
                t,
                t > 0.0 && t <= 1.0e6,
                "must be a time in (0, 1000000] s",
            )?;
        }
        if !(1..=MAX_THREADS).contains(&self.threads) {
            return Err(OceanError::InvalidThreads {
                got: self.threads,
                max: MAX_THREADS,
            });
        }
        match self.spectrum {
            Spectrum::Phillips {
                amplitude,
                against_wind,
            } => {
                check(
                    "amplitude",
                    amplitude,
                    (0.0..=1.0).contains(&amplitude),
                    "must be in [0, 1] (the default, fully developed sea, is 0.0018)",
                )?;
                check(
                    "against_wind",
                    against_wind,
                    (0.0..=1.0).contains(&against_wind),
                    "must be in [0, 1]",
                )?;
            }
            Spectrum::Jonswap {
                fetch,
                gamma,
                spreading,
            }
            | Spectrum::Tma {
                fetch,
                gamma,
                spreading,
            } => {
                check(
                    "fetch",
                    fetch,
                    fetch > 0.0 && fetch <= 1.0e8,
                    "must be a length in (0, 100000000] m",
                )?;
                check(
                    "gamma",
                    gamma,
                    (1.0..=100.0).contains(&gamma),
                    "must be in [1, 100]",
                )?;
                match spreading {
                    Spreading::Mitsuyasu { swell } | Spreading::Hasselmann { swell } => {
                        check(
                            "swell",
                            swell,
                            (0.0..=1000.0).contains(&swell),
                            "must be in [0, 1000]",
                        )?;
                    }
                    Spreading::PositiveCosSquared | Spreading::DonelanBanner => {}
                }
                if matches!(self.spectrum, Spectrum::Tma { .. })
                    && !self.depth.is_some_and(f64::is_finite)
                {
                    return Err(OceanError::TmaNeedsDepth);
                }
            }
        }
        Ok(())
    }

    /// The cutoff length l in metres that [`Cutoff`] resolves to for this grid.
    pub fn cutoff_length(&self) -> f64 {
        match self.cutoff {
            Cutoff::Auto => self.patch / (core::f64::consts::PI * self.size as f64),
            Cutoff::Off => 0.0,
            Cutoff::Length(l) => l,
        }
    }
}
