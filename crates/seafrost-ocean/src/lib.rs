//! # seafrost-ocean
//!
//! The CPU ocean of Crytek's "Crysis Next-Gen Effects" (GDC 2008, slides "3D waves" and
//! "Physics Interaction"): Tessendorf's statistical wave model on a 64×64 (here 16…1024) grid,
//! computed on the CPU, uploaded as FP32 textures for vertex displacement, and shared with
//! physics, which samples the water plane that best fits each object. Lower specs used a sum
//! of sines; so does [`SinesOcean`], with the same math on the CPU and in WGSL.
//!
//! No GPU dependency: a game server or physics thread can run it alone.
//!
//! ## Use
//!
//! ```
//! use seafrost_ocean::{Ocean, OceanParams, WaterSurface, Footprint};
//!
//! let mut ocean = Ocean::new(OceanParams { seed: 7, ..OceanParams::default() })?;
//! let frame = ocean.step(12.5);
//! // Upload frame.displacement_j_bytes() and frame.slopes_bytes() to Rgba32Float textures.
//! let h = frame.height_at(10.0, 3.0);
//! let plane = frame.best_fit_plane(&Footprint::Disc { center: [10.0, 3.0], radius: 2.0 })?;
//! assert!(h.is_finite() && plane.normal[1] > 0.0);
//! # Ok::<(), seafrost_ocean::OceanError>(())
//! ```
//!
//! ## Entry points
//!
//! | to | use |
//! |---|---|
//! | simulate the FFT ocean | [`OceanParams`] (spectrum, wind, size, seed, …), [`Ocean::new`], [`Ocean::step`] → [`OceanFrame`] (FP32 arrays to upload) |
//! | query the surface for physics | [`WaterSurface`] on an [`OceanFrame`] or a [`SinesSurface`]: `height_at`, `normal_at`, `velocity_at`, `sample`, [`WaterSurface::best_fit_plane`] of a [`Footprint`], [`WaterSurface::buoyancy`] of a [`Body`] |
//! | the low-spec sum of sines, CPU and GPU | [`SinesOcean`], [`SINES_WGSL`] / [`sines_wgsl_with_binding`], [`SinesUniform`] |
//! | choose a spectrum | [`Spectrum`], [`Spreading`], [`Cutoff`] |
//!
//! `examples/buoy_and_boat.rs` is a whole program: a buoy heaving under its buoyancy and a
//! boat posed on the plane fitted under its hull, printed as a table.
//!
//! **Buoyancy** of a half-submerged sphere on a flat sea (no wind):
//!
//! ```
//! use seafrost_ocean::{Body, BuoyancyParams, Ocean, OceanParams, Shape, WaterSurface};
//!
//! let mut ocean = Ocean::new(OceanParams { wind_speed: 0.0, ..OceanParams::default() })?;
//! let frame = ocean.step(0.0);
//! let buoy = Body { shape: Shape::Sphere { radius: 1.0 }, center: [0.0, 0.0, 0.0], mass: 500.0 };
//! let b = frame.buoyancy(&buoy, &BuoyancyParams::default())?;
//! let half = 2.0 / 3.0 * std::f32::consts::PI;
//! assert!((b.submerged_volume - half).abs() < 0.01 * half);
//! assert!(b.force[1] > 0.0, "1025 kg/m³ × 2.09 m³ outweighs 500 kg");
//! # Ok::<(), seafrost_ocean::OceanError>(())
//! ```
//!
//! **Velocities** (for drag) need `velocity: true`:
//!
//! ```
//! use seafrost_ocean::{Ocean, OceanParams, WaterSurface};
//!
//! let mut ocean = Ocean::new(OceanParams { velocity: true, seed: 3, ..OceanParams::default() })?;
//! let v = ocean.step(4.0).velocity_at(5.0, -2.0).expect("velocities were computed");
//! assert!(v.iter().all(|c| c.is_finite()));
//! # Ok::<(), seafrost_ocean::OceanError>(())
//! ```
//!
//! **The sum of sines**, the same waves on the CPU as in its WGSL:
//!
//! ```
//! use seafrost_ocean::{OceanParams, SinesOcean, WaterSurface};
//!
//! let sines = SinesOcean::new(&OceanParams::default(), 16)?;
//! let h = sines.surface(2.5).height_at(1.0, 2.0);
//! assert!(h.is_finite() && sines.waves().len() == 16);
//! # Ok::<(), seafrost_ocean::OceanError>(())
//! ```
//!
//! ## The model (Tessendorf, "Simulating Ocean Water")
//!
//! * Height h(x,t) = Σ_k H(k,t) e^{ik·x} over k = 2π(m,n)/L, with
//!   H(k,t) = h̃₀(k)e^{iωt} + h̃₀*(−k)e^{−iωt} and h̃₀(k) = (ξ₁ + iξ₂)·(Δk/2)·√S(−k),
//!   ξ ~ N(0,1), Δk = 2π/L, so that ⟨h²⟩ = Σ_k S(k)Δk² ≈ ∫S d²k (see [`Spectrum`] for S).
//! * Dispersion ω² = g k tanh(kD), deep water by default; optionally rounded to multiples of
//!   2π/T so the animation loops with period T.
//! * Choppy displacement λD with D = Σ i(k/k)H e^{ik·x} (the sign that sharpens crests; see
//!   [`Ocean`]), slopes from the transforms of ik·H (no finite
//!   differences), the Jacobian J = (1+λ∂xDx)(1+λ∂zDz) − (λ∂xDz)² (J < 1 compresses, J < 0
//!   folds: foam), and the exact normal of the displaced surface.
//! * Two real fields per complex inverse FFT; eight fields in four transforms (six with
//!   velocities), with `rustfft`. The Nyquist row and column are zero, so every field is real.
//!
//! ## Spectra (Horvath, "Empirical directional wave spectra for computer graphics", 2015)
//!
//! Phillips (with optional against-wind suppression), JONSWAP and TMA with the directional
//! spreading functions of [`Spreading`] (positive cos², Mitsuyasu and Hasselmann cos-2s with
//! Horvath's swell, Donelan–Banner), all times the small-wave cutoff e^{−k²l²}
//! ([`Cutoff`], default l = L/(πN)).
//!
//! ## Determinism
//!
//! Same parameters and seed ⇒ the same output bytes on every machine and every thread count:
//! a counter-based SplitMix64 stream with Box–Muller; the pure-Rust `libm` for exp, log,
//! pow, tanh, sin, cos in the spectrum and the random numbers; an IEEE-only sin/cos for the
//! per-step rotation; and rustfft's *scalar* algorithms run lane-wise
//! on several fields at once, which gives results bit-identical to the plain scalar
//! transform (no runtime CPU dispatch, no FMA). See `docs/OCEAN.md`.
//!
//! ## Physics
//!
//! [`OceanFrame`] and [`SinesSurface`] implement [`WaterSurface`]: height, normal and
//! velocity at a world (x, z) (inverting the horizontal displacement), the best-fit plane of
//! a footprint, and buoyancy for a box or sphere. They sample exactly what the renderer
//! draws: bilinear filtering with periodic wrap of the same FP32 arrays (see [`frame`]).

