//! The Tessendorf FFT ocean: [`Ocean`] (initial amplitudes, time evolution, the packed
//! inverse FFTs). The algorithm is documented on [`Ocean`].

use std::sync::Arc;

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlannerScalar};

use crate::error::OceanError;
use crate::frame::OceanFrame;
use crate::lanes::Lanes;
use crate::params::{MAX_THREADS, OceanParams};
use crate::rng::stream_for;
use crate::spectrum::SpectrumModel;
use crate::trig;

/// Stream tag of the initial amplitudes (see [`crate::rng::stream_for`]).
pub(crate) const TAG_H0: u64 = 0x6830; // "h0"

/// Row groups (of four rows) filled or gathered, then transformed, per batch. One: the
/// four packed spectra of a batch of four groups (2 × 32 KiB of lane buffers at N = 64)
/// overflowed a 32 KiB L1 between the transform and the unpacking (64² step 53 → 49 µs).
pub(crate) const BATCH: usize = 1;

pub(crate) type L4 = Lanes<4>;
pub(crate) type C4 = Complex<L4>;

/// Constants of four modes (kx indices 4g..4g+3, one kz index), lane r = row 4g + r.
#[derive(Clone, Copy, Debug, Default)]
struct ModeGroup {
    /// Σ = h̃₀(k) + h̃₀*(−k), real and imaginary parts
    sr: L4,
    si: L4,
    /// Δ = h̃₀(k) − h̃₀*(−k)
    dr: L4,
    di: L4,
    /// 1/|k| (0 at k = 0)
    inv_k: L4,
    /// indices into the frequency table
    w: [u32; 4],
}

/// One distinct frequency of the grid.
#[derive(Clone, Copy, Debug)]
struct Freq {
    /// ω in rad/s (rounded to a multiple of 2π/T when looping)
    omega: f64,
    /// with a loop period: ω = n·2π/T, this is n
    multiple: Option<f64>,
}

/// Scratch space of one worker thread.
struct Worker {
    scratch: Vec<C4>,
    /// per packed field: BATCH·N inputs of an out-of-place transform
    inp: Vec<Vec<C4>>,
    /// per packed field: BATCH·N transformed columns (pass 2)
    out: Vec<Vec<C4>>,
}

impl Worker {
    fn new(fields: usize, n: usize, scratch_len: usize) -> Self {
        let bufs = || {
            (0..fields)
                .map(|_| vec![C4::default(); BATCH * n])
                .collect()
        };
        Self {
            scratch: vec![C4::default(); scratch_len],
            inp: bufs(),
            out: bufs(),
        }
    }
}

