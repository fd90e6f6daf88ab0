// The alpha-blended emitters' particles, back to front: a bitonic sort (Batcher 1968) of each
// alpha emitter's draw list by view distance, every list padded to the same power of two P
// and sorted as one segment of P entries (a compare distance below P never leaves its
// segment). P is this frame's (sort_size.wgsl: from the lists' counts with compacted lists,
// else the capacities'), read from `dispatch[0]`. Three entry points: `keys` (the keys of
// the lists, -1 past their counts),
// `bitonic` (one compare-and-swap pass, its (j, k) from the dynamic-offset uniform), `gather`
// (the sorted instances, for the draw). Set up by particles/sort.rs.

struct Instance {
    pos_size: vec4f,
    color: vec4f,
    misc: vec4f,
};

struct Entry {
    key: f32,
    index: u32,
};

// Keep in sync with `SortInfo` in particles/sort.rs.
struct SortInfo {
    camera: vec4f,   // xyz
    forward: vec4f,  // xyz, unit
    counts: vec4u,   // segments, P of the layout (this frame's is `dispatch[0]`), compact (1: counts from the draw args), bitonic passes of the layout's P
    segments: array<vec4u, 16>, // emitter index, first slot, capacity, unused
};

struct Pass {
    jk: vec4u, // j (compare distance), k (size of the sorted runs being merged)
};

// Read-only storage, not uniform: lavapipe would compile a shader per (j, k) it inlined
// (docs/RELIABILITY.md, "lavapipe's uniform inlining").
@group(0) @binding(0) var<storage, read> pass_: Pass;
@group(0) @binding(1) var<storage, read> info: SortInfo;
@group(0) @binding(2) var<storage, read_write> entries: array<Entry>;
@group(0) @binding(3) var<storage, read> instances: array<Instance>;
@group(0) @binding(4) var<storage, read_write> sorted: array<Instance>;
@group(0) @binding(5) var<storage, read> draw_args: array<u32, 64>;
// [0]: this frame's P (entries per segment); then the sort's indirect dispatches.
@group(0) @binding(6) var<storage, read> dispatch: array<u32>;

fn count_of(s: u32) -> u32 {
    let seg = info.segments[s];
    return select(seg.z, min(draw_args[seg.x * 4u + 1u], seg.z), info.counts.z == 1u);
}

@compute @workgroup_size(64)
fn keys(@builtin(global_invocation_id) gid: vec3u) {
    let p = dispatch[0];
    let t = gid.x;
    if (t >= info.counts.x * p) { return; }
    let s = t / p;
    let i = t % p;
    let seg = info.segments[s];
    var e: Entry;
    e.index = i;
    e.key = -1.0;
    if (i < count_of(s)) {
        let inst = instances[seg.y + i];
        // a dead slot (size 0, without the lists' compaction) sorts last
        let d = dot(inst.pos_size.xyz - info.camera.xyz, info.forward.xyz);
        e.key = select(-1.0, max(d, 0.0), inst.pos_size.w > 0.0);
    }
    entries[t] = e;
}

// One pass of the network: descending keys (far first) in every segment.
@compute @workgroup_size(64)
fn bitonic(@builtin(global_invocation_id) gid: vec3u) {
    let t = gid.x;
    let p = dispatch[0];
    if (t >= info.counts.x * p / 2u) { return; }
    let j = pass_.jk.x;
    let k = pass_.jk.y;
    let i = (t / j) * 2u * j + (t % j);
    let l = i + j;
    let a = entries[i];
    let b = entries[l];
    // runs with (i & k) == 0 (within the segment) go down, the others up; the last merge
    // (k = P) is all down
    let down = ((i & (p - 1u)) & k) == 0u;
    let swap = select(a.key > b.key, a.key < b.key, down);
    if (swap) {
        entries[i] = b;
        entries[l] = a;
    }
}

@compute @workgroup_size(64)
fn gather(@builtin(global_invocation_id) gid: vec3u) {
    let p = dispatch[0];
    let t = gid.x;
    if (t >= info.counts.x * p) { return; }
    let s = t / p;
    let i = t % p;
    let seg = info.segments[s];
    if (i >= seg.z) { return; }
    let e = entries[t];
    var inst: Instance;
    // padding past the capacity: nothing to draw
    inst.pos_size = vec4f(0.0);
    if (e.index < seg.z) {
        inst = instances[seg.y + e.index];
    }
    sorted[seg.y + i] = inst;
}
