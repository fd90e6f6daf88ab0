// Video scopes of a display-referred image: luma histogram, RGB parade, vectorscope.
//
// One workgroup of 16×16 threads per 32×32-pixel tile (2×2 pixels a thread). Each pixel adds
// one to its luma bin, to its three parade cells and to its vectorscope cell. The luma bins go
// to a workgroup-local histogram first (every pixel of the tile hits the same 256 words) and
// are added to the global one once per tile, skipping empty bins; the parade (196 608 cells)
// and the vectorscope (16 384 cells) are too large for workgroup memory and take global
// atomics directly (a tile spreads over many of their cells).
//
// The bins are integer arithmetic on the 8-bit codes, identical to `cpu.rs` (see its doc for
// the formulas and rounding). Keep the constants and the layout of `counts` in sync with
// `post/scopes/mod.rs`: [luma 256][parade 3 × 256 levels × PARADE_COLUMNS][vector SIZE²].

const LUMA_BINS: u32 = 256u;
const LEVELS: u32 = 256u;
const PARADE_COLUMNS: u32 = 256u;
const VECTOR_SIZE: u32 = 128u;
const TILE: u32 = 32u;

const PARADE_OFFSET: u32 = LUMA_BINS;
const VECTOR_OFFSET: u32 = LUMA_BINS + 3u * LEVELS * PARADE_COLUMNS;

@group(0) @binding(0) var src: texture_2d<f32>;
@group(0) @binding(1) var<storage, read_write> counts: array<atomic<u32>>;

var<workgroup> local_luma: array<atomic<u32>, 256>;

// The 8-bit code of a unorm channel (exact: the texel is code / 255).
fn code(v: f32) -> u32 {
    return u32(round(clamp(v, 0.0, 1.0) * 255.0));
}

// floor((c + 0.5) · VECTOR_SIZE) for c = d / (scale · 255), clamped to the grid.
fn vector_bucket(d: i32, scale: u32) -> u32 {
    let num = u32(2 * d + i32(scale * 255u));
    return min(num * VECTOR_SIZE / (2u * scale * 255u), VECTOR_SIZE - 1u);
}

fn count_pixel(p: vec2u, width: u32) {
    let t = textureLoad(src, vec2i(p), 0);
    let r = code(t.r);
    let g = code(t.g);
    let b = code(t.b);
    // Y' · 10000 · 255 (Rec. 709 weights in 1/10000; they sum to 10000).
    let n = 2126u * r + 7152u * g + 722u * b;
    atomicAdd(&local_luma[(n + 5000u) / 10000u], 1u);

    let col = p.x * PARADE_COLUMNS / width;
    atomicAdd(&counts[PARADE_OFFSET + r * PARADE_COLUMNS + col], 1u);
    atomicAdd(&counts[PARADE_OFFSET + (LEVELS + g) * PARADE_COLUMNS + col], 1u);
    atomicAdd(&counts[PARADE_OFFSET + (2u * LEVELS + b) * PARADE_COLUMNS + col], 1u);

    let u = vector_bucket(10000 * i32(b) - i32(n), 18556u);
    let up = vector_bucket(10000 * i32(r) - i32(n), 15748u);
    let v = VECTOR_SIZE - 1u - up;
    atomicAdd(&counts[VECTOR_OFFSET + v * VECTOR_SIZE + u], 1u);
}

@compute @workgroup_size(16, 16)
fn cs_scopes(
    @builtin(workgroup_id) wg: vec3u,
    @builtin(local_invocation_id) lid: vec3u,
    @builtin(local_invocation_index) li: u32,
) {
    atomicStore(&local_luma[li], 0u);
    workgroupBarrier();
    let dims = textureDimensions(src);
    for (var j = 0u; j < 2u; j = j + 1u) {
        for (var i = 0u; i < 2u; i = i + 1u) {
            // Neighbouring threads read neighbouring pixels.
            let p = wg.xy * TILE + vec2u(i, j) * 16u + lid.xy;
            if (p.x < dims.x && p.y < dims.y) {
                count_pixel(p, dims.x);
            }
        }
    }
    workgroupBarrier();
    let n = atomicLoad(&local_luma[li]);
    if (n > 0u) {
        atomicAdd(&counts[li], n);
    }
}
