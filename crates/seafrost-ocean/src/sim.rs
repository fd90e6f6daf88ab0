//! The Tessendorf FFT ocean: [`Ocean`] (initial amplitudes, time evolution, the packed
//! inverse FFTs). The algorithm is documented on [`Ocean`].

use std::sync::Arc;

use rustfft::{Fft, FftPlannerScalar};

use crate::error::OceanError;
use crate::frame::OceanFrame;
use crate::lanes::Lanes;
use crate::params::{MAX_THREADS, OceanParams};
use crate::rng::stream_for;
use crate::spectrum::SpectrumModel;
use crate::step::{self, C4, L4, ModeGroup, Shared, Worker};
use crate::trig;

/// Stream tag of the initial amplitudes (see [`crate::rng::stream_for`]).
pub(crate) const TAG_H0: u64 = 0x6830; // "h0"

/// One distinct frequency of the grid.
#[derive(Clone, Copy, Debug)]
struct Freq {
    /// ω in rad/s (rounded to a multiple of 2π/T when looping)
    omega: f64,
    /// with a loop period: ω = n·2π/T, this is n
    multiple: Option<f64>,
}

/// A Tessendorf FFT ocean on an N×N periodic grid: initial amplitudes, time evolution and
/// the packed inverse FFTs. Build with [`Ocean::new`], advance with [`Ocean::step`].
///
/// # Per step
///
/// For every wave vector k = 2π(m, n)/L of the grid (m, n ∈ [−N/2, N/2)):
///
/// * H(k,t) = h̃₀(k)e^{iωt} + h̃₀*(−k)e^{−iωt}, computed as c·Σ + i·s·Δ with
///   Σ = h̃₀(k) + h̃₀*(−k), Δ = h̃₀(k) − h̃₀*(−k) precomputed and (c, s) = (cos ωt, sin ωt)
///   taken from a table of the distinct ω of the grid (ω depends on |k| only);
/// * eight real fields are needed. In frequency space each is H times a factor:
///
///   | field | factor | | field | factor |
///   |---|---|---|---|---|
///   | h | 1 | | ∂h/∂x | i·kx |
///   | Dx | i·kx/k | | ∂h/∂z | i·kz |
///   | Dz | i·kz/k | | ∂Dx/∂x | −kx²/k |
///   | ∂Dx/∂z = ∂Dz/∂x | −kx·kz/k | | ∂Dz/∂z | −kz²/k |
///
/// * two real fields f, g share one complex transform as F + i·G (F and G are Hermitian,
///   so the inverse transform of F + iG is f + ig). The four packed spectra are
///   (Dx, Dz), (h, ∂Dx/∂z), (∂h/∂x, ∂h/∂z), (∂Dx/∂x, ∂Dz/∂z); with velocities two more:
///   (∂h/∂t, ∂Dx/∂t), (∂Dz/∂t, 0), where ∂H/∂t = iω(h̃₀e^{iωt} − h̃₀*(−k)e^{−iωt}). The last,
///   the *lone* spectrum of one real field, is transformed at half size by its own Hermitian
///   symmetry (module `step`, `write_lone`).
/// * Each packed spectrum is stored as `Complex<Lanes<4>>` whose four lanes are four
///   *adjacent rows* (kx indices 4g..4g+3) of that spectrum, so every per-mode formula runs
///   on four modes at once, and rustfft's scalar algorithms transform four rows per call
///   (module `lanes`). Pass 1 fills row group g, transforms it along kz, and 4×4 lane
///   transposes write it in blocks of four output rows (z indices 4h..4h+3), each block a
///   sequence over kx with lanes over z. Pass 2 transforms each block along kx and unpacks
///   it, again four texels per operation, into the output rows.
///
/// The sign of D: with the inverse transform f(x) = Σ F(k)e^{ik·x} that Tessendorf and
/// this crate use, his D = Σ −i(k/k)h̃e^{ik·x} moves surface points *away* from crests (a
/// single wave h = a·cos θ gets D = +k̂·a·sin θ), which flattens crests and sharpens troughs.
/// We use the opposite sign, D = Σ +i(k/k)h̃e^{ik·x} = −k̂·a·sin θ for one wave: the Gerstner
/// displacement, which sharpens crests and flattens troughs, and folds (J < 0) at crests
/// when λ·a·k > 1.
///
/// # Nyquist
///
/// The modes with m = −N/2 or n = −N/2 have no partner −k on the grid, so a factor like
/// i·kx/k would make their contribution complex. They are set to zero for *all* fields
/// (height included, so height and slopes describe the same set of waves), and every output
/// field is exactly the real part of a Hermitian spectrum.
///
/// # Determinism
///
/// (Details and the residual risks: `docs/OCEAN.md`.)
///
/// The random amplitudes come from a counter-based SplitMix64 stream and libm's Box–Muller
/// (module `rng`); the spectrum uses libm; the per-step rotation uses the IEEE-only sincos
/// of module `trig`; the FFT uses rustfft's scalar recipes lane-wise (module `lanes`).
/// Threads split rows and columns between them, but every row and column transform and every
/// per-texel formula is the same computation whichever thread runs it, so the output bytes do
/// not depend on the thread count.
pub struct Ocean {
    params: OceanParams,
    model: SpectrumModel,
    n: usize,
    /// Wavenumber of array index i (same for x and z): 2π·m/L with m = i or i − N.
    ktab: Vec<f32>,
    /// The rows of each row group and their kx (see module `step`).
    rows: Vec<[usize; 4]>,
    kx_lanes: Vec<L4>,
    h0: Vec<[f32; 2]>,
    modes: Vec<ModeGroup>,
    freqs: Vec<Freq>,
    /// The rotation table: (cos ωt, sin ωt) and ω per distinct frequency, zero-padded to a
    /// power of two (so that a masked index needs no bounds check).
    cs: Vec<[f32; 2]>,
    om: Vec<f32>,
    /// Evaluate mirror row groups from their pair (module `step`); false only in tests.
    mirror: bool,
    /// per-step scratch of the rotation: phases ωt, their sines and cosines
    phase: Vec<f64>,
    sin: Vec<f64>,
    cos: Vec<f64>,
    fft: Arc<dyn Fft<L4>>,
    /// The packed spectra (4, or 6 with velocities), each N/4 row groups × N (the lone one
    /// N/8 blocks × N, `step::spectrum_len`).
    spec: Vec<Vec<C4>>,
    workers: Vec<Worker>,
    frame: OceanFrame,
}

