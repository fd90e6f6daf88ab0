// Linear blend skinning on the GPU. Each invocation skins one vertex of the rest mesh with
// four joint influences and writes the interleaved vertex (position, normal, uv, tangent) that
// the scene passes draw. Run once with the previous frame's joint matrices and once with the
// current ones: object motion blur reads both, so no bone count limit applies (the seed's DX9
// register limit). CPU twin: `render::skin::skin_vertex_cpu`.

struct SkinParams {
    vertex_count: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
};

@group(0) @binding(0) var<storage, read> rest: array<f32>;         // 12 floats per vertex
@group(0) @binding(1) var<storage, read> joint_ids: array<u32>;    // 2 words per vertex (4 × u16)
@group(0) @binding(2) var<storage, read> weights: array<vec4f>;
@group(0) @binding(3) var<storage, read> joints: array<mat4x4f>;
@group(0) @binding(4) var<storage, read_write> out_vertices: array<f32>;
@group(0) @binding(5) var<uniform> params: SkinParams;

@compute @workgroup_size(64)
fn cs_skin(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if (i >= params.vertex_count) { return; }
    let b = i * 12u;
    let p = vec3f(rest[b], rest[b + 1u], rest[b + 2u]);
    let n = vec3f(rest[b + 3u], rest[b + 4u], rest[b + 5u]);
    let t = vec3f(rest[b + 8u], rest[b + 9u], rest[b + 10u]);
    let w0 = joint_ids[i * 2u];
    let w1 = joint_ids[i * 2u + 1u];
    let ids = vec4u(w0 & 0xffffu, w0 >> 16u, w1 & 0xffffu, w1 >> 16u);
    let w = weights[i];
    let m = joints[ids.x] * w.x + joints[ids.y] * w.y + joints[ids.z] * w.z + joints[ids.w] * w.w;
    let sp = (m * vec4f(p, 1.0)).xyz;
    let sn = normalize((m * vec4f(n, 0.0)).xyz);
    let st = normalize((m * vec4f(t, 0.0)).xyz);
    out_vertices[b] = sp.x; out_vertices[b + 1u] = sp.y; out_vertices[b + 2u] = sp.z;
    out_vertices[b + 3u] = sn.x; out_vertices[b + 4u] = sn.y; out_vertices[b + 5u] = sn.z;
    out_vertices[b + 6u] = rest[b + 6u]; out_vertices[b + 7u] = rest[b + 7u];
    out_vertices[b + 8u] = st.x; out_vertices[b + 9u] = st.y; out_vertices[b + 10u] = st.z;
    out_vertices[b + 11u] = rest[b + 11u];
}
