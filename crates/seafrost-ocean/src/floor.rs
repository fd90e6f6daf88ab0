//! The FFT floor of a step, for the benchmarks: [`FftFloor`] runs exactly the rustfft calls
//! that one [`crate::Ocean::step`] makes, on buffers of the same sizes, and nothing else.
//!
//! A step is, per packed spectrum (see [`crate::Ocean`]): pass 1, N/4 lane-wise transforms
//! of length N along kz (each `Complex<Lanes<4>>` transform is four scalar transforms), out of
//! place from a worker's batch buffer into the spectrum; pass 2, N/4 more along kx, out of
//! place from a batch buffer into a worker's output buffer. That is 2N scalar length-N
//! complex transforms, one N×N complex 2-D FFT, per packed spectrum. The lone spectrum of
//! the velocities (`step::LONE`, one real field) takes fewer: N/8 + 1 in pass 1 (the two
//! self-mirrored groups and one group of each mirror pair) and N/8 in pass 2 (two output
//! blocks per transform). The floor makes the same calls with the same plan, batch size,
//! scratch and thread split, but skips the spectrum fill, the 4×4 transposes and the
//! unpacking, so `step / floor` measures what the non-FFT work costs.

use std::sync::Arc;

use rustfft::{Fft, FftPlannerScalar};

use crate::step::{C4, L4, LONE};

/// Row groups per transform call, as in the step (module `step`): one.
const BATCH: usize = 1;

/// Buffers of one floor thread: the batch input and output of each packed spectrum.
struct FloorWorker {
    scratch: Vec<C4>,
    inp: Vec<Vec<C4>>,
    out: Vec<Vec<C4>>,
}

/// The rustfft work of one step without the rest (benchmark support; not part of the
/// stable API).
#[doc(hidden)]
pub struct FftFloor {
    n: usize,
    pub(crate) fft: Arc<dyn Fft<L4>>,
    /// One N/4 × N lane array per packed spectrum, like `Ocean`'s spectra.
    spec: Vec<Vec<C4>>,
    workers: Vec<FloorWorker>,
}

impl std::fmt::Debug for FftFloor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FftFloor")
            .field("n", &self.n)
            .field("fields", &self.spec.len())
            .field("threads", &self.workers.len())
            .finish_non_exhaustive()
    }
}

impl FftFloor {
    /// The floor of an N×N step with `fields` packed spectra (`Ocean::packed_spectra`) on
    /// `threads` threads. `n` must be a power of two ≥ 16.
    pub fn new(n: usize, fields: usize, threads: usize) -> Self {
        assert!(n.is_power_of_two() && n >= 16, "n = {n}");
        let fft = FftPlannerScalar::<L4>::new().plan_fft_inverse(n);
        let scratch_len = fft.get_outofplace_scratch_len();
        // Small deterministic values: the transforms stay finite however often they run.
        let mut rng = crate::rng::SplitMix64::new(n as u64);
        let mut val = || {
            let mut v = [0.0f32; 4];
            for x in &mut v {
                *x = (rng.next_f64() - 0.5) as f32;
            }
            crate::lanes::Lanes(v)
        };
        let workers = (0..threads.max(1))
            .map(|_| FloorWorker {
                scratch: vec![C4::default(); scratch_len],
                inp: (0..fields)
                    .map(|_| {
                        (0..BATCH * n)
                            .map(|_| C4 {
                                re: val(),
                                im: val(),
                            })
                            .collect()
                    })
                    .collect(),
                out: (0..fields)
                    .map(|_| vec![C4::default(); BATCH * n])
                    .collect(),
            })
            .collect();
        let spec = (0..fields)
            .map(|f| vec![C4::default(); Self::calls(n, f, 0) * n])
            .collect();
        Self {
            n,
            fft,
            spec,
            workers,
        }
    }

    /// Lane-wise transform calls of packed spectrum `f` in `pass` (0 or 1) of a step.
    fn calls(n: usize, f: usize, pass: usize) -> usize {
        match (f == LONE, pass) {
            (false, _) => n / 4,
            (true, 0) => n / 8 + 1,
            (true, _) => n / 8,
        }
    }

    /// Scalar length-N complex transforms per run: 2N per packed spectrum (N + 4 for the
    /// lone one), four per lane-wise call.
    pub fn transforms(&self) -> usize {
        let n = self.n;
        (0..self.spec.len())
            .map(|f| 4 * (Self::calls(n, f, 0) + Self::calls(n, f, 1)))
            .sum()
    }

    /// One step's transforms.
    pub fn run(&mut self) {
        let n = self.n;
        let groups = n / 4;
        let threads = self.workers.len().min(groups / 2).max(1);
        let per = groups.div_ceil(threads) * n;
        let fft = &*self.fft;
        for pass in 0..2 {
            // Each thread owns a contiguous range of row groups of every spectrum.
            let mut chunks: Vec<Vec<&mut [C4]>> = (0..threads).map(|_| Vec::new()).collect();
            for (f, field) in self.spec.iter_mut().enumerate() {
                let len = Self::calls(n, f, pass) * n;
                for (t, c) in field[..len].chunks_mut(per).enumerate() {
                    chunks[t].push(c);
                }
            }
            let job = move |rows: Vec<&mut [C4]>, w: &mut FloorWorker| {
                for ((inp, out), field) in w.inp.iter_mut().zip(w.out.iter_mut()).zip(rows) {
                    for rows in field.chunks_mut(BATCH * n) {
                        let len = rows.len();
                        if pass == 0 {
                            // Pass 1: batch buffer → spectrum rows.
                            fft.process_outofplace_with_scratch(
                                &mut inp[..len],
                                rows,
                                &mut w.scratch,
                            );
                        } else {
                            // Pass 2: spectrum rows
                            // → batch output buffer.
                            fft.process_outofplace_with_scratch(
                                rows,
                                &mut out[..len],
                                &mut w.scratch,
                            );
                        }
                    }
                }
            };
            if threads == 1 {
                let rows = chunks.pop().expect("one chunk");
                job(rows, &mut self.workers[0]);
            } else {
                std::thread::scope(|s| {
                    for (rows, w) in chunks.into_iter().zip(self.workers.iter_mut()) {
                        s.spawn(move || job(rows, w));
                    }
                });
            }
        }
    }
}
