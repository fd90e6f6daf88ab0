// The bandwidth floor of a full-screen pass: read the HDR image once, write it once.
// `gpu::floor::FloorPass`; its CPU twin is the identity.

#import seafrost::common::{FullscreenOut, fullscreen_vertex}

@group(0) @binding(0) var src: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

@fragment
fn fs_copy(in: FullscreenOut) -> @location(0) vec4f {
    return textureLoad(src, vec2i(in.position.xy), 0);
}
