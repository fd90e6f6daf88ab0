// `water.depth_copy` (`water::Water::record_depth_copy`): the scene depth's bits into an R32Uint
// copy (`DEPTH_COPY_FORMAT` in water/mod.rs), which the water surface and the caustics read.

#import seafrost::common::{FullscreenOut, fullscreen_vertex}

@group(0) @binding(0) var scene_depth: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

@fragment
fn fs_depth_copy(in: FullscreenOut) -> @location(0) vec4u {
    return vec4u(bitcast<u32>(textureLoad(scene_depth, vec2i(in.position.xy), 0).r), 0u, 0u, 0u);
}
