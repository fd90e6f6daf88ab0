// Per-frame uniforms shared by scene passes. Keep in sync with `render::frame::FrameUniform`
// (a test compares the layouts).
#define_import_path seafrost::frame

struct Frame {
    view: mat4x4f,
    proj: mat4x4f,
    view_proj: mat4x4f,
    inv_view_proj: mat4x4f,
    // The previous frame's view-projection (motion blur, reprojection).
    prev_view_proj: mat4x4f,
    cascade_view_proj: array<mat4x4f, 4>,
    camera_pos: vec4f,      // xyz, w = scene time (s)
    prev_camera_pos: vec4f, // xyz, w = frame delta (s)
    sun_dir: vec4f,         // xyz toward the sun, w = 1 when the sun is above the horizon
    sun_color: vec4f,       // rgb illuminance reaching the ground, w = ambient scale
    viewport: vec4f,        // width, height, 1/width, 1/height
    fog: vec4f,             // density, sea level, near plane, unused
    shadow: vec4f,          // cascade count, pcf radius (texels), bias (texels), 1/cascade resolution
    cascade_far: vec4f,     // view distance where each cascade ends
    cascade_texel: vec4f,   // world size of a texel in each cascade
    point_shadow: vec4f,    // 1/face resolution, bias, unused, unused
    sky: vec4f,             // rayleigh, mie, sun disk scale, unused
    // Hemisphere ambient from the sky (CPU-integrated each frame): rgb, w unused.
    ambient_up: vec4f,
    ambient_horizon: vec4f,
    ambient_down: vec4f,
    // The water as a medium (water/underwater/medium.rs): rgb extinction (1/m), w = 1 with water
    water_extinction: vec4f,
    // rgb in-scatter colour, w = the surface's height at the camera (m, world)
    water_inscatter: vec4f,
    // rgb falloff of the light with depth (1/m), w = where the camera is: 0 clear above the
    // water, 1 below, 2 at the surface (decide per pixel)
    water_kd: vec4f,
    // geometric specular anti-aliasing strength (`lighting::filtered_roughness`): x = the
    // materials', y = the water glitter's
    specular_aa: vec4f,
};

// Depth is reversed with an infinite far plane: d = near / view_distance.
fn linear_depth(d: f32, near: f32) -> f32 {
    return near / max(d, 1e-7);
}

// World position of a pixel from its uv (top-left origin) and device depth.
fn world_from_uv_depth(f: Frame, uv: vec2f, depth: f32) -> vec3f {
    let ndc = vec4f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, depth, 1.0);
    let w = f.inv_view_proj * ndc;
    return w.xyz / w.w;
}
