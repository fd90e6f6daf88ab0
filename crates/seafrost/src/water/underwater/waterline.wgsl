// The animated surface's height above a world (x, z), on the GPU as physics has it on the CPU
// (seafrost-ocean `OceanFrame::sample`): the displacement texture [λDx, h, λDz, J] with the
// manual bilinear filter and periodic wrap of the queries, and the horizontal displacement
// inverted (find the grid point p with p + D(p) = q) by fixed-point steps. Used by the water
// surface (which side of it the camera's pixel is on) and by `water.underwater` (the
// waterline).
#define_import_path seafrost::waterline

fn wrap_texel(x: i32, n: i32) -> i32 {
    return ((x % n) + n) % n;
}

// Bilinear with periodic wrap, exactly the filter of seafrost-ocean's queries
// (u = x·N/L, i0 = ⌊u⌋, fx = u − i0, mix of four texels).
fn displacement_bilinear(disp: texture_2d<f32>, p: vec2f, size_m: f32, n: f32) -> vec4f {
    let ni = i32(n);
    let u = p.x / size_m * n;
    let v = p.y / size_m * n;
    let i0f = floor(u);
    let j0f = floor(v);
    let fx = u - i0f;
    let fz = v - j0f;
    let i0 = wrap_texel(i32(i0f), ni);
    let j0 = wrap_texel(i32(j0f), ni);
    let i1 = wrap_texel(i0 + 1, ni);
    let j1 = wrap_texel(j0 + 1, ni);
    let t00 = textureLoad(disp, vec2i(i0, j0), 0);
    let t10 = textureLoad(disp, vec2i(i1, j0), 0);
    let t01 = textureLoad(disp, vec2i(i0, j1), 0);
    let t11 = textureLoad(disp, vec2i(i1, j1), 0);
    return mix(mix(t00, t10, fx), mix(t01, t11, fx), fz);
}

// Height of the surface (relative to the sea level) above world (x, z) = q.
fn wave_height(disp: texture_2d<f32>, q: vec2f, size_m: f32, n: f32) -> f32 {
    var p = q;
    for (var i = 0; i < 8; i = i + 1) {
        let d = displacement_bilinear(disp, p, size_m, n);
        p = q - d.xz;
    }
    return displacement_bilinear(disp, p, size_m, n).y;
}
