// seafrost-ocean: the low-spec ocean, a sum of directional sines with Gerstner (choppy)
// displacement. Crysis ran "a sum of sin waves" on lower hardware and did "the same math as in
// the vertex shader on the CPU" for physics; `seafrost_ocean::eval_sines` is the CPU twin of
// `ocean_sines` below, term by term and in the same order.
//
// Include this file in a shader module (it is `seafrost_ocean::SINES_WGSL`). It declares the
// uniform `ocean_sines_waves` at @group(2) @binding(0); `seafrost_ocean::sines_wgsl_with_binding`
// returns a copy with another group and binding. Fill it from `seafrost_ocean::SinesUniform`
// (bytemuck::bytes_of), 2064 bytes.
//
// For wave i with unit direction d, wavenumber k, angular frequency ω, amplitude a, phase φ
// and choppiness c, at undisplaced horizontal position p and time t:
//   θ  = k·(d·p) − ω·t + φ
//   h  = Σ a·cos θ                      (height)
//   D  = Σ −c·a·d·sin θ                 (horizontal displacement: sharp crests, flat troughs)
//   the vertex is drawn at (p.x + D.x, h, p.y + D.y)   (p.y is world z)
//   J  = (1 + ∂Dx/∂x)(1 + ∂Dz/∂z) − (∂Dx/∂z)²   (< 0 where the surface folds)
//   n  = normalize(∂P/∂z × ∂P/∂x)       (exact normal of the displaced surface)
//
// Precision: θ is f32; keep |k·(d·p)| and |ω·t| moderate (positions relative to a nearby
// origin, t relative to the epoch passed to `SinesOcean::uniform`).

const SINES_MAX_WAVES: u32 = 64u;

struct SineWave {
    dir: vec2<f32>,
    k: f32,
    omega: f32,
    amplitude: f32,
    phase: f32,
    chop: f32,
    pad: f32,
}

struct SinesUniform {
    count: u32,
    // No member name ends in a digit: naga's WGSL writer would rename it (`pad0_`), and
    // seafrost composes this file as a shared module (naga_oil writes such headers back).
    pad_a: u32,
    pad_b: u32,
    pad_c: u32,
    waves: array<SineWave, 64>,
}

struct SinesSample {
    // (Dx, h, Dz): add to (p.x, 0, p.y) to get the displaced vertex position.
    offset: vec3<f32>,
    // Jacobian of the horizontal displacement (foam where it is small or negative).
    jacobian: f32,
    // Unit normal of the displaced surface.
    normal: vec3<f32>,
}

@group(2) @binding(0) var<uniform> ocean_sines_waves: SinesUniform;

// The sum of sines at undisplaced horizontal position p = (x, z) and time t (seconds).
fn ocean_sines(p: vec2<f32>, t: f32) -> SinesSample {
    var h = 0.0;
    var dx = 0.0;
    var dz = 0.0;
    var hx = 0.0;
    var hz = 0.0;
    var dxx = 0.0;
    var dzz = 0.0;
    var dxz = 0.0;
    let count = min(ocean_sines_waves.count, SINES_MAX_WAVES);
    for (var i = 0u; i < count; i = i + 1u) {
        let w = ocean_sines_waves.waves[i];
        let theta = w.k * (w.dir.x * p.x + w.dir.y * p.y) - w.omega * t + w.phase;
        let s = sin(theta);
        let c = cos(theta);
        let a = w.amplitude;
        let ca = w.chop * a;
        let ak = a * w.k;
        let cak = ca * w.k;
        h = h + a * c;
        dx = dx - ca * w.dir.x * s;
        dz = dz - ca * w.dir.y * s;
        hx = hx - ak * w.dir.x * s;
        hz = hz - ak * w.dir.y * s;
        dxx = dxx - cak * w.dir.x * w.dir.x * c;
        dzz = dzz - cak * w.dir.y * w.dir.y * c;
        dxz = dxz - cak * w.dir.x * w.dir.y * c;
    }
    let ja = 1.0 + dxx;
    let jb = 1.0 + dzz;
    let jac = ja * jb - dxz * dxz;
    let n = vec3<f32>(dxz * hz - jb * hx, jac, dxz * hx - ja * hz);
    var out: SinesSample;
    out.offset = vec3<f32>(dx, h, dz);
    out.jacobian = jac;
    out.normal = normalize(n);
    return out;
}
