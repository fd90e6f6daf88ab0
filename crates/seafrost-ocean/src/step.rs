//! One step of the ocean, after the rotation table: pass 1 (the packed spectra of a row
//! group, transformed along kz and transposed into pass-2 order) and pass 2 (transform
//! along kx, unpack), on one or several threads. The algorithm is described on [`crate::Ocean`]; this module is how it is
//! laid out in memory and split into work.
//!
//! # Row groups
//!
//! Every packed spectrum is stored as N/4 *row groups* × N columns of `Complex<Lanes<4>>`:
//! lane r of group g is spectrum row (kx index) `rows[g][r]`. Pass 2 transposes 4×4 blocks
//! and writes each row to its place in the kx sequence, so the rows of a group need not be
//! adjacent, and they are chosen so that half of pass 1 costs only additions:
//!
//! * every field is real, so its spectrum is Hermitian, F(−k) = F(k)*, and H(−k) = H(k)*
//!   (bit for bit: Σ(−k) = Σ(k)*, Δ(−k) = −Δ(k)* are stored exactly so, and negating an
//!   operand of × or + negates the rounded result);
//! * groups come in *mirror pairs* G = (a₀, a₁, a₂, a₃), G' = (N−a₀, N−a₁, N−a₂, N−a₃): the
//!   mode of G' at column N−b is −k of the mode of G at column b, lane for lane. The products
//!   that make G's packed values at b (kx·H, kz/k·H, …) also make G''s at N−b, with other
//!   signs; [`Terms`] computes them once and [`Terms::direct`] / [`Terms::mirror`] combine
//!   them. Every value is the same IEEE operation on the same operands as a direct
//!   evaluation would do (the unit tests compare all output bytes with direct evaluation);
//! * the columns b = 0 and b = N/2 are their own mirrors, so G' is evaluated directly there,
//!   and so are the two self-mirrored groups (0, N/2, N/4, 3N/4) and
//!   (N/8, 7N/8, 3N/8, 5N/8), which hold the rows without a partner (0 and the Nyquist row
//!   N/2). The other rows, 1…N/2−1 without the multiples of N/8, form the pairs.
//!
//! # The lone spectrum
//!
//! With velocities, the sixth packed spectrum holds one real field, ∂Dz/∂t, and would waste
//! half of its transforms. It uses its own Hermitian symmetry instead ([`write_lone`]): a
//! pair's mirror group is the conjugate of its first after pass 1, and two output rows z and
//! z + N/2 share a pass-2 transform as real and imaginary part. It is stored as N/8 blocks.
//!
//! # Work units and threads
//!
//! Pass 1 has one unit per self-mirrored group and one per pair: it fills and transforms
//! them, then transposes each transformed group in 4×4 blocks and writes block h (output rows z = 4h..4h+3) to `spec[f][h·N + kx]`, so that pass 2
//! finds each of its kx sequences contiguous and transforms it from there, with no gather,
//! like the FFT floor. Pass 2 has one unit per two blocks of four output rows, h and
//! h + N/8 (the two that share the lone spectrum's block h). Threads claim units from an atomic counter, so a thread that the
//! operating system holds back (a busy machine) does not hold up the others: whoever is
//! running takes the next unit. Which thread runs a unit never changes its bytes.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use rustfft::Fft;
use rustfft::num_complex::Complex;

use crate::frame::OceanFrame;
use crate::lanes::Lanes;

pub(crate) type L4 = Lanes<4>;
pub(crate) type C4 = Complex<L4>;

/// Constants of four modes (the four rows of a group, one kz index).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct ModeGroup {
    /// Σ = h̃₀(k) + h̃₀*(−k), real and imaginary parts
    pub sr: L4,
    pub si: L4,
    /// Δ = h̃₀(k) − h̃₀*(−k)
    pub dr: L4,
    pub di: L4,
    /// 1/|k| (0 at k = 0)
    pub inv_k: L4,
    /// indices into the rotation table
    pub w: [u32; 4],
}