/// Read-only data shared by the workers during one step.
struct Shared<'a> {
    n: usize,
    modes: &'a [ModeGroup],
    /// kx of the four rows of each row group
    kx_lanes: &'a [L4],
    ktab: &'a [f32],
    /// (cos ωt, sin ωt, ω) per frequency-table entry
    cs: &'a [[f32; 3]],
    lambda: f32,
    fields: usize,
    fft: &'a dyn Fft<L4>,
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
///   (∂h/∂t, ∂Dx/∂t), (∂Dz/∂t, 0), where ∂H/∂t = iω(h̃₀e^{iωt} − h̃₀*(−k)e^{−iωt}).
/// * Each packed spectrum is stored as `Complex<Lanes<4>>` whose four lanes are four
///   *adjacent rows* (kx indices 4g..4g+3) of that spectrum, so every per-mode formula runs
///   on four modes at once, and rustfft's scalar algorithms transform four rows per call
///   (module `lanes`). Pass 1 fills row group g and transforms it along kz. Pass 2 takes
///   four output rows (z indices 4h..4h+3) at a time: 4×4 lane transposes turn the column
///   of row groups into a sequence over kx with lanes over z, which is transformed along kx
///   and unpacked, again four texels per operation, into the output rows.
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
    kx_lanes: Vec<L4>,
    h0: Vec<[f32; 2]>,
    modes: Vec<ModeGroup>,
    freqs: Vec<Freq>,
    cs: Vec<[f32; 3]>,
    /// per-step scratch of the rotation: phases ωt, their sines and cosines
    phase: Vec<f64>,
    sin: Vec<f64>,
    cos: Vec<f64>,
    fft: Arc<dyn Fft<L4>>,
    /// The packed spectra (4, or 6 with velocities), each N/4 row groups × N.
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
        let mut modes = vec![ModeGroup::default(); groups * n];
        for a in 0..n {
            let (g, r) = (a / 4, a % 4);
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
        let kx_lanes = (0..groups)
            .map(|g| {
                Lanes([
                    ktab[4 * g],
                    ktab[4 * g + 1],
                    ktab[4 * g + 2],
                    ktab[4 * g + 3],
                ])
            })
            .collect();
        let h0 = h0_64.iter().map(|v| [v[0] as f32, v[1] as f32]).collect();

        let fields = if params.velocity { 6 } else { 4 };
        let fft = FftPlannerScalar::<L4>::new().plan_fft_inverse(n);
        let scratch_len = fft.get_outofplace_scratch_len();
        let workers = (0..params.threads)
            .map(|_| Worker::new(fields, n, scratch_len))
            .collect();
        let spec = (0..fields)
            .map(|_| vec![C4::default(); groups * n])
            .collect();
        let frame = OceanFrame::empty(n, params.patch, params.choppiness, params.velocity);
        let cs = vec![[0.0; 3]; freqs.len()];
        Ok(Self {
            params,
            model,
            n,
            ktab,
            kx_lanes,
            h0,
            modes,
            freqs,
            phase: vec![0.0; cs.len()],
            sin: vec![0.0; cs.len()],
            cos: vec![0.0; cs.len()],
            cs,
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
            ktab: &self.ktab,
            cs: &self.cs,
            lambda: self.params.choppiness as f32,
            fields: self.spec.len(),
            fft: &*self.fft,
        };
        run(&shared, &mut self.spec, &mut self.workers, frame);
    }

    /// (cos ωt, sin ωt, ω) for every distinct frequency.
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
        for (((out, f), &s), &c) in self
            .cs
            .iter_mut()
            .zip(&self.freqs)
            .zip(&self.sin)
            .zip(&self.cos)
        {
            *out = [c as f32, s as f32, f.omega as f32];
        }
    }
}

/// One step: pass 1 (fill + row transforms) and pass 2 (column transforms + unpack), each
/// split over the workers by contiguous ranges of row groups.
fn run(sh: &Shared<'_>, spec: &mut [Vec<C4>], workers: &mut [Worker], frame: &mut OceanFrame) {
    let n = sh.n;
    let groups = n / 4;
    let threads = workers.len().min(groups / 2).max(1);

    // Pass 1: row groups g of every packed spectrum, transformed along kz.
    let per = groups.div_ceil(threads);
    if threads == 1 {
        let mut rows: Vec<&mut [C4]> = spec.iter_mut().map(|v| &mut v[..]).collect();
        pass1(sh, &mut rows, 0, &mut workers[0]);
    } else {
        let mut chunks: Vec<Vec<&mut [C4]>> = (0..threads).map(|_| Vec::new()).collect();
        for field in spec.iter_mut() {
            for (t, c) in field.chunks_mut(per * n).enumerate() {
                chunks[t].push(c);
            }
        }
        std::thread::scope(|s| {
            for (t, (mut rows, worker)) in chunks.into_iter().zip(workers.iter_mut()).enumerate() {
                if rows.is_empty() {
                    continue;
                }
                s.spawn(move || pass1(sh, &mut rows, t * per, worker));
            }
        });
    }

    // Pass 2: output row groups h (z = 4h..4h+3).
    let spec: Vec<&[C4]> = spec.iter().map(|v| &v[..]).collect();
    let spec = &spec[..];
    let per = groups.div_ceil(threads);
    let rows = per * 4 * n;
    let disp = &mut frame.displacement_j[..];
    let slopes = &mut frame.slopes[..];
    let vel = frame.velocity.as_deref_mut();
    if threads == 1 {
        pass2(sh, spec, 0, disp, slopes, vel, &mut workers[0]);
    } else {
        let mut vel_chunks: Vec<Option<&mut [[f32; 4]]>> = match vel {
            Some(v) => v.chunks_mut(rows).map(Some).collect(),
            None => (0..threads).map(|_| None).collect(),
        };
        std::thread::scope(|s| {
            for (t, ((d, sl), worker)) in disp
                .chunks_mut(rows)
                .zip(slopes.chunks_mut(rows))
                .zip(workers.iter_mut())
                .enumerate()
            {
                let v = vel_chunks.get_mut(t).and_then(|v| v.take());
                s.spawn(move || pass2(sh, spec, t * per, d, sl, v, worker));
            }
        });
    }
}

