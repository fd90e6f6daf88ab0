// The wave field for the water surface pass (water/interaction): [h, ∂h/∂x, ∂h/∂z, 0] per
// cell, the slopes per cell (central differences, still water outside the grid); water.wgsl
// divides them by the cell size.

struct Step {
    grid: vec4i,
    coef: vec4f,
    border: vec4f,
    pushers: array<vec4f, 16>,
};

@group(0) @binding(0) var<storage, read> step: Step;
@group(0) @binding(1) var<storage, read> state: array<vec2f>;
@group(0) @binding(2) var<storage, read_write> surface: array<vec4f>;

fn h_at(i: i32, j: i32, n: i32) -> f32 {
    let inside = i >= 0 && j >= 0 && i < n && j < n;
    return select(0.0, state[clamp(j, 0, n - 1) * n + clamp(i, 0, n - 1)].x, inside);
}

@compute @workgroup_size(8, 8)
fn publish(@builtin(global_invocation_id) gid: vec3u) {
    let n = step.grid.x;
    let i = i32(gid.x);
    let j = i32(gid.y);
    if (i >= n || j >= n) { return; }
    let sx = 0.5 * (h_at(i + 1, j, n) - h_at(i - 1, j, n));
    let sz = 0.5 * (h_at(i, j + 1, n) - h_at(i, j - 1, n));
    surface[j * n + i] = vec4f(h_at(i, j, n), sx, sz, 0.0);
}