/// The rows of each group (see the module docs): self-mirrored groups 0 and 1, then the
/// pairs (2, 3), (4, 5), … with `rows[2p + 3][r] = N − rows[2p + 2][r]`.
pub(crate) fn group_rows(n: usize) -> Vec<[usize; 4]> {
    let e = n / 8;
    let mut rows = vec![[0, n / 2, n / 4, 3 * n / 4], [e, 7 * e, 3 * e, 5 * e]];
    let rest: Vec<usize> = (1..n / 2).filter(|a| a % e != 0).collect();
    for c in rest.chunks_exact(4) {
        let g = [c[0], c[1], c[2], c[3]];
        rows.push(g);
        rows.push(g.map(|a| n - a));
    }
    debug_assert_eq!(rows.len(), n / 4);
    rows
}

/// Pass-1 units: (first group, group count); self-mirrored groups alone, pairs together.
fn pass1_units(n: usize) -> impl Iterator<Item = (usize, usize)> {
    [(0, 1), (1, 1)]
        .into_iter()
        .chain((2..n / 4).step_by(2).map(|g| (g, 2)))
}

/// Read-only data of one step, shared by the threads.
pub(crate) struct Shared<'a> {
    pub n: usize,
    /// `groups × N`, group-major
    pub modes: &'a [ModeGroup],
    /// kx of the four rows of each group
    pub kx_lanes: &'a [L4],
    pub rows: &'a [[usize; 4]],
    /// wavenumber of column b
    pub ktab: &'a [f32],
    /// (cos ωt, sin ωt) per rotation-table entry, padded to a power of two
    pub cs: &'a [[f32; 2]],
    /// ω per rotation-table entry (same padding)
    pub om: &'a [f32],
    pub lambda: f32,
    /// packed spectra: 4, or 6 with velocities
    pub fields: usize,
    pub fft: &'a dyn Fft<L4>,
    /// Evaluate mirror groups from their pair (false: every group directly; for tests).
    pub mirror: bool,
}

/// Scratch space of one worker thread.
pub(crate) struct Worker {
    scratch: Vec<C4>,
    /// per packed spectrum: the 2N inputs of a pass-1 unit
    inp: Vec<Vec<C4>>,
    /// per packed spectrum: N transformed values (of one pass-1 group, or of pass 2)
    out: Vec<Vec<C4>>,
}

impl Worker {
    pub(crate) fn new(fields: usize, n: usize, scratch_len: usize) -> Self {
        Self {
            scratch: vec![C4::default(); scratch_len],
            inp: (0..fields).map(|_| vec![C4::default(); 2 * n]).collect(),
            out: (0..fields).map(|_| vec![C4::default(); n]).collect(),
        }
    }
}

/// Runs `job` on every unit, on `workers.len()` threads (the calling thread is one of them),
/// each thread claiming the next unclaimed unit until none is left.
pub(crate) fn parallel<U: Send, W: Send>(
    workers: &mut [W],
    units: Vec<U>,
    job: &(dyn Fn(U, &mut W) + Sync),
) {
    let slots: Vec<Mutex<Option<U>>> = units.into_iter().map(|u| Mutex::new(Some(u))).collect();
    let next = AtomicUsize::new(0);
    let work = |w: &mut W| {
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(slot) = slots.get(i) else { break };
            let unit = slot.lock().ok().and_then(|mut u| u.take());
            if let Some(u) = unit {
                job(u, w);
            }
        }
    };
    let Some((first, rest)) = workers.split_first_mut() else {
        return;
    };
    std::thread::scope(|s| {
        for w in rest {
            s.spawn(|| work(w));
        }
        work(first);
    });
}

/// The most packed spectra (with velocities).
const MAX_FIELDS: usize = 6;

/// The lone packed spectrum (∂Dz/∂t, 0) of the velocities: one real field, which a full
/// complex transform would waste half of. It is stored and transformed at half size
/// ([`write_lone`], [`pass2`]): N/8 blocks of N values instead of N/4.
pub(crate) const LONE: usize = 5;

/// Length of packed spectrum `f` of an N×N step.
pub(crate) fn spectrum_len(n: usize, f: usize) -> usize {
    if f == LONE { n / 8 * n } else { n / 4 * n }
}

/// The fill buffers of one pass-1 unit: `len · N` values per packed spectrum.
type Rows<'a> = [&'a mut [C4]; MAX_FIELDS];

