// Camera motion blur (the seed's CMB): per-pixel velocity from depth and the effective previous
// camera, a depth mask for first-person objects, and an iterative gather along the velocity.
// Keep `CameraBlurUniform` in sync with `camera.rs`.

#import seafrost::common::{FullscreenOut, bilinear_load, fullscreen_vertex, ign}

struct CameraBlurUniform {
    // Effective previous view-projection × inverse current view-projection: maps this frame's
    // (ndc.xy, device depth, 1) to the previous camera's clip space. Depth 0 (the sky) is a
    // point at infinity and reprojects by rotation only, as it should.
    reproj: mat4x4f,
    // x near-mask distance (m), y mask ramp (m), z rotation override, w max blur length (px)
    mask: vec4f,
    // x camera near plane (m), y 1 when object blur marks moving objects, z jitter,
    // w the shutter when `water_motion` holds the water's own motion (0: none)
    view: vec4f,
    // x span of this pass (fraction of the blur vector), y taps, z pass index, w unused
    pass_: vec4f,
    // width, height, 1/width, 1/height
    viewport: vec4f,
};

// Read-only storage, not uniform: the gather and the mask branch on these values, and Mesa's
// lavapipe 22.x recompiles (and leaks) a shader per draw that branches on uniform-buffer
// values (docs/RELIABILITY.md, "Memory and soak").
@group(0) @binding(0) var<storage, read> cb: CameraBlurUniform;
// Velocity pass inputs.
@group(0) @binding(1) var depth_tex: texture_2d<f32>; // Depth32Float read as unfilterable float (GL has no textureLoad on depth)
@group(0) @binding(2) var obj_vel: texture_2d<f32>;
// The water surface's own screen motion over the frame (uv, now − before; water.surface's
// second target), 0 where no water is seen.
@group(0) @binding(5) var water_motion: texture_2d<f32>;
// Gather inputs.
@group(0) @binding(3) var cam_vel: texture_2d<f32>;
@group(0) @binding(4) var src: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

// uv-space motion of a pixel at `ndc` whose previous clip position is `prev`.
fn screen_delta(ndc: vec2f, prev: vec4f) -> vec2f {
    let w = max(prev.w, 1e-6);
    return (ndc - prev.xy / w) * vec2f(0.5, -0.5);
}

// Output: xy = blur vector in uv (current − effective previous, masked, clamped),
// z = pull mask (0 on first-person and moving-object pixels), w = view depth (m).
@fragment
fn fs_velocity(in: FullscreenOut) -> @location(0) vec4f {
    let p = vec2i(in.position.xy);
    let uv = (vec2f(p) + 0.5) * cb.viewport.zw;
    let d = textureLoad(depth_tex, p, 0).r;
    let ndc = vec2f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0);
    let v_all = screen_delta(ndc, cb.reproj * vec4f(ndc, d, 1.0));
    let v_rot = screen_delta(ndc, cb.reproj * vec4f(ndc, 0.0, 1.0));
    let dist = cb.view.x / max(d, 1e-12);
    let near_mask = cb.mask.x;
    let beyond = dist >= near_mask;
    // The seed's velocity mask: 0 near the camera, 1 from near_mask + ramp on. It scales the
    // translation part; rotation overrides it (rotation blur does not depend on depth).
    let m = clamp((dist - near_mask) / max(cb.mask.y, 1e-4), 0.0, 1.0);
    let m_rot = select(0.0, mix(m, 1.0, cb.mask.z), beyond);
    var v = v_rot * m_rot + (v_all - v_rot) * m;
    // The waves move the surface on their own: a shutter's worth of that motion on top of the
    // camera's (the depth's reprojection moves the surface point as if it stood still).
    v = v + textureLoad(water_motion, p, 0).xy * cb.view.w * select(0.0, 1.0, beyond);
    var pull = select(0.0, 1.0, beyond);
    // Moving objects get their full velocity from object blur; camera blur leaves them alone.
    if (cb.view.y > 0.5 && textureLoad(obj_vel, p, 0).w > 0.0) {
        v = vec2f(0.0);
        pull = 0.0;
    }
    let len = length(v * cb.viewport.xy);
    if (len > cb.mask.w) {
        v = v * (cb.mask.w / len);
    }
    return vec4f(v, pull, dist);
}

