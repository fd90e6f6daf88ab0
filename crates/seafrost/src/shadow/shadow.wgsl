// Depth-only rendering for the sun's cascades and the point lights' cube faces.

struct ShadowView {
    view_proj: mat4x4f,
};
@group(0) @binding(0) var<uniform> shadow_view: ShadowView;

struct Object {
    model: mat4x4f,
    prev_model: mat4x4f,
    normal_matrix: mat4x4f,
    params: vec4u,
};
@group(1) @binding(0) var<uniform> object: Object;

@vertex
fn vs_shadow(@location(0) position: vec3f) -> @builtin(position) vec4f {
    return shadow_view.view_proj * object.model * vec4f(position, 1.0);
}

// Cut-out casters (`blend = "mask"`): the base colour's alpha against the cutoff, as the
// prepass does (the material's layout is scene.wgsl's group 2).
struct Material {
    base_color: vec4f,
    emissive: vec4f,
    params: vec4f,
    params2: vec4f, // w = alpha cutoff
    params3: vec4f,
};
@group(2) @binding(0) var<storage, read> material: Material;
@group(2) @binding(1) var base_tex: texture_2d<f32>;
@group(2) @binding(3) var mat_sampler: sampler;

struct MaskedOut {
    @builtin(position) clip: vec4f,
    @location(0) uv: vec2f,
};

@vertex
fn vs_shadow_masked(@location(0) position: vec3f, @location(2) uv: vec2f) -> MaskedOut {
    var o: MaskedOut;
    o.clip = shadow_view.view_proj * object.model * vec4f(position, 1.0);
    o.uv = uv;
    return o;
}

@fragment
fn fs_shadow_masked(in: MaskedOut) {
    let a = textureSample(base_tex, mat_sampler, in.uv).a * material.base_color.a;
    if (a < material.params2.w) { discard; }
}
