// The shore waves (water/shore): the swell of seafrost-ocean's `shore` over the terrain, read
// from its two RGBA32F textures with the manual bilinear filter of `ShoreWaves::sample` (the
// CPU twin; keep the two in step).
//   t0: [Re A, Im A, λ, depth], A = a e^{iφ} the complex amplitude (0 on land)
//   t1: [direction x, direction z, k, breaking]
//   grid: [origin x, origin z, cell (m), 1 (0: no field)]; the cells are the textures' texels
//   phase: [cos ωt, sin ωt, fft_depth (m), foam]
#define_import_path seafrost::shore

struct ShoreWave {
    // height above the sea level (m), horizontal displacement (x, z)
    height: f32,
    displacement: vec2f,
    // ∂h/∂x, ∂h/∂z
    slope: vec2f,
    // 0 (not breaking) ..= 1
    breaking: f32,
    // the water's depth there (m); a large value outside the field
    depth: f32,
    // the unit direction the swell travels there (x, z); +x outside the field
    direction: vec2f,
};

fn shore_wave(t0: texture_2d<f32>, t1: texture_2d<f32>, grid: vec4f, phase: vec4f, p: vec2f) -> ShoreWave {
    // No early return (lavapipe miscompiles one ahead of the water's derivatives): every
    // lookup is clamped into the grid and the result selected.
    var o: ShoreWave;
    let n = vec2i(textureDimensions(t0));
    let f = (p - grid.xy) / max(grid.z, 1e-6);
    let inside = grid.w > 0.5 && all(n > vec2i(1)) && all(f >= vec2f(0.0)) && all(f <= vec2f(n - vec2i(1)));
    let i0 = clamp(vec2i(floor(f)), vec2i(0), max(n - vec2i(2), vec2i(0)));
    let uv = f - vec2f(i0);
    let a00 = textureLoad(t0, i0, 0);
    let a10 = textureLoad(t0, i0 + vec2i(1, 0), 0);
    let a01 = textureLoad(t0, i0 + vec2i(0, 1), 0);
    let a11 = textureLoad(t0, i0 + vec2i(1, 1), 0);
    let b00 = textureLoad(t1, i0, 0);
    let b10 = textureLoad(t1, i0 + vec2i(1, 0), 0);
    let b01 = textureLoad(t1, i0 + vec2i(0, 1), 0);
    let b11 = textureLoad(t1, i0 + vec2i(1, 1), 0);
    let w00 = (1.0 - uv.x) * (1.0 - uv.y);
    let w10 = uv.x * (1.0 - uv.y);
    let w01 = (1.0 - uv.x) * uv.y;
    let w11 = uv.x * uv.y;
    let a = a00 * w00 + a10 * w10 + a01 * w01 + a11 * w11;
    let b = b00 * w00 + b10 * w10 + b01 * w01 + b11 * w11;
    // A e^{−iωt}
    let re = a.x * phase.x + a.y * phase.y;
    let im = a.y * phase.x - a.x * phase.y;
    let dir = b.xy / max(length(b.xy), 1e-6);
    o.height = select(0.0, re, inside);
    o.displacement = select(vec2f(0.0), -a.z * im * dir, inside);
    o.slope = select(vec2f(0.0), -b.z * im * dir, inside);
    o.breaking = select(0.0, b.w, inside);
    o.depth = select(1e6, a.w, inside);
    o.direction = select(vec2f(1.0, 0.0), dir, inside);
    return o;
}

// How much of the FFT ocean's displacement stays at depth `depth` (m): none at the waterline,
// all from `fft_depth` down.
fn shore_fft_fade(depth: f32, fft_depth: f32) -> f32 {
    return smoothstep(0.0, max(fft_depth, 1e-3), depth);
}
