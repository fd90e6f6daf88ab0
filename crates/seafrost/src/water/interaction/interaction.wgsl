// The interactive wave field (water/interaction): iWave's step (Tessendorf 2004) with a fitted
// radial kernel for √(−∇²), Gaussian pressure patches of the bodies that push, and Cerjan's
// absorbing taper (1985). Exactly the scheme of twin.rs (its CPU twin): same taps, same order.
//
// `step_field` reads the state [h, h one step before] of the old grid (at the cell plus the
// step's shift, when the grid moved with the camera) and writes the new state; `publish`
// writes [h, ∂h/∂x, ∂h/∂z, 0] for the water surface pass (copied into a texture).

struct Step {
    grid: vec4i,            // cells per side n, shift i, shift j, pushers
    coef: vec4f,            // αΔt/2, gΔt²/dx, Δt², taps
    border: vec4f,          // border cells, border damping·Δt, uniform force (m/s²), unused
    pushers: array<vec4f, 16>, // centre (cells), σ (cells), strength (m/s²)
};

@group(0) @binding(0) var<storage, read> step: Step;
@group(0) @binding(1) var<storage, read> taps: array<vec4f>; // di, dj, w, 0
@group(0) @binding(2) var<storage, read> src: array<vec2f>;
@group(0) @binding(3) var<storage, read_write> dst: array<vec2f>;

// h of the old grid at (i, j); still water outside.
fn h_at(i: i32, j: i32, n: i32) -> f32 {
    let inside = i >= 0 && j >= 0 && i < n && j < n;
    let c = clamp(j, 0, n - 1) * n + clamp(i, 0, n - 1);
    return select(0.0, src[c].x, inside);
}

// A pusher's weight at cell (i, j): a Gaussian of σ less a quarter of one of 2σ (no net
// force), cut at 6σ (twin.rs `push_weight`).
fn push_weight(p: vec4f, i: i32, j: i32) -> f32 {
    let d = vec2f(f32(i), f32(j)) - p.xy;
    let r2 = dot(d, d);
    let s2 = p.z * p.z;
    let w = exp(-r2 / (2.0 * s2)) - 0.25 * exp(-r2 / (8.0 * s2));
    return select(0.0, w, r2 < 36.0 * s2);
}

@compute @workgroup_size(8, 8)
fn step_field(@builtin(global_invocation_id) gid: vec3u) {
    let n = step.grid.x;
    let i = i32(gid.x);
    let j = i32(gid.y);
    if (i >= n || j >= n) { return; }
    let oi = i + step.grid.y;
    let oj = j + step.grid.z;
    var v = 0.0;
    let count = i32(step.coef.w);
    for (var t = 0; t < count; t++) {
        let k = taps[t];
        v += k.z * h_at(oi + i32(k.x), oj + i32(k.y), n);
    }
    let inside = oi >= 0 && oj >= 0 && oi < n && oj < n;
    let here = select(vec2f(0.0), src[clamp(oj, 0, n - 1) * n + clamp(oi, 0, n - 1)], inside);
    var f = step.border.z;
    for (var p = 0; p < step.grid.w; p++) {
        let q = step.pushers[p];
        f -= q.w * push_weight(q, i, j);
    }
    let a = step.coef.x;
    let next = (2.0 * here.x - (1.0 - a) * here.y - step.coef.y * v + step.coef.z * f) / (1.0 + a);
    let d = min(min(i, n - 1 - i), min(j, n - 1 - j));
    let e = max(1.0 - f32(d) / step.border.x, 0.0);
    let taper = exp(-step.border.y * e * e);
    dst[j * n + i] = vec2f(next * taper, here.x * taper);
}