impl std::fmt::Debug for Ocean {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Ocean")
            .field("params", &self.params)
            .finish_non_exhaustive()
    }
}

/// Signed wave index of array index `i` on an `n`-grid: i for i < n/2, else i − n.
#[inline]
pub(crate) fn signed_index(i: usize, n: usize) -> i64 {
    if i < n / 2 {
        i as i64
    } else {
        i as i64 - n as i64
    }
}

impl Ocean {
    /// Validates `params`, draws the initial amplitudes and plans the transforms.
    pub fn new(params: OceanParams) -> Result<Self, OceanError> {
        params.validate()?;
        let n = params.size;
        let model = SpectrumModel::new(&params);
        let dk = core::f64::consts::TAU / params.patch;
        let ktab64: Vec<f64> = (0..n).map(|i| dk * signed_index(i, n) as f64).collect();
        let ktab: Vec<f32> = ktab64.iter().map(|&k| k as f32).collect();

        // Initial amplitudes h̃₀(k). The wave h̃₀(k)e^{i(k·x+ωt)} travels towards −k, so its
        // energy is that of the spectrum at −k: E|h̃₀(k)|² = S(−k)Δk²/2, and then
        // ⟨h²⟩ = Σ_k E|H(k)|² = Σ_k S(k)Δk².
        let nyq = n / 2;
        let mut h0_64 = vec![[0.0f64; 2]; n * n];
        for a in 0..n {
            for b in 0..n {
                if a == nyq || b == nyq || (a == 0 && b == 0) {
                    continue;
                }
                let (m, q) = (signed_index(a, n), signed_index(b, n));
                let s = model.density(-ktab64[a], -ktab64[b]);
                let amp = 0.5 * dk * s.sqrt();
                let (g1, g2) = stream_for(params.seed, TAG_H0, m, q).gaussian_pair();
                h0_64[a * n + b] = [g1 * amp, g2 * amp];
            }
        }

        // Frequency table: one entry per distinct m² + n² (ω depends on |k| only).
        let half = n / 2;
        let mut slot = vec![u32::MAX; 2 * half * half + 1];
        let mut freqs = Vec::new();
        for hi in 0..=half {
            for lo in 0..=hi {
                let k2 = hi * hi + lo * lo;
                if slot[k2] == u32::MAX {
                    slot[k2] = freqs.len() as u32;
                    let k = dk * (k2 as f64).sqrt();
                    freqs.push(Freq {
                        omega: model.omega(k),
                        multiple: model.loop_multiple(k),
                    });
                }
            }
        }

        let groups = n / 4;
        let rows = step::group_rows(n);
        let mut modes = vec![ModeGroup::default(); groups * n];
        for (g, r, a) in rows
            .iter()
            .enumerate()
            .flat_map(|(g, rs)| (0..4).map(move |r| (g, r, rs[r])))
        {
            for b in 0..n {
                let h = h0_64[a * n + b];
                let hm = h0_64[((n - a) % n) * n + (n - b) % n];
                // Σ and Δ with h̃₀*(−k) = (hm.re, −hm.im)
                let mg = &mut modes[g * n + b];
                mg.sr.0[r] = (h[0] + hm[0]) as f32;
                mg.si.0[r] = (h[1] - hm[1]) as f32;
                mg.dr.0[r] = (h[0] - hm[0]) as f32;
                mg.di.0[r] = (h[1] + hm[1]) as f32;
                let kk = (ktab64[a] * ktab64[a] + ktab64[b] * ktab64[b]).sqrt();
                mg.inv_k.0[r] = if kk > 0.0 { (1.0 / kk) as f32 } else { 0.0 };
                let (m, q) = (
                    signed_index(a, n).unsigned_abs() as usize,
                    signed_index(b, n).unsigned_abs() as usize,
                );
                mg.w[r] = slot[m * m + q * q];
            }
        }
        let kx_lanes = rows.iter().map(|rs| Lanes(rs.map(|a| ktab[a]))).collect();
        let h0 = h0_64.iter().map(|v| [v[0] as f32, v[1] as f32]).collect();

        let fields = if params.velocity { 6 } else { 4 };
        let fft = FftPlannerScalar::<L4>::new().plan_fft_inverse(n);
        let scratch_len = fft.get_outofplace_scratch_len();
        let workers = (0..params.threads)
            .map(|_| Worker::new(fields, n, scratch_len))
            .collect();
        let spec = (0..fields)
            .map(|f| vec![C4::default(); crate::step::spectrum_len(n, f)])
            .collect();
        let frame = OceanFrame::empty(n, params.patch, params.choppiness, params.velocity);
        let table = freqs.len().next_power_of_two();
        let mut om = vec![0.0; table];
        for (o, f) in om.iter_mut().zip(&freqs) {
            *o = f.omega as f32;
        }
        Ok(Self {
            params,
            model,
            n,
            ktab,
            rows,
            kx_lanes,
            h0,
            modes,
            phase: vec![0.0; freqs.len()],
            sin: vec![0.0; freqs.len()],
            cos: vec![0.0; freqs.len()],
            freqs,
            cs: vec![[0.0; 2]; table],
            om,
            mirror: true,
            fft,
            spec,
            workers,
            frame,
        })
    }