/// Fills row groups `g0..` of every packed spectrum (`rows[f]` holds them for field f) and
/// transforms them along kz, in batches of [`BATCH`] row groups (filled into the worker's
/// buffers, then transformed out of place into `rows`).
fn pass1(sh: &Shared<'_>, rows: &mut [&mut [C4]], g0: usize, worker: &mut Worker) {
    let n = sh.n;
    let count = rows[0].len() / n;
    let mut r = 0;
    while r < count {
        let batch = BATCH.min(count - r);
        for q in 0..batch {
            let g = g0 + r + q;
            let o = q * n;
            if sh.fields == 6 {
                let [f0, f1, f2, f3, f4, f5] = &mut worker.inp[..] else {
                    unreachable!()
                };
                let out: [&mut [C4]; 6] = [
                    &mut f0[o..o + n],
                    &mut f1[o..o + n],
                    &mut f2[o..o + n],
                    &mut f3[o..o + n],
                    &mut f4[o..o + n],
                    &mut f5[o..o + n],
                ];
                fill_group::<6>(sh, g, out);
            } else {
                let [f0, f1, f2, f3] = &mut worker.inp[..] else {
                    unreachable!()
                };
                let out: [&mut [C4]; 4] = [
                    &mut f0[o..o + n],
                    &mut f1[o..o + n],
                    &mut f2[o..o + n],
                    &mut f3[o..o + n],
                ];
                fill_group::<4>(sh, g, out);
            }
        }
        for (inp, field) in worker.inp.iter_mut().zip(rows.iter_mut()) {
            sh.fft.process_outofplace_with_scratch(
                &mut inp[..batch * n],
                &mut field[r * n..(r + batch) * n],
                &mut worker.scratch,
            );
        }
        r += batch;
    }
}

#[inline(always)]
fn l4(v: f32) -> L4 {
    Lanes::splat(v)
}

