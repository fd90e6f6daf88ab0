// particles.sort's size: one invocation reads the alpha lists' counts (the simulation's
// atomics, in the same command buffer) and picks the network's size P — the smallest power of
// two ≥ every list's count (at least 2), at most the layout's — then writes the indirect
// dispatches of the sort's passes: `keys` and `gather` over segments · P entries, the first
// log₂P (log₂P + 1) / 2 bitonic passes over segments · P / 2 pairs, and none for the rest.
// The sort's shaders read P from the same buffer (sort.wgsl `size`). Set up by particles/sort.rs.

// Keep in sync with `SortInfo` in particles/sort.rs.
struct SortInfo {
    camera: vec4f,
    forward: vec4f,
    counts: vec4u,   // segments, P of the layout (the largest capacity's power of two), compact, bitonic passes of that P
    segments: array<vec4u, 16>, // emitter index, first slot, capacity, unused
};

@group(0) @binding(0) var<storage, read> info: SortInfo;
@group(0) @binding(1) var<storage, read> draw_args: array<u32, 64>;
// [0] P; [4..7] keys' and gather's dispatch; [8 + 4 r ..] bitonic pass r's dispatch.
@group(0) @binding(2) var<storage, read_write> dispatch: array<u32>;

@compute @workgroup_size(1)
fn size() {
    let n = info.counts.x;
    var most = 2u;
    for (var s = 0u; s < n; s = s + 1u) {
        let seg = info.segments[s];
        most = max(most, min(draw_args[seg.x * 4u + 1u], seg.z));
    }
    var p = 2u;
    var lg = 1u;
    for (var i = 0u; i < 21u; i = i + 1u) {
        if (p < most && p < info.counts.y) {
            p = p * 2u;
            lg = lg + 1u;
        }
    }
    dispatch[0] = p;
    dispatch[4] = (n * p + 63u) / 64u;
    dispatch[5] = 1u;
    dispatch[6] = 1u;
    let used = lg * (lg + 1u) / 2u;
    for (var r = 0u; r < info.counts.w; r = r + 1u) {
        dispatch[8u + 4u * r] = select(0u, (n * p / 2u + 63u) / 64u, r < used);
        dispatch[9u + 4u * r] = 1u;
        dispatch[10u + 4u * r] = 1u;
    }
}