// `!(x > 0.0)` is used on purpose throughout: it is true for NaN, so NaN inputs take the
// rejecting branch. Fixed-size lane loops index several arrays in lockstep.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

mod error;
mod floor;
pub mod frame;
pub mod interaction;
pub mod kelvin;
mod lanes;
mod params;
pub mod physics;
pub mod rigid;
mod rng;
pub mod shore;
mod sim;
mod sines;
mod spectrum;
mod step;
mod trig;

pub use error::OceanError;
#[doc(hidden)]
pub use floor::FftFloor;
pub use frame::OceanFrame;
pub use interaction::{Disturbed, HeightField, Pusher, WakeField, sample_grid};
pub use params::{
    Cutoff, DEFAULT_SIZE, GRAVITY, MAX_SIZE, MAX_THREADS, MIN_SIZE, OceanParams,
    PHILLIPS_PM_AMPLITUDE, Spectrum, Spreading,
};
pub use physics::{
    Body, Buoyancy, BuoyancyParams, Footprint, Plane, Shape, SurfaceSample, WaterSurface,
};
pub use rigid::{BodyState, Drag, FloatingBody, StepInfo};
pub use rng::SplitMix64;
pub use sim::Ocean;
pub use sines::{
    SINES_BIND_GROUP, SINES_BINDING, SINES_MAX_WAVES, SINES_WGSL, SineWave, SinesEvalOut,
    SinesEvalParams, SinesOcean, SinesSample, SinesSurface, SinesUniform, eval_sines,
    eval_sines_many, sines_eval_compute_wgsl, sines_wgsl_with_binding,
};
pub use spectrum::SpectrumModel;

/// Deterministic sin/cos used by the time evolution (exposed for tests and tools).
pub fn deterministic_sincos(x: f64) -> (f64, f64) {
    trig::sincos(x)
}