// One pass of the iterative gather: up to `taps` taps over `span` of the blur vector, centred
// on the pixel, from the previous pass's result.
@fragment
fn fs_gather(in: FullscreenOut) -> @location(0) vec4f {
    let p = vec2i(in.position.xy);
    let centre = textureLoad(src, p, 0);
    let cv = textureLoad(cam_vel, p, 0);
    // The seed's final lerp: first-person pixels keep the unblurred colour.
    if (cv.z == 0.0 || dot(cv.xy, cv.xy) == 0.0) {
        return centre;
    }
    let size = vec2i(cb.viewport.xy);
    let uv = (vec2f(p) + 0.5) * cb.viewport.zw;
    let span = cb.pass_.x;
    // Adaptive tap count: about one tap per pixel of this pass's span, at most `taps`. A later
    // pass has nothing to add where the previous one already had taps at most a pixel apart.
    let len = length(cv.xy * cb.viewport.xy) * span;
    if (cb.pass_.z > 0.0 && len <= 1.0) {
        return centre;
    }
    // At least two taps, so that a blur under a pixel is a small symmetric kernel (its
    // variance set by `kernel_mix`), not the sharp pixel.
    let n = u32(clamp(ceil(len), 2.0, cb.pass_.y));
    // Jitter only where the taps are more than a pixel apart (capped at `taps`; a later pass
    // fills between them): there it turns banding into noise. With a tap per pixel there is
    // no banding to hide, and jitter would only add noise.
    let jit = select(0.0, cb.view.z, len > cb.pass_.y);
    let j = mix(0.5, ign(vec2f(p) + cb.pass_.z * vec2f(5.588238, 3.129371)), jit);
    // Unit direction of the blur in pixels, for the kernel's second moment along it.
    let vpx = cv.xy * cb.viewport.xy;
    let dir = vpx / max(length(vpx), 1e-6);
    var acc = vec3f(0.0);
    var comb = 0.0;
    var foot = 0.0;
    for (var i = 0u; i < n; i = i + 1u) {
        let u = span * ((f32(i) + j) / f32(n) - 0.5);
        let q = uv + cv.xy * u;
        // Pull the tap back toward the centre by the mask where it lands (seed:
        // tcFinal += vStep * (s - s * fDepthMask)): first-person and moving objects do not
        // smear into the world.
        let qp = clamp(vec2i(floor(q * cb.viewport.xy)), vec2i(0), size - 1);
        let pull = textureLoad(cam_vel, qp, 0).z;
        acc = acc + bilinear_load(src, uv + cv.xy * u * pull, size).rgb;
        // The tap's offset in pixels, and its bilinear footprint's variance along `dir`.
        let o = vpx * u * pull;
        let f = fract(o);
        comb = comb + dot(o, dir) * dot(o, dir);
        foot = foot + dot(dir * dir, f * (1.0 - f));
    }
    return vec4f(mix(centre.rgb, acc / f32(n), kernel_mix(comb, foot, len, n, cb.pass_.y)), centre.a);
}

// How much of the gathered mean to keep so that the kernel's variance along the blur is what
// it should be (the rest is the centre pixel, whose variance is 0). Each bilinear tap between
// texels averages them, which is blur of its own: a tap at fraction f spreads by f(1 − f) px²
// on top of its offset. A short blur (1–3 px: a slow camera) is mostly that footprint, up to
// 2.5× a box's variance, and looked farther from the ground truth than no blur at all. So
// the pass measures its kernel's second moment along the blur, V = Σ (offset² + footprint)
// / n, and scales it to the target: a box of the pass's length, len²/12, where this pass has
// a tap per pixel and finishes the blur; the comb's own Σ offset² / n where it is capped at
// `taps` and a later pass fills between its taps. Never more than the gathered mean.
// CPU twin: `cpu::kernel_mix`.
fn kernel_mix(comb: f32, foot: f32, len: f32, n: u32, taps: f32) -> f32 {
    let v = (comb + foot) / f32(n);
    let target_var = select(comb / f32(n), len * len / 12.0, len <= taps);
    return select(1.0, clamp(target_var / max(v, 1e-12), 0.0, 1.0), v > target_var);
}
