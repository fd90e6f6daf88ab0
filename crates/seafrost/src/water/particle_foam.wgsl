// The particles' foam map (water/particle_foam.rs): each frame, the foam that particles dying
// in the water added to a cell (fixed-point counts, atomics of particles.simulate) joins the
// cell's level, and every level decays; the header tells water.wgsl where the window is.

struct FoamParams {
    window: vec4f, // centre x, z (m), cell size (m), cells per side
    decay: vec4f,  // factor this frame, value of one count, unused, unused
};

@group(0) @binding(0) var<uniform> params: FoamParams;
@group(0) @binding(1) var<storage, read_write> counts: array<atomic<u32>>;
// [centre x, centre z, cell, n, then n² levels]
@group(0) @binding(2) var<storage, read_write> levels: array<f32>;

@compute @workgroup_size(64)
fn decay(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    let n = u32(params.window.w);
    if (i == 0u) {
        levels[0] = params.window.x;
        levels[1] = params.window.y;
        levels[2] = params.window.z;
        levels[3] = params.window.w;
    }
    if (i >= n * n) { return; }
    let c = atomicExchange(&counts[i], 0u);
    levels[4u + i] = levels[4u + i] * params.decay.x + f32(c) * params.decay.y;
}