/// Write access to the pass-2-ordered spectra during pass 1, shared by the threads.
///
/// Pass 1 of a row group produces, per packed spectrum, N values with lanes over the four
/// rows of the group; pass 2 wants, per block of four output rows z = 4h..4h+3, the N
/// values of the kx sequence with lanes over z. Pass 1 therefore transposes its output in
/// 4×4 blocks and writes block h of row a to `spec[f][h·N + a]`: the rows of one unit are
/// spread over every block h, so the units' writes interleave in memory, which no safe
/// split of the slices can express. They never overlap: every row a belongs to exactly one
/// group, and every group to exactly one unit.
struct Scatter<'a> {
    ptr: [*mut C4; MAX_FIELDS],
    /// length of each spectrum
    len: [usize; MAX_FIELDS],
    _spec: core::marker::PhantomData<&'a mut [C4]>,
}

// SAFETY: the threads write disjoint elements (see the type's docs) and nothing reads the
// spectra until `std::thread::scope` has joined them all.
unsafe impl Sync for Scatter<'_> {}

impl<'a> Scatter<'a> {
    fn new(spec: &'a mut [Vec<C4>]) -> Self {
        let mut ptr = [core::ptr::null_mut(); MAX_FIELDS];
        let mut len = [0; MAX_FIELDS];
        for ((p, l), f) in ptr.iter_mut().zip(len.iter_mut()).zip(spec.iter_mut()) {
            *l = f.len();
            *p = f.as_mut_ptr();
        }
        Self {
            ptr,
            len,
            _spec: core::marker::PhantomData,
        }
    }

    /// Writes `v` to element `i` of spectrum `f`. Callers write every element at most once
    /// per pass (see the type's docs).
    #[inline(always)]
    fn write(&self, f: usize, i: usize, v: C4) {
        assert!(i < self.len[f] && !self.ptr[f].is_null());
        // SAFETY: in bounds (checked above) of a live, exclusively borrowed allocation;
        // no other thread writes or reads element i during the pass.
        unsafe { self.ptr[f].add(i).write(v) }
    }
}

/// One step: pass 1 (fill, transforms along kz, 4×4 transposes into pass-2 order) and
/// pass 2 (transforms along kx straight from the spectra, unpack).
pub(crate) fn run(
    sh: &Shared<'_>,
    spec: &mut [Vec<C4>],
    workers: &mut [Worker],
    frame: &mut OceanFrame,
) {
    let n = sh.n;
    let threads = workers.len().clamp(1, n / 8);
    let workers = &mut workers[..threads];

    // Pass 1.
    {
        let out = Scatter::new(spec);
        if threads == 1 {
            let w = &mut workers[0];
            for (g, len) in pass1_units(n) {
                pass1(sh, g, len, &out, w);
            }
        } else {
            let units: Vec<_> = pass1_units(n).collect();
            parallel(workers, units, &|(g, len), w| pass1(sh, g, len, &out, w));
        }
    }

    // Pass 2: a unit is the output blocks h and h + N/8 (rows z = 4h..4h+3 and N/2 more),
    // each from the contiguous block of every packed spectrum, and the lone spectrum's block
    // h, which holds both.
    let n8 = n / 8;
    let mut lo: [Option<core::slice::ChunksMut<'_, C4>>; MAX_FIELDS] = Default::default();
    let mut hi: [Option<core::slice::ChunksMut<'_, C4>>; MAX_FIELDS] = Default::default();
    for (f, field) in spec.iter_mut().enumerate() {
        if f == LONE {
            lo[f] = Some(field.chunks_mut(n));
        } else {
            let (a, b) = field.split_at_mut(n8 * n);
            lo[f] = Some(a.chunks_mut(n));
            hi[f] = Some(b.chunks_mut(n));
        }
    }
    let rows = 4 * n;
    let disp = halves(&mut frame.displacement_j, n8 * rows, rows);
    let slopes = halves(&mut frame.slopes, n8 * rows, rows);
    let mut vel = frame
        .velocity
        .as_deref_mut()
        .map(|v| halves(v, n8 * rows, rows));
    let units = disp.zip(slopes).map(|((d0, d1), (s0, s1))| Pass2 {
        inp: [next(&mut lo), next(&mut hi)],
        disp: [d0, d1],
        slopes: [s0, s1],
        vel: vel.as_mut().and_then(|v| v.next()).map(|(v0, v1)| [v0, v1]),
    });
    if threads == 1 {
        let w = &mut workers[0];
        for u in units {
            pass2(sh, u, w);
        }
    } else {
        let units: Vec<_> = units.collect();
        parallel(workers, units, &|u, w| pass2(sh, u, w));
    }
}

/// The chunks of `v` before `mid` paired with those after it.
fn halves(
    v: &mut [[f32; 4]],
    mid: usize,
    chunk: usize,
) -> impl Iterator<Item = (&mut [[f32; 4]], &mut [[f32; 4]])> {
    let (a, b) = v.split_at_mut(mid);
    a.chunks_mut(chunk).zip(b.chunks_mut(chunk))
}

/// The next block of every packed spectrum (empty where a spectrum has none).
fn next<'a>(blocks: &mut [Option<core::slice::ChunksMut<'a, C4>>; MAX_FIELDS]) -> Rows<'a> {
    let mut inp: Rows<'a> = Default::default();
    for (i, b) in inp.iter_mut().zip(blocks.iter_mut()) {
        *i = b.as_mut().and_then(|b| b.next()).unwrap_or_default();
    }
    inp
}