    /// The parameters this ocean was built with.
    pub fn params(&self) -> &OceanParams {
        &self.params
    }

    /// The spectrum and dispersion relation in use.
    pub fn spectrum(&self) -> &SpectrumModel {
        &self.model
    }

    /// Grid size N.
    pub fn size(&self) -> usize {
        self.n
    }

    /// The wave vector (kx, kz) in rad/m of spectrum index (i, j): kx = 2π·m/L with
    /// m = i for i < N/2, else i − N (likewise kz from j).
    pub fn wave_vector(&self, i: usize, j: usize) -> [f64; 2] {
        let dk = core::f64::consts::TAU / self.params.patch;
        [
            dk * signed_index(i % self.n, self.n) as f64,
            dk * signed_index(j % self.n, self.n) as f64,
        ]
    }

    /// The initial amplitudes h̃₀, indexed `i * N + j` for wave vector
    /// [`Ocean::wave_vector`]`(i, j)` (note: kx index first). [re, im] in metres, for the
    /// unnormalised inverse transform h(x) = Σ H(k)e^{ik·x}.
    pub fn initial_amplitudes(&self) -> &[[f32; 2]] {
        &self.h0
    }

    /// Packed complex spectra transformed per step: 4, or 6 with velocities (benchmark
    /// support, see [`crate::FftFloor`]).
    #[doc(hidden)]
    pub fn packed_spectra(&self) -> usize {
        self.spec.len()
    }

    /// Changes the worker-thread count (`1..=MAX_THREADS`); the output is unaffected.
    pub fn set_threads(&mut self, threads: usize) -> Result<(), OceanError> {
        if !(1..=MAX_THREADS).contains(&threads) {
            return Err(OceanError::InvalidThreads {
                got: threads,
                max: MAX_THREADS,
            });
        }
        self.params.threads = threads;
        let scratch_len = self.fft.get_outofplace_scratch_len();
        let fields = self.spec.len();
        self.workers.truncate(threads);
        while self.workers.len() < threads {
            self.workers.push(Worker::new(fields, self.n, scratch_len));
        }
        Ok(())
    }

