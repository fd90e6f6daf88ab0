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
