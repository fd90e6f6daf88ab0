//! Shared helpers: an independent f64 reference of the Tessendorf fields.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;
use seafrost_ocean::Ocean;

/// H(k, t) from the public initial amplitudes and dispersion, layout `a * N + b` (kx index a).
pub fn spectrum_at(ocean: &Ocean, t: f64) -> Vec<Complex64> {
    let n = ocean.size();
    let h0 = ocean.initial_amplitudes();
    let mut out = vec![Complex64::new(0.0, 0.0); n * n];
    for a in 0..n {
        for b in 0..n {
            let [kx, kz] = ocean.wave_vector(a, b);
            let w = ocean.spectrum().omega((kx * kx + kz * kz).sqrt());
            let e = Complex64::from_polar(1.0, w * t);
            let p = h0[a * n + b];
            let m = h0[((n - a) % n) * n + (n - b) % n];
            let h = Complex64::new(p[0] as f64, p[1] as f64) * e
                + Complex64::new(m[0] as f64, -m[1] as f64) * e.conj();
            out[a * n + b] = h;
        }
    }
    out
}

/// Unnormalised inverse 2D DFT of a spectrum in layout `a * N + b`; result in layout
/// `j * N + i` (texel order).
pub fn ifft2(spec: &[Complex64], n: usize) -> Vec<Complex64> {
    let f = FftPlanner::<f64>::new().plan_fft_inverse(n);
    let mut buf = spec.to_vec();
    for row in buf.chunks_exact_mut(n) {
        f.process(row);
    }
    // buf[a][j]; now along a for each j.
    let mut out = vec![Complex64::new(0.0, 0.0); n * n];
    let mut col = vec![Complex64::new(0.0, 0.0); n];
    for j in 0..n {
        for a in 0..n {
            col[a] = buf[a * n + j];
        }
        f.process(&mut col);
        for i in 0..n {
            out[j * n + i] = col[i];
        }
    }
    out
}

/// Forward 2D DFT of a real texel-order field, divided by N² (so it returns H(k) for
/// h = Σ H e^{ik·x}); layout `a * N + b`.
pub fn fft2_real(field: &[f64], n: usize) -> Vec<Complex64> {
    let f = FftPlanner::<f64>::new().plan_fft_forward(n);
    // texel order j*N+i; transform along i (x) for each row j, then along j.
    let mut buf: Vec<Complex64> = field.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    for row in buf.chunks_exact_mut(n) {
        f.process(row);
    }
    let mut out = vec![Complex64::new(0.0, 0.0); n * n];
    let mut col = vec![Complex64::new(0.0, 0.0); n];
    let scale = 1.0 / (n * n) as f64;
    for a in 0..n {
        for j in 0..n {
            col[j] = buf[j * n + a];
        }
        f.process(&mut col);
        for b in 0..n {
            out[a * n + b] = col[b] * scale;
        }
    }
    out
}

/// The eight reference fields (h, Dx, Dz, ∂h/∂x, ∂h/∂z, ∂Dx/∂x, ∂Dz/∂z, ∂Dx/∂z), each as the
/// full complex inverse transform (so the imaginary residue can be checked).
pub fn reference_fields(ocean: &Ocean, t: f64) -> Vec<Vec<Complex64>> {
    let n = ocean.size();
    let h = spectrum_at(ocean, t);
    let i = Complex64::new(0.0, 1.0);
    let factor = |which: usize, kx: f64, kz: f64| -> Complex64 {
        let k = (kx * kx + kz * kz).sqrt();
        let ik = if k > 0.0 { 1.0 / k } else { 0.0 };
        match which {
            0 => Complex64::new(1.0, 0.0),
            1 => i * kx * ik,
            2 => i * kz * ik,
            3 => i * kx,
            4 => i * kz,
            5 => Complex64::new(-kx * kx * ik, 0.0),
            6 => Complex64::new(-kz * kz * ik, 0.0),
            _ => Complex64::new(-kx * kz * ik, 0.0),
        }
    };
    (0..8)
        .map(|w| {
            let mut s = vec![Complex64::new(0.0, 0.0); n * n];
            for a in 0..n {
                for b in 0..n {
                    let [kx, kz] = ocean.wave_vector(a, b);
                    s[a * n + b] = h[a * n + b] * factor(w, kx, kz);
                }
            }
            ifft2(&s, n)
        })
        .collect()
}

/// FNV-1a over bytes.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}