/// One pass-2 unit: output blocks h and h + N/8 (see [`run`]).
struct Pass2<'a> {
    /// per half: block h (or h + N/8) of every packed spectrum; the lone spectrum's block h
    /// in the first half only
    inp: [Rows<'a>; 2],
    disp: [&'a mut [[f32; 4]]; 2],
    slopes: [&'a mut [[f32; 4]]; 2],
    vel: Option<[&'a mut [[f32; 4]]; 2]>,
}

/// Fills the packed spectra of groups `g..g+len` (a self-mirrored group or a pair),
/// transforms them along kz and writes them, transposed, in pass-2 order. Each group is
/// written while its transform output is still in L1 (transforming the whole unit first and
/// writing afterwards, or tiles of eight groups, measured slower at 64² and no faster at
/// 512²).
fn pass1(sh: &Shared<'_>, g: usize, len: usize, spec: &Scatter<'_>, w: &mut Worker) {
    let n = sh.n;
    let mut fill: Rows<'_> = Default::default();
    for (o, inp) in fill.iter_mut().zip(w.inp.iter_mut()) {
        *o = &mut inp[..len * n];
    }
    match (sh.fields, len == 2 && sh.mirror) {
        (6, true) => fill_pair::<6>(sh, g, first_n(fill)),
        (_, true) => fill_pair::<4>(sh, g, first_n(fill)),
        (fields, false) => {
            for q in 0..len {
                let o = q * n..(q + 1) * n;
                let [a, b, c, d, e, f] = fill
                    .each_mut()
                    .map(|r| r.get_mut(o.clone()).unwrap_or_default());
                if fields == 6 {
                    fill_direct::<6>(sh, g + q, 0..n, 0, [a, b, c, d, e, f]);
                } else {
                    fill_direct::<4>(sh, g + q, 0..n, 0, [a, b, c, d]);
                }
            }
        }
    }
    // One transform call per group and spectrum, as the FFT floor makes them; the lone
    // spectrum of a pair only for its first group (the mirror's rows are its conjugates).
    for q in 0..len {
        let rows = sh.rows[g + q];
        for (f, (inp, out)) in w.inp.iter_mut().zip(w.out.iter_mut()).enumerate() {
            if f == LONE && q == 1 {
                continue;
            }
            let (inp, out) = (&mut inp[q * n..(q + 1) * n], &mut out[..n]);
            sh.fft
                .process_outofplace_with_scratch(inp, out, &mut w.scratch);
            if f == LONE {
                let mirror = (len == 2).then(|| sh.rows[g + 1]);
                write_lone(spec, n, out, rows, mirror);
                continue;
            }
            // Block h: lanes over the four rows × z = 4h..4h+3 → lanes over z, at kx = rows[r].
            for (h, src) in out.chunks_exact(4).enumerate() {
                let re = transpose4([src[0].re, src[1].re, src[2].re, src[3].re]);
                let im = transpose4([src[0].im, src[1].im, src[2].im, src[3].im]);
                for r in 0..4 {
                    let v = Complex {
                        re: re[r],
                        im: im[r],
                    };
                    spec.write(f, h * n + rows[r], v);
                }
            }
        }
    }
}

/// The lone spectrum of one row group after its transform along kz (`out`: P(a, z) for the
/// group's rows a in the lanes, z = 0..N), written in pass-2 order as Q(a, z) = P(a, z) +
/// i·P(a, z + N/2) for z < N/2 (blocks h < N/8). The field is real, so P is Hermitian in kx
/// (P(−a, z) = P(a, z)*) and the kx transform of Q is f(x, z) + i·f(x, z + N/2): two output
/// rows per transform. For a pair (`mirror`: the rows N − a, lane for lane) the mirror's
/// rows are written from the same P, as Q(−a, z) = P(a, z)* + i·P(a, z + N/2)*, so the
/// mirror group is not transformed at all.
fn write_lone(
    spec: &Scatter<'_>,
    n: usize,
    out: &[C4],
    rows: [usize; 4],
    mirror: Option<[usize; 4]>,
) {
    let (lo, hi) = out[..n].split_at(n / 2);
    // Row h·n + rows[r] of the lone spectrum: lane j of `re` and `im` is column j of the block.
    let put = |h: usize, rows: [usize; 4], re: [L4; 4], im: [L4; 4]| {
        let (re, im) = (transpose4(re), transpose4(im));
        for r in 0..4 {
            let v = Complex {
                re: re[r],
                im: im[r],
            };
            spec.write(LONE, h * n + rows[r], v);
        }
    };
    for (h, (p, p2)) in lo.chunks_exact(4).zip(hi.chunks_exact(4)).enumerate() {
        let re = core::array::from_fn(|j| p[j].re - p2[j].im);
        let im = core::array::from_fn(|j| p[j].im + p2[j].re);
        put(h, rows, re, im);
        if let Some(m) = mirror {
            let re = core::array::from_fn(|j| p[j].re + p2[j].im);
            let im = core::array::from_fn(|j| p2[j].re - p[j].im);
            put(h, m, re, im);
        }
    }
}

/// The first `F` of the row slices.
#[inline(always)]
fn first_n<'a, const F: usize>(rows: Rows<'a>) -> [&'a mut [C4]; F] {
    let mut it = rows.into_iter();
    core::array::from_fn(|_| it.next().unwrap_or_default())
}

#[inline(always)]
fn l4(v: f32) -> L4 {
    Lanes::splat(v)
}

/// The products shared by a mode k of a group and the mode −k of its mirror group.
struct Terms {
    hr: L4,
    hi: L4,
    /// kzn·hr, kxn·hi, kxn·hr, kzn·hi (kxn = kx/k, kzn = kz/k)
    p0: [L4; 4],
    /// q·hi, q·hr (q = kx·kz/k)
    p1: [L4; 2],
    /// kz·hr, kx·hi, kx·hr, kz·hi
    p2: [L4; 4],
    /// v·hi, u·hr, u·hi, v·hr (u = kx²/k, v = kz²/k)
    p3: [L4; 4],
    /// velocity: ∂H/∂t = (vr, vi), kx/k, kz/k
    vr: L4,
    vi: L4,
    kxn: L4,
    kzn: L4,
}

impl Terms {
    /// The mode constants `m` at row wavenumbers `kx` and column wavenumber `kz`.
    #[inline(always)]
    fn new<const F: usize>(sh: &Shared<'_>, kx: L4, m: &ModeGroup, kz: f32) -> Self {
        // The table length is a power of two, so the masked index needs no bounds check.
        let mask = sh.cs.len() - 1;
        let (cs, om) = (&sh.cs[..=mask], &sh.om[..=mask]);
        let e = m.w.map(|w| cs[w as usize & mask]);
        let c = Lanes([e[0][0], e[1][0], e[2][0], e[3][0]]);
        let s = Lanes([e[0][1], e[1][1], e[2][1], e[3][1]]);
        let kz = l4(kz);
        // H = c·Σ + i·s·Δ
        let hr = c * m.sr - s * m.di;
        let hi = c * m.si + s * m.dr;
        let ik = m.inv_k;
        let kxn = kx * ik;
        let kzn = kz * ik;
        let u = kx * kxn;
        let v = kz * kzn;
        let q = kx * kzn;
        let (vr, vi) = if F == 6 {
            // V = ∂H/∂t = iω(c·Δ + i·s·Σ)
            let om = Lanes(m.w.map(|w| om[w as usize & mask]));
            (-(om * (c * m.di + s * m.sr)), om * (c * m.dr - s * m.si))
        } else {
            (L4::default(), L4::default())
        };
        Self {
            hr,
            hi,
            p0: [kzn * hr, kxn * hi, kxn * hr, kzn * hi],
            p1: [q * hi, q * hr],
            p2: [kz * hr, kx * hi, kx * hr, kz * hi],
            p3: [v * hi, u * hr, u * hi, v * hr],
            vr,
            vi,
            kxn,
            kzn,
        }
    }

    /// The packed values at k:
    /// (Dx, Dz) = (i·kx/k − kz/k)·H, (h, ∂Dx/∂z) = (1 − i·kx·kz/k)·H,
    /// (∂h/∂x, ∂h/∂z) = (i·kx − kz)·H, (∂Dx/∂x, ∂Dz/∂z) = −(kx²/k + i·kz²/k)·H; with
    /// velocities (∂h/∂t, ∂Dx/∂t) = (1 − kx/k)·V and (∂Dz/∂t, 0) = i·(kz/k)·V.
    #[inline(always)]
    fn direct<const F: usize>(&self) -> [C4; F] {
        let (a, b, c, d) = (self.p0[0], self.p0[1], self.p0[2], self.p0[3]);
        let (g1, g2, g3, g4) = (self.p2[0], self.p2[1], self.p2[2], self.p2[3]);
        let (i1, i2, i3, i4) = (self.p3[0], self.p3[1], self.p3[2], self.p3[3]);
        let mut o = [C4::default(); F];
        o[0] = Complex {
            re: -a - b,
            im: c - d,
        };
        o[1] = Complex {
            re: self.hr + self.p1[0],
            im: self.hi - self.p1[1],
        };
        o[2] = Complex {
            re: -g1 - g2,
            im: g3 - g4,
        };
        o[3] = Complex {
            re: i1 - i2,
            im: -i3 - i4,
        };
        if F == 6 {
            let f = l4(1.0) - self.kxn;
            o[4 % F] = Complex {
                re: f * self.vr,
                im: f * self.vi,
            };
            o[5 % F] = Complex {
                re: -(self.kzn * self.vi),
                im: self.kzn * self.vr,
            };
        }
        o
    }

    /// The packed values of the mirror mode −k: the same formulas with kx, kz, kx/k, kz/k
    /// and hi negated (q, u, v, hr and 1/k unchanged), written with the products of k.
    #[inline(always)]
    fn mirror<const F: usize>(&self) -> [C4; F] {
        let (a, b, c, d) = (self.p0[0], self.p0[1], self.p0[2], self.p0[3]);
        let (g1, g2, g3, g4) = (self.p2[0], self.p2[1], self.p2[2], self.p2[3]);
        let (i1, i2, i3, i4) = (self.p3[0], self.p3[1], self.p3[2], self.p3[3]);
        let mut o = [C4::default(); F];
        // −((−kzn)·hr) − (−kxn)·(−hi), (−kxn)·hr − (−kzn)·(−hi)
        o[0] = Complex {
            re: a - b,
            im: -c - d,
        };
        // hr + q·(−hi), (−hi) − q·hr
        o[1] = Complex {
            re: self.hr - self.p1[0],
            im: -self.hi - self.p1[1],
        };
        o[2] = Complex {
            re: g1 - g2,
            im: -g3 - g4,
        };
        // v·(−hi) − u·hr, −(u·(−hi)) − v·hr
        o[3] = Complex {
            re: -i1 - i2,
            im: i3 - i4,
        };
        if F == 6 {
            // V(−k) = V(k)*; 1 − (−kx/k) = 1 + kx/k
            let f = l4(1.0) + self.kxn;
            o[4 % F] = Complex {
                re: f * self.vr,
                im: -(f * self.vi),
            };
            // −((−kzn)·(−vi)), (−kzn)·vr
            o[5 % F] = Complex {
                re: -(self.kzn * self.vi),
                im: -(self.kzn * self.vr),
            };
        }
        o
    }
}

/// Group `g` at columns `cols`, evaluated directly, into `out[f][b - cols.start + at]`.
#[inline]
fn fill_direct<const F: usize>(
    sh: &Shared<'_>,
    g: usize,
    cols: core::ops::Range<usize>,
    at: usize,
    out: [&mut [C4]; F],
) {
    let n = sh.n;
    let kx = sh.kx_lanes[g];
    let modes = &sh.modes[g * n..(g + 1) * n];
    let start = cols.start;
    for b in cols {
        let v = Terms::new::<F>(sh, kx, &modes[b], sh.ktab[b]).direct::<F>();
        for f in 0..F {
            out[f][b - start + at] = v[f];
        }
    }
}

/// A pair: group `g` into `out[f][..N]` and its mirror `g + 1` into `out[f][N..2N]`.
#[inline]
fn fill_pair<const F: usize>(sh: &Shared<'_>, g: usize, mut out: [&mut [C4]; F]) {
    let n = sh.n;
    let kx = sh.kx_lanes[g];
    let modes = &sh.modes[g * n..(g + 1) * n];
    for b in 0..n {
        let t = Terms::new::<F>(sh, kx, &modes[b], sh.ktab[b]);
        let v = t.direct::<F>();
        for f in 0..F {
            out[f][b] = v[f];
        }
        if b != 0 && b != n / 2 {
            // (not the lone spectrum: the mirror group's is never transformed, `write_lone`)
            let v = t.mirror::<F>();
            for f in 0..F.min(LONE) {
                out[f][2 * n - b] = v[f];
            }
        }
    }
    // Columns 0 and N/2 are their own mirrors: evaluate the mirror group there.
    for b in [0, n / 2] {
        let rows = out.each_mut().map(|r| &mut r[n..]);
        fill_direct::<F>(sh, g + 1, b..b + 1, b, rows);
    }
}

/// 4×4 transpose of lanes: out[s].0[r] = inp[r].0[s]. Pure data movement (so it cannot
/// change a bit of the result); SSE shuffles on x86-64, plain moves elsewhere.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn transpose4(inp: [L4; 4]) -> [L4; 4] {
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
pub(crate) fn transpose4(inp: [L4; 4]) -> [L4; 4] {
    let [a, b, c, d] = [inp[0].0, inp[1].0, inp[2].0, inp[3].0];
    [
        Lanes([a[0], b[0], c[0], d[0]]),
        Lanes([a[1], b[1], c[1], d[1]]),
        Lanes([a[2], b[2], c[2], d[2]]),
        Lanes([a[3], b[3], c[3], d[3]]),
    ]
}

/// Output blocks h and h + N/8 of the frame from their blocks of every packed spectrum (in kx
/// order with lanes over z; used as scratch by the out-of-place transforms): transforms
/// along kx and unpacks. The lone spectrum's block is transformed once for both: its real
/// part is ∂Dz/∂t of block h, its imaginary part that of block h + N/8 ([`write_lone`]).
fn pass2(sh: &Shared<'_>, u: Pass2<'_>, w: &mut Worker) {
    let n = sh.n;
    let Pass2 {
        inp: [mut lo, mut hi],
        disp,
        slopes,
        vel,
    } = u;
    if sh.fields > LONE {
        sh.fft
            .process_outofplace_with_scratch(lo[LONE], &mut w.out[LONE][..n], &mut w.scratch);
    }
    let full = sh.fields.min(LONE);
    let mut vel = vel.map(|v| v.map(Some));
    for (half, (inp, (disp, slopes))) in [&mut lo, &mut hi]
        .into_iter()
        .zip(disp.into_iter().zip(slopes))
        .enumerate()
    {
        for (inp, out) in inp.iter_mut().zip(w.out.iter_mut()).take(full) {
            sh.fft
                .process_outofplace_with_scratch(inp, &mut out[..n], &mut w.scratch);
        }
        let c = &w.out;
        unpack_group(sh.lambda, [&c[0], &c[1], &c[2], &c[3]], n, disp, slopes);
        if let Some(v) = vel.as_mut().and_then(|v| v[half].take()) {
            let lam = l4(sh.lambda);
            let [v0, v1, v2, v3] = rows4(v, n);
            for (x, (p5, p6)) in c[4][..n].iter().zip(&c[LONE][..n]).enumerate() {
                let dz = if half == 0 { p6.re } else { p6.im };
                let t = transpose4([lam * p5.im, p5.re, lam * dz, l4(0.0)]);
                v0[x] = t[0].0;
                v1[x] = t[1].0;
                v2[x] = t[2].0;
                v3[x] = t[3].0;
            }
        }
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