    /// Simulates time `t` (seconds) into the internal frame and returns it. Allocates
    /// nothing. A non-finite `t` gives a frame of NaNs (it does not panic).
    pub fn step(&mut self, t: f64) -> &OceanFrame {
        let mut frame = std::mem::take(&mut self.frame);
        self.step_into(t, &mut frame);
        self.frame = frame;
        &self.frame
    }

    /// The frame of the last [`Ocean::step`] (zeros before the first).
    pub fn frame(&self) -> &OceanFrame {
        &self.frame
    }

    /// Simulates time `t` into `frame`, reusing its buffers (resized if they do not match).
    /// Lets a physics thread keep reading one frame while the next is computed.
    pub fn step_into(&mut self, t: f64, frame: &mut OceanFrame) {
        frame.reset(
            self.n,
            self.params.patch,
            self.params.choppiness,
            self.params.velocity,
        );
        frame.time = t;
        self.fill_rotations(t);
        let shared = Shared {
            n: self.n,
            modes: &self.modes,
            kx_lanes: &self.kx_lanes,
            rows: &self.rows,
            ktab: &self.ktab,
            cs: &self.cs,
            om: &self.om,
            lambda: self.params.choppiness as f32,
            fields: self.spec.len(),
            fft: &*self.fft,
            mirror: self.mirror,
        };
        step::run(&shared, &mut self.spec, &mut self.workers, frame);
    }

