// Automatic exposure (eye adaptation) from a luminance histogram.
// Pass 1 bins log2 luminance into 256 bins (bin 0 = black); pass 2 averages the histogram,
// turns the mean luminance into an EV100 target, and adapts the current EV toward it with an
// exponential response. Keep `ExposureParams` in sync with `post/exposure/mod.rs`.

#import seafrost::common::luma

struct ExposureParams {
    // min log2 lum, 1 / log2 lum range, log2 lum range, frame delta (s)
    a: vec4f,
    // speed up (1/s), speed down (1/s), compensation (stops), 1 on the first frame
    b: vec4f,
    // min EV100, max EV100, pixel stride, unused
    c: vec4f,
};

@group(0) @binding(0) var hdr: texture_2d<f32>;
@group(0) @binding(1) var<storage, read_write> histogram: array<atomic<u32>, 256>;
@group(0) @binding(2) var<uniform> ep: ExposureParams;
// [0] exposure multiplier, [1] adapted EV100, [2] target EV100, [3] unused
@group(0) @binding(3) var<storage, read_write> state: array<f32, 4>;

var<workgroup> local_bins: array<atomic<u32>, 256>;

fn bin_of(c: vec3f) -> u32 {
    let l = luma(c);
    if (l < 1e-5) { return 0u; }
    let t = clamp((log2(l) - ep.a.x) * ep.a.y, 0.0, 1.0);
    return u32(t * 254.0 + 1.0);
}

@compute @workgroup_size(16, 16)
fn cs_histogram(@builtin(global_invocation_id) gid: vec3u, @builtin(local_invocation_index) li: u32) {
    atomicStore(&local_bins[li], 0u);
    workgroupBarrier();
    let dims = textureDimensions(hdr);
    let stride = u32(ep.c.z);
    let p = gid.xy * stride;
    if (p.x < dims.x && p.y < dims.y) {
        let c = textureLoad(hdr, vec2i(p), 0).rgb;
        atomicAdd(&local_bins[bin_of(c)], 1u);
    }
    workgroupBarrier();
    atomicAdd(&histogram[li], atomicLoad(&local_bins[li]));
}

var<workgroup> weighted: array<f32, 256>;
var<workgroup> counts: array<f32, 256>;

@compute @workgroup_size(256)
fn cs_average(@builtin(local_invocation_index) li: u32) {
    let n = f32(atomicLoad(&histogram[li]));
    // Bin 0 (black) does not vote.
    weighted[li] = select(n * f32(li), 0.0, li == 0u);
    counts[li] = select(n, 0.0, li == 0u);
    atomicStore(&histogram[li], 0u);
    workgroupBarrier();
    for (var s = 128u; s > 0u; s = s >> 1u) {
        if (li < s) {
            weighted[li] = weighted[li] + weighted[li + s];
            counts[li] = counts[li] + counts[li + s];
        }
        workgroupBarrier();
    }
    if (li == 0u) {
        var target_ev = ep.c.x;
        if (counts[0] > 0.0) {
            let mean_bin = weighted[0] / counts[0];
            let log_lum = (mean_bin - 1.0) / 254.0 * ep.a.z + ep.a.x;
            // EV100 = log2(L · S / K) with S = 100, K = 12.5.
            target_ev = clamp(log_lum + 3.0, ep.c.x, ep.c.y);
        }
        var ev = state[1];
        if (ep.b.w > 0.5) {
            ev = target_ev;
        } else {
            let speed = select(ep.b.y, ep.b.x, target_ev > ev);
            ev = ev + (target_ev - ev) * (1.0 - exp(-ep.a.w * speed));
        }
        state[1] = ev;
        state[2] = target_ev;
        // Saturation-based exposure: 1 / (1.2 · 2^(EV100 − compensation)).
        state[0] = 1.0 / (1.2 * exp2(ev - ep.b.z));
    }
}