/// The packed spectra of row group g (four kx rows, all kz) at the current time; F = 4 or 6
/// fields.
#[inline]
fn fill_group<const F: usize>(sh: &Shared<'_>, g: usize, out: [&mut [C4]; F]) {
    let n = sh.n;
    let kx = sh.kx_lanes[g];
    let modes = &sh.modes[g * n..(g + 1) * n];
    let one = l4(1.0);
    for b in 0..n {
        let m = &modes[b];
        let kz = l4(sh.ktab[b]);
        let mut c = [0.0f32; 4];
        let mut s = [0.0f32; 4];
        let mut om = [0.0f32; 4];
        for r in 0..4 {
            let e = sh.cs[m.w[r] as usize];
            c[r] = e[0];
            s[r] = e[1];
            om[r] = e[2];
        }
        let (c, s) = (Lanes(c), Lanes(s));
        // H = c·Σ + i·s·Δ
        let hr = c * m.sr - s * m.di;
        let hi = c * m.si + s * m.dr;
        let ik = m.inv_k;
        let kxn = kx * ik;
        let kzn = kz * ik;
        let u = kx * kxn;
        let v = kz * kzn;
        let q = kx * kzn;
        // (Dx, Dz): (i·kx/k − kz/k)·H
        out[0][b] = Complex {
            re: -(kzn * hr) - kxn * hi,
            im: kxn * hr - kzn * hi,
        };
        // (h, ∂Dx/∂z): (1 − i·kx·kz/k)·H
        out[1][b] = Complex {
            re: hr + q * hi,
            im: hi - q * hr,
        };
        // (∂h/∂x, ∂h/∂z): (i·kx − kz)·H
        out[2][b] = Complex {
            re: -(kz * hr) - kx * hi,
            im: kx * hr - kz * hi,
        };
        // (∂Dx/∂x, ∂Dz/∂z): −(kx²/k + i·kz²/k)·H
        out[3][b] = Complex {
            re: v * hi - u * hr,
            im: -(u * hi) - v * hr,
        };
        if F == 6 {
            // V = ∂H/∂t = iω(c·Δ + i·s·Σ)
            let om = Lanes(om);
            let vr = -(om * (c * m.di + s * m.sr));
            let vi = om * (c * m.dr - s * m.si);
            // (∂h/∂t, ∂Dx/∂t): (1 − kx/k)·V ; (∂Dz/∂t, 0): i·(kz/k)·V
            let f = one - kxn;
            out[4 % F][b] = Complex {
                re: f * vr,
                im: f * vi,
            };
            out[5 % F][b] = Complex {
                re: -(kzn * vi),
                im: kzn * vr,
            };
        }
    }
}

/// 4×4 transpose of lanes: out[s].0[r] = inp[r].0[s]. Pure data movement (so it cannot
/// change a bit of the result); SSE shuffles on x86-64, plain moves elsewhere.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn transpose4(inp: [L4; 4]) -> [L4; 4] {
    use core::arch::x86_64::*;
    // SAFETY: SSE is part of the x86-64 baseline; `Lanes<4>` is `repr(C, align(16))` around
    // `[f32; 4]`, the same size and layout as `__m128`.
    #[allow(unused_unsafe)]
    unsafe {
        let r: [__m128; 4] = core::mem::transmute(inp);
        let t0 = _mm_unpacklo_ps(r[0], r[1]);
        let t1 = _mm_unpacklo_ps(r[2], r[3]);
        let t2 = _mm_unpackhi_ps(r[0], r[1]);
        let t3 = _mm_unpackhi_ps(r[2], r[3]);
        core::mem::transmute([
            _mm_movelh_ps(t0, t1),
            _mm_movehl_ps(t1, t0),
            _mm_movelh_ps(t2, t3),
            _mm_movehl_ps(t3, t2),
        ])
    }
}

/// 4×4 transpose of lanes (portable version).
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn transpose4(inp: [L4; 4]) -> [L4; 4] {
    let [a, b, c, d] = [inp[0].0, inp[1].0, inp[2].0, inp[3].0];
    [
        Lanes([a[0], b[0], c[0], d[0]]),
        Lanes([a[1], b[1], c[1], d[1]]),
        Lanes([a[2], b[2], c[2], d[2]]),
        Lanes([a[3], b[3], c[3], d[3]]),
    ]
}

