// water.decals: every decal of the frame drawn into the world-space map around the camera
// (water/decals/mod.rs) as one instanced quad over its bounding box, each texel the decal's
// value at its centre (the arithmetic of `cpu::value`), added: foam in r, oil in g.

// Keep in sync with `cpu::Placed`.
struct Placed {
    centre_half: vec4f, // centre x, z; half width, half length (m)
    turn_amount: vec4f, // cos, sin of the turn; amount; soft edge
    shape: vec4f,       // channel (0 foam, 1 oil); outline exponent (4 or 2); bounding radius; 0
};

// Keep in sync with `DecalWindow` in mod.rs.
struct DecalWindow {
    w: vec4f, // origin x, z of the map (m); cell (m); cells per side
};

// Read-only storage, not uniform: lavapipe would compile a shader per set of values it
// inlined into the branches (docs/RELIABILITY.md, "lavapipe's uniform inlining").
@group(0) @binding(0) var<storage, read> window: DecalWindow;
@group(0) @binding(1) var<storage, read> decals: array<Placed>;

struct VsOut {
    @builtin(position) pos: vec4f,
    @location(0) @interpolate(flat) index: u32,
};

@vertex
fn vs_decal(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> VsOut {
    let d = decals[i];
    let r = d.shape.z;
    // the bounding square, two triangles
    let corner = array<vec2f, 6>(
        vec2f(-1.0, -1.0), vec2f(1.0, -1.0), vec2f(1.0, 1.0),
        vec2f(-1.0, -1.0), vec2f(1.0, 1.0), vec2f(-1.0, 1.0),
    )[v];
    let world = d.centre_half.xy + corner * r;
    let span = window.w.z * window.w.w;
    let uv = (world - window.w.xy) / span;
    var o: VsOut;
    o.pos = vec4f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    o.index = i;
    return o;
}

fn ease(x: f32) -> f32 {
    let y = clamp(x, 0.0, 1.0);
    return y * y * (3.0 - 2.0 * y);
}

@fragment
fn fs_decal(in: VsOut) -> @location(0) vec4f {
    let d = decals[in.index];
    // the texel's centre (pixel centres are at whole + ½)
    let p = window.w.xy + in.pos.xy * window.w.z;
    let c = d.turn_amount.x;
    let s = d.turn_amount.y;
    let dx = p.x - d.centre_half.x;
    let dz = p.y - d.centre_half.y;
    let u = (c * dx + s * dz) / d.centre_half.z;
    let v = (c * dz - s * dx) / d.centre_half.w;
    let u2 = u * u;
    let v2 = v * v;
    let e = select(sqrt(u2 + v2), sqrt(sqrt(u2 * u2 + v2 * v2)), d.shape.y > 3.0);
    let soft = d.turn_amount.w;
    let hard = select(0.0, 1.0, e < 1.0);
    let inside = select(hard, 1.0 - ease((e - (1.0 - soft)) / max(soft, 1e-6)), soft > 0.0);
    let value = d.turn_amount.z * inside;
    return select(vec4f(value, 0.0, 0.0, 0.0), vec4f(0.0, value, 0.0, 0.0), d.shape.x > 0.5);
}
