// `--motion-reference`: sum sharp HDR sub-frames in FP32 (a storage buffer, since the GL
// backend cannot render to Rgba32Float), then write their mean back into the HDR target.
// Keep `AccumUniform` in sync with `reference.rs`.

#import seafrost::common::{FullscreenOut, fullscreen_vertex}

struct AccumUniform {
    // x = 1 for the first sub-frame (no previous sum), y = 1 / sub-frame count,
    // z = width, w = height
    params: vec4f,
};

@group(0) @binding(0) var<uniform> au: AccumUniform;
@group(0) @binding(1) var hdr_tex: texture_2d<f32>;
@group(0) @binding(2) var<storage, read_write> sums: array<vec4f>;
@group(0) @binding(3) var<storage, read> sums_in: array<vec4f>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

@compute @workgroup_size(8, 8)
fn cs_accumulate(@builtin(global_invocation_id) id: vec3u) {
    let size = vec2u(au.params.zw);
    if (id.x >= size.x || id.y >= size.y) {
        return;
    }
    let i = id.y * size.x + id.x;
    let c = textureLoad(hdr_tex, vec2i(id.xy), 0);
    if (au.params.x > 0.5) {
        sums[i] = c;
    } else {
        sums[i] = sums[i] + c;
    }
}

@fragment
fn fs_resolve(in: FullscreenOut) -> @location(0) vec4f {
    let p = vec2u(in.position.xy);
    return sums_in[p.y * u32(au.params.z) + p.x] * au.params.y;
}