/// Output row groups `h0..` (as many as `disp` holds, four rows each): gathers and
/// transposes the row-transformed spectra, transforms along kx and unpacks.
fn pass2(
    sh: &Shared<'_>,
    spec: &[&[C4]],
    h0: usize,
    disp: &mut [[f32; 4]],
    slopes: &mut [[f32; 4]],
    mut vel: Option<&mut [[f32; 4]]>,
    worker: &mut Worker,
) {
    let n = sh.n;
    let count = disp.len() / (4 * n);
    let mut h = 0;
    while h < count {
        let batch = BATCH.min(count - h);
        // Gather: for field f, column block z = 4(h0+h+q)..+4, all row groups g.
        for (f, cols) in spec.iter().zip(worker.inp.iter_mut()) {
            for g in 0..n / 4 {
                for q in 0..batch {
                    let z0 = 4 * (h0 + h + q);
                    let src = &f[g * n + z0..g * n + z0 + 4];
                    let re = transpose4([src[0].re, src[1].re, src[2].re, src[3].re]);
                    let im = transpose4([src[0].im, src[1].im, src[2].im, src[3].im]);
                    let dst = &mut cols[q * n + 4 * g..q * n + 4 * g + 4];
                    for r in 0..4 {
                        dst[r] = Complex {
                            re: re[r],
                            im: im[r],
                        };
                    }
                }
            }
        }
        for (inp, out) in worker.inp.iter_mut().zip(worker.out.iter_mut()) {
            sh.fft.process_outofplace_with_scratch(
                &mut inp[..batch * n],
                &mut out[..batch * n],
                &mut worker.scratch,
            );
        }
        for q in 0..batch {
            let o = (h + q) * 4 * n;
            let c = &worker.out;
            unpack_group(
                sh.lambda,
                [
                    &c[0][q * n..(q + 1) * n],
                    &c[1][q * n..(q + 1) * n],
                    &c[2][q * n..(q + 1) * n],
                    &c[3][q * n..(q + 1) * n],
                ],
                n,
                &mut disp[o..o + 4 * n],
                &mut slopes[o..o + 4 * n],
            );
            if let Some(v) = vel.as_deref_mut() {
                let lam = l4(sh.lambda);
                let (p5, p6) = (&c[4][q * n..(q + 1) * n], &c[5][q * n..(q + 1) * n]);
                let out = &mut v[o..o + 4 * n];
                for x in 0..n {
                    let t = transpose4([lam * p5[x].im, p5[x].re, lam * p6[x].re, l4(0.0)]);
                    for s in 0..4 {
                        out[s * n + x] = t[s].0;
                    }
                }
            }
        }
        h += batch;
    }
}

/// The four rows of `v` (`4 * n` long), each exactly `n` long (so indexing them by x < n
/// needs no bounds checks).
#[inline(always)]
fn rows4<T>(v: &mut [T], n: usize) -> [&mut [T]; 4] {
    let (a, rest) = v[..4 * n].split_at_mut(n);
    let (b, rest) = rest.split_at_mut(n);
    let (c, d) = rest.split_at_mut(n);
    [a, b, c, d]
}

/// Height, displacement, Jacobian and normal of four output rows (lanes = rows).
#[inline]
fn unpack_group(
    lambda: f32,
    p: [&[C4]; 4],
    n: usize,
    disp: &mut [[f32; 4]],
    slopes: &mut [[f32; 4]],
) {
    let lam = l4(lambda);
    let one = l4(1.0);
    let [p0, p1, p2, p3] = [&p[0][..n], &p[1][..n], &p[2][..n], &p[3][..n]];
    let [d0, d1, d2, d3] = rows4(disp, n);
    let [s0, s1, s2, s3] = rows4(slopes, n);
    for x in 0..n {
        let (dx, dz) = (p0[x].re, p0[x].im);
        let (h, dxz) = (p1[x].re, p1[x].im);
        let (hx, hz) = (p2[x].re, p2[x].im);
        let (dxx, dzz) = (p3[x].re, p3[x].im);
        let a = one + lam * dxx;
        let b = one + lam * dzz;
        let c = lam * dxz;
        let j = a * b - c * c;
        // Normal (unnormalised) of the displaced surface: ∂P/∂z × ∂P/∂x = (nx, J, nz).
        let nx = c * hz - b * hx;
        let nz = c * hx - a * hz;
        let d = transpose4([lam * dx, h, lam * dz, j]);
        let s = transpose4([hx, hz, nx, nz]);
        d0[x] = d[0].0;
        d1[x] = d[1].0;
        d2[x] = d[2].0;
        d3[x] = d[3].0;
        s0[x] = s[0].0;
        s1[x] = s[1].0;
        s2[x] = s[2].0;
        s3[x] = s[3].0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rustfft::num_complex::Complex32;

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
