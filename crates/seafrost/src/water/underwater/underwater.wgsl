// `water.underwater`: the per-pixel waterline and the light scattering of the water between
// the camera and what each pixel sees (seed: "Underwater light-scattering", "Camera and water
// surface intersection"). A full-screen pass from the current HDR colour into the other of
// the pair. Group 0 is the lit passes' (the frame uniform with the medium).
//
// For each pixel, its point on the near plane decides the side: below the animated surface
// above that point (the same displacement and inversion as physics), the ray starts in the
// water and the medium is applied from the near plane to the depth buffer's point (the water
// surface itself when the pixel sees it from below, the sky as 10 km of water). Along the
// waterline, where that side changes, a thin dark meniscus band is drawn.

#import seafrost::common::{FullscreenOut, fullscreen_vertex}
#import seafrost::frame::world_from_uv_depth
#import seafrost::scene_common::frame
#import seafrost::medium::{medium_apply, surface_light}
#import seafrost::waterline::wave_height

struct Underwater {
    // x = patch size L (m), y = grid size N, z = unused, w = meniscus width (px)
    a: vec4f,
    // x = meniscus darkness, y = sea level, zw unused
    b: vec4f,
};

@group(1) @binding(0) var<uniform> uw: Underwater;
@group(1) @binding(1) var hdr_tex: texture_2d<f32>;
@group(1) @binding(2) var depth_tex: texture_2d<f32>; // Depth32Float read as unfilterable float (GL has no textureLoad on depth)
@group(1) @binding(3) var displacement: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

// Two entry points, one pipeline each, so that the flat one carries no wave inversion at all
// (a branch on the uniform would still cost its both sides on llvmpipe's GL):
// `fs_underwater` with the per-pixel waterline (the FFT surface above each near-plane point),
// `fs_underwater_flat` with the surface flat at the camera's height (the sum of sines, or the
// whole near plane under the water).
@fragment
fn fs_underwater(in: FullscreenOut) -> @location(0) vec4f {
    let pn = world_from_uv_depth(frame, in.uv, 1.0);
    return underwater(in, pn, uw.b.y + wave_height(displacement, pn.xz, uw.a.x, uw.a.y));
}

@fragment
fn fs_underwater_flat(in: FullscreenOut) -> @location(0) vec4f {
    let pn = world_from_uv_depth(frame, in.uv, 1.0);
    return underwater(in, pn, frame.water_inscatter.w);
}

// `pn`: the pixel's point on the near plane; `h`: the surface's height above it.
fn underwater(in: FullscreenOut, pn: vec3f, h: f32) -> vec4f {
    let px = vec2i(in.position.xy);
    let col = textureLoad(hdr_tex, px, 0).rgb;
    let d = textureLoad(depth_tex, px, 0).r;
    // Signed height of the near-plane point over the surface; its screen gradient turns it
    // into a distance in pixels from the waterline.
    let side = pn.y - h;
    let grad = length(vec2f(dpdx(side), dpdy(side)));
    var out = col;
    if (side < 0.0) {
        var far = pn + normalize(pn - frame.camera_pos.xyz) * 1e4;
        if (d > 0.0) { far = world_from_uv_depth(frame, in.uv, d); }
        let ray = far - pn;
        let s = length(ray);
        let dy = -ray.y / max(s, 1e-6);
        out = medium_apply(col, surface_light(), -side, dy, s);
    }
    // The meniscus: a band of `uw.a.w` pixels along the line where the surface meets the
    // near plane, darkest at its centre.
    let dist_px = abs(side) / max(grad, 1e-7);
    let band = 1.0 - smoothstep(0.0, max(uw.a.w, 1e-3), dist_px);
    out = out * (1.0 - uw.b.x * band * select(0.0, 1.0, uw.a.w > 0.0));
    return vec4f(out, 1.0);
}
