// The water surface's uniform, the bindings of group 1 that its vertex stage reads, and the
// displaced surface point (water/mod.rs builds the group; `water.surface` and `water.rollers`
// draw with it).
#define_import_path seafrost::water

#import seafrost::waterline::displacement_bilinear
#import seafrost::shore::{ShoreWave, shore_fft_fade}

struct Water {
    // xy = snapped grid centre (world xz), z = snapped yaw (rad), w = sea level
    grid: vec4f,
    // x = patch size L (m), y = grid size N, z = 1/N, w = choppiness already applied (1) or not
    tile: vec4f,
    // x = displacement fade start spacing (m), y = fade end spacing, z = time (s), w = epoch of the sines (s)
    fade: vec4f,
    // rgb = absorption coefficients (1/m), w = soft intersection depth (m)
    absorption: vec4f,
    // rgb = scattering colour, w = crest scattering strength
    scatter: vec4f,
    // x = refraction strength, y = dispersion (relative spread of R,G,B offsets),
    // z = reflection distortion, w = planar reflection available (1) or not
    optics: vec4f,
    // x = wave foam height threshold (m), y = foam J threshold, z = shore foam width (m),
    // w = foam strength
    foam: vec4f,
    // x = detail normal strength, y = sun glitter roughness, z = max wave height (m), w = flags
    // (bit 0 refraction on, bit 1 dispersion on, bit 2 foam on, bit 3 shore on, bit 4 detail on)
    misc: vec4f,
    // the 4 detail layers: xy = scroll velocity (uv/s), z = scale (1/m), w = weight
    layers: array<vec4f, 4>,
    // viewport of the refraction/reflection textures: xy = 1/size of reflection target
    reflection: vec4f,
    // the wave field (water/interaction): xy = world xz of cell (0, 0), z = cell size (m),
    // w = cells per side (0: none)
    interaction: vec4f,
    // the shore waves (water/shore): [origin x, origin z, cell (m), 1 (0: none)],
    // [cos ωt, sin ωt, hand-over depth (m), breaking foam]
    shore: array<vec4f, 2>,
    // the decal map (water/decals): xy = world xz of texel (0, 0)'s corner, z = cell (m),
    // w = cells per side (0: no decals this frame)
    decals: vec4f,
    // the surface one frame before, for its own motion (`water.surface`'s second target):
    // xy = the swell's phase (cos, sin of ω(t − dt)), z = the sines' time then (relative to
    // their epoch), w = 1 when the displacement's rows N..2N hold the previous frame (0: no
    // motion)
    prev: vec4f,
    // xy = how far the waves' slope pattern drifts over the frame (m, world xz): their mean
    // phase velocity × dt (`textures::pattern_drift`), zw unused
    drift: vec4f,
};

@group(1) @binding(0) var<uniform> water: Water;
// Rgba32Float [λDx, h, λDz, J], N × 2N: rows 0..N now, rows N..2N one frame before (the
// frame at t − dt that floating objects' previous poses read; the surface's own motion).
// Every reader wraps its rows modulo N, so only `sample_prev_displacement` sees the second.
// (One texture, not two: GL's 16 texture units are all bound in `water.surface`.)
@group(1) @binding(1) var displacement: texture_2d<f32>;
@group(1) @binding(4) var foam_tex: texture_2d<f32>;       // Rgba8 mips, r = foam pattern
@group(1) @binding(8) var repeat_sampler: sampler;
// The wave field that floating objects push (water/interaction): [h, ∂h/∂x, ∂h/∂z] per cell,
// the slopes per cell.
@group(1) @binding(11) var interaction_tex: texture_2d<f32>;
// The shore waves' two textures (water/shore, seafrost::shore): [Re A, Im A, λ, depth] and
// [direction x, direction z, k, breaking]; 1×1 stand-ins without a field.
@group(1) @binding(12) var shore0: texture_2d<f32>;
@group(1) @binding(13) var shore1: texture_2d<f32>;

// The wave field at world (x, z): [h (m), ∂h/∂x, ∂h/∂z], bilinear; 0 outside its grid.
fn interaction_at(p: vec2f) -> vec3f {
    let w = water.interaction;
    let n = i32(w.w);
    let u = (p - w.xy) / max(w.z, 1e-6);
    let i0 = floor(u);
    let f = u - i0;
    let i = clamp(vec2i(i0), vec2i(0), vec2i(max(n - 2, 0)));
    let a = mix(textureLoad(interaction_tex, i, 0), textureLoad(interaction_tex, i + vec2i(1, 0), 0), f.x);
    let b = mix(textureLoad(interaction_tex, i + vec2i(0, 1), 0), textureLoad(interaction_tex, i + vec2i(1, 1), 0), f.x);
    let v = mix(a, b, f.y).xyz * vec3f(1.0, 1.0 / max(w.z, 1e-6), 1.0 / max(w.z, 1e-6));
    let inside = n > 1 && all(u >= vec2f(0.0)) && all(u < vec2f(f32(n - 1)));
    return select(vec3f(0.0), v, inside);
}

fn sample_displacement(p: vec2f) -> vec4f {
    return displacement_bilinear(displacement, p, water.tile.x, water.tile.y);
}

// `sample_displacement` one frame before: the same bilinear lookup in rows N..2N.
fn sample_prev_displacement(p: vec2f) -> vec4f {
    let n = i32(water.tile.y);
    let u = p / water.tile.x * water.tile.y;
    let i0 = floor(u);
    let f = u - i0;
    let a = ((vec2i(i0) % n) + n) % n;
    let b = (a + vec2i(1)) % n;
    let t00 = textureLoad(displacement, vec2i(a.x, a.y + n), 0);
    let t10 = textureLoad(displacement, vec2i(b.x, a.y + n), 0);
    let t01 = textureLoad(displacement, vec2i(a.x, b.y + n), 0);
    let t11 = textureLoad(displacement, vec2i(b.x, b.y + n), 0);
    return mix(mix(t00, t10, f.x), mix(t01, t11, f.x), f.y);
}

// The displaced surface over the grid point `p` (world x, z): the FFT ocean's (or the sines')
// displacement `d` [x, h, z, J], scaled by the grid's distance `fade` and faded out toward
// the waterline, plus the shore's swell `sh` there (`shore_wave` at p, which the callers
// also need) and the wave field's height.
fn surface_point(p: vec2f, d: vec4f, fade: f32, sh: ShoreWave) -> vec3f {
    let ff = fade * shore_fft_fade(sh.depth, water.shore[1].z);
    return vec3f(p.x + d.x * ff + sh.displacement.x,
        water.grid.w + d.y * ff + sh.height + interaction_at(p).x, p.y + d.z * ff + sh.displacement.y);
}