    /// (cos ωt, sin ωt) for every distinct frequency.
    fn fill_rotations(&mut self, t: f64) {
        let t_over_period = self.params.loop_period.map(|p| t / p);
        let phase = |f: &Freq| match (f.multiple, t_over_period) {
            (Some(m), Some(u)) => {
                // ω t = 2π·frac(m·t/T): exact periodicity, small argument.
                let x = m * u;
                core::f64::consts::TAU * (x - trig::floor(x))
            }
            _ => f.omega * t,
        };
        for (x, f) in self.phase.iter_mut().zip(&self.freqs) {
            *x = phase(f);
        }
        trig::sincos_slice(&self.phase, &mut self.sin, &mut self.cos);
        for ((out, &s), &c) in self.cs.iter_mut().zip(&self.sin).zip(&self.cos) {
            *out = [c as f32, s as f32];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::step::transpose4;
    use rustfft::num_complex::{Complex, Complex32};

    #[test]
    fn transpose4_transposes() {
        let m: [L4; 4] =
            core::array::from_fn(|r| Lanes(core::array::from_fn(|s| (10 * r + s) as f32)));
        let t = transpose4(m);
        for r in 0..4 {
            for s in 0..4 {
                assert_eq!(t[s].0[r], m[r].0[s]);
            }
        }
    }

    /// The mirror-pair evaluation of pass 1 (module `step`) gives the same bytes as
    /// evaluating every row group directly, with and without velocities, on 1 and 2 threads.
    #[test]
    fn mirror_pairs_match_direct_evaluation_bit_for_bit() {
        for (n, velocity) in [
            (16, false),
            (32, true),
            (64, false),
            (64, true),
            (128, false),
        ] {
            for threads in [1, 2] {
                let p = OceanParams {
                    size: n,
                    velocity,
                    choppiness: 0.9,
                    threads,
                    seed: 5,
                    ..OceanParams::default()
                };
                let mut fast = Ocean::new(p.clone()).expect("valid");
                let mut direct = Ocean::new(p).expect("valid");
                direct.mirror = false;
                for t in [0.0, 2.75, 1234.5] {
                    let a = fast.step(t).clone();
                    let b = direct.step(t);
                    assert!(
                        a.displacement_j_bytes() == b.displacement_j_bytes(),
                        "N={n} t={t}"
                    );
                    assert!(a.slopes_bytes() == b.slopes_bytes(), "N={n} t={t}");
                    assert_eq!(
                        a.velocity()
                            .map(|v| v.iter().map(|x| x.map(f32::to_bits)).collect::<Vec<_>>()),
                        b.velocity()
                            .map(|v| v.iter().map(|x| x.map(f32::to_bits)).collect::<Vec<_>>()),
                        "N={n} t={t}"
                    );
                }
            }
        }
    }

    /// A transform that counts its calls.
    struct Counting {
        inner: Arc<dyn Fft<L4>>,
        calls: std::sync::atomic::AtomicUsize,
    }

    impl Counting {
        fn count(&self) {
            self.calls
                .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
    }

    impl rustfft::Length for Counting {
        fn len(&self) -> usize {
            self.inner.len()
        }
    }

    impl rustfft::Direction for Counting {
        fn fft_direction(&self) -> rustfft::FftDirection {
            self.inner.fft_direction()
        }
    }

    impl Fft<L4> for Counting {
        fn process_with_scratch(&self, b: &mut [Complex<L4>], s: &mut [Complex<L4>]) {
            self.count();
            self.inner.process_with_scratch(b, s)
        }
        fn process_outofplace_with_scratch(
            &self,
            i: &mut [Complex<L4>],
            o: &mut [Complex<L4>],
            s: &mut [Complex<L4>],
        ) {
            self.count();
            self.inner.process_outofplace_with_scratch(i, o, s)
        }
        fn process_immutable_with_scratch(
            &self,
            i: &[Complex<L4>],
            o: &mut [Complex<L4>],
            s: &mut [Complex<L4>],
        ) {
            self.count();
            self.inner.process_immutable_with_scratch(i, o, s)
        }
        fn get_inplace_scratch_len(&self) -> usize {
            self.inner.get_inplace_scratch_len()
        }
        fn get_outofplace_scratch_len(&self) -> usize {
            self.inner.get_outofplace_scratch_len()
        }
        fn get_immutable_scratch_len(&self) -> usize {
            self.inner.get_immutable_scratch_len()
        }
    }

    /// The FFT floor makes as many transform calls as a step, with and without velocities
    /// (whose lone spectrum takes N/4 + 1 calls instead of N/2), on 1 and 2 threads, and
    /// `transforms()` says so.
    #[test]
    fn the_floor_makes_the_calls_of_a_step() {
        for (n, velocity) in [(16, false), (64, false), (64, true), (128, true)] {
            for threads in [1, 2] {
                let mut o = Ocean::new(OceanParams {
                    size: n,
                    velocity,
                    threads,
                    ..OceanParams::default()
                })
                .expect("valid");
                let step = Arc::new(Counting {
                    inner: o.fft.clone(),
                    calls: 0.into(),
                });
                o.fft = step.clone();
                o.step(1.0);
                let mut floor = crate::FftFloor::new(n, o.packed_spectra(), threads);
                let fl = Arc::new(Counting {
                    inner: floor.fft.clone(),
                    calls: 0.into(),
                });
                floor.fft = fl.clone();
                floor.run();
                let (a, b) = (
                    step.calls.load(std::sync::atomic::Ordering::Relaxed),
                    fl.calls.load(std::sync::atomic::Ordering::Relaxed),
                );
                let full = if velocity { 5 } else { 4 } * n / 2;
                let lone = if velocity { n / 4 + 1 } else { 0 };
                assert_eq!(a, full + lone, "N={n} velocity={velocity}");
                assert_eq!(b, a, "N={n} velocity={velocity} threads={threads}");
                assert_eq!(floor.transforms(), 4 * a);
            }
        }
    }

    /// Each lane of the lane-wise transform is bit-identical to FftPlannerScalar<f32>.
    #[test]
    fn lanes_match_scalar_rustfft_bit_for_bit() {
        for n in [16usize, 64, 128] {
            let mut rng = crate::rng::SplitMix64::new(n as u64);
            let data: Vec<[f32; 8]> = (0..n)
                .map(|_| core::array::from_fn(|_| (rng.next_f64() * 2.0 - 1.0) as f32))
                .collect();
            let lane_fft = FftPlannerScalar::<Lanes<4>>::new().plan_fft_inverse(n);
            let mut lbuf: Vec<Complex<Lanes<4>>> = data
                .iter()
                .map(|d| Complex {
                    re: Lanes([d[0], d[1], d[2], d[3]]),
                    im: Lanes([d[4], d[5], d[6], d[7]]),
                })
                .collect();
            lane_fft.process(&mut lbuf);
            let f = FftPlannerScalar::<f32>::new().plan_fft_inverse(n);
            for lane in 0..4 {
                let mut s: Vec<Complex32> = data
                    .iter()
                    .map(|d| Complex32::new(d[lane], d[lane + 4]))
                    .collect();
                f.process(&mut s);
                for (a, b) in s.iter().zip(&lbuf) {
                    assert_eq!(a.re.to_bits(), b.re.0[lane].to_bits());
                    assert_eq!(a.im.to_bits(), b.im.0[lane].to_bits());
                }
            }
        }
    }
}
