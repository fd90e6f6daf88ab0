// Ken Perlin's improved noise (2002), the WGSL twin of `seafrost::noise::perlin3`, and the
// frost layer's three warped octaves (twin of `seafrost::noise::fbm3`). Self-contained.
#define_import_path seafrost::noise

// Perlin's reference permutation (151, 160, 137, 91, ...). A private array, not a `const`:
// backends index a private array in place instead of copying a value array per lookup.
var<private> PERLIN_PERM: array<u32, 256> = array<u32, 256>(
    151u, 160u, 137u, 91u, 90u, 15u, 131u, 13u, 201u, 95u, 96u, 53u, 194u, 233u, 7u, 225u,
    140u, 36u, 103u, 30u, 69u, 142u, 8u, 99u, 37u, 240u, 21u, 10u, 23u, 190u, 6u, 148u,
    247u, 120u, 234u, 75u, 0u, 26u, 197u, 62u, 94u, 252u, 219u, 203u, 117u, 35u, 11u, 32u,
    57u, 177u, 33u, 88u, 237u, 149u, 56u, 87u, 174u, 20u, 125u, 136u, 171u, 168u, 68u, 175u,
    74u, 165u, 71u, 134u, 139u, 48u, 27u, 166u, 77u, 146u, 158u, 231u, 83u, 111u, 229u, 122u,
    60u, 211u, 133u, 230u, 220u, 105u, 92u, 41u, 55u, 46u, 245u, 40u, 244u, 102u, 143u, 54u,
    65u, 25u, 63u, 161u, 1u, 216u, 80u, 73u, 209u, 76u, 132u, 187u, 208u, 89u, 18u, 169u,
    200u, 196u, 135u, 130u, 116u, 188u, 159u, 86u, 164u, 100u, 109u, 198u, 173u, 186u, 3u, 64u,
    52u, 217u, 226u, 250u, 124u, 123u, 5u, 202u, 38u, 147u, 118u, 126u, 255u, 82u, 85u, 212u,
    207u, 206u, 59u, 227u, 47u, 16u, 58u, 17u, 182u, 189u, 28u, 42u, 223u, 183u, 170u, 213u,
    119u, 248u, 152u, 2u, 44u, 154u, 163u, 70u, 221u, 153u, 101u, 155u, 167u, 43u, 172u, 9u,
    129u, 22u, 39u, 253u, 19u, 98u, 108u, 110u, 79u, 113u, 224u, 232u, 178u, 185u, 112u, 104u,
    218u, 246u, 97u, 228u, 251u, 34u, 242u, 193u, 238u, 210u, 144u, 12u, 191u, 179u, 162u, 241u,
    81u, 51u, 145u, 235u, 249u, 14u, 239u, 107u, 49u, 192u, 214u, 31u, 181u, 199u, 106u, 157u,
    184u, 84u, 204u, 176u, 115u, 121u, 50u, 45u, 127u, 4u, 150u, 254u, 138u, 236u, 205u, 93u,
    222u, 114u, 67u, 29u, 24u, 72u, 243u, 141u, 128u, 195u, 78u, 66u, 215u, 61u, 156u, 180u,
);

fn perlin_p(i: i32) -> i32 {
    return i32(PERLIN_PERM[u32(i & 255)]);
}

// 6t^5 - 15t^4 + 10t^3
fn perlin_fade(t: vec3f) -> vec3f {
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

// Perlin's lerp, a + t (b - a) (not `mix`, which rounds differently).
fn perlin_lerp(t: f32, a: f32, b: f32) -> f32 {
    return a + t * (b - a);
}

// One of 12 gradients (padded to 16) dotted with (x, y, z); Perlin's `grad`.
fn perlin_grad(hash: i32, x: f32, y: f32, z: f32) -> f32 {
    let h = hash & 15;
    let u = select(y, x, h < 8);
    let v = select(select(z, x, h == 12 || h == 14), y, h < 4);
    return select(-u, u, (h & 1) == 0) + select(-v, v, (h & 2) == 0);
}

fn perlin3(q: vec3f) -> f32 {
    let fl = floor(q);
    let c = vec3i(fl) & vec3i(255);
    let f = q - fl;
    let x = f.x;
    let y = f.y;
    let z = f.z;
    let s = perlin_fade(f);
    let a = perlin_p(c.x) + c.y;
    let aa = perlin_p(a) + c.z;
    let ab = perlin_p(a + 1) + c.z;
    let b = perlin_p(c.x + 1) + c.y;
    let ba = perlin_p(b) + c.z;
    let bb = perlin_p(b + 1) + c.z;
    let x0 = perlin_lerp(s.x, perlin_grad(perlin_p(aa), x, y, z), perlin_grad(perlin_p(ba), x - 1.0, y, z));
    let x1 = perlin_lerp(s.x, perlin_grad(perlin_p(ab), x, y - 1.0, z), perlin_grad(perlin_p(bb), x - 1.0, y - 1.0, z));
    let x2 = perlin_lerp(s.x, perlin_grad(perlin_p(aa + 1), x, y, z - 1.0), perlin_grad(perlin_p(ba + 1), x - 1.0, y, z - 1.0));
    let x3 = perlin_lerp(s.x, perlin_grad(perlin_p(ab + 1), x, y - 1.0, z - 1.0), perlin_grad(perlin_p(bb + 1), x - 1.0, y - 1.0, z - 1.0));
    return perlin_lerp(s.z, perlin_lerp(s.y, x0, x1), perlin_lerp(s.y, x2, x3));
}

// Keep in sync with `seafrost::noise::{FBM_OFFSETS, FBM_LACUNARITY}`.
const FBM_OFFSET0: vec3f = vec3f(17.13, 31.71, 5.37);
const FBM_OFFSET1: vec3f = vec3f(-43.29, 11.83, 67.41);
const FBM_OFFSET2: vec3f = vec3f(29.57, -73.19, -13.61);
const FBM_LACUNARITY: f32 = 2.17;

// Three octaves, each offset and warped by the ones before it: (n0, n1, n2), each about [-1, 1].
fn frost_fbm3(p: vec3f, warp: f32) -> vec3f {
    let n0 = perlin3(p + FBM_OFFSET0);
    let w0 = n0 * warp;
    let n1 = perlin3(p * FBM_LACUNARITY + FBM_OFFSET1 + vec3f(w0, -w0, w0));
    let w1 = (n0 + n1) * warp;
    let n2 = perlin3(p * (FBM_LACUNARITY * FBM_LACUNARITY) + FBM_OFFSET2 + vec3f(w1, -w1, w1));
    return vec3f(n0, n1, n2);
}

fn fbm_sum(n: vec3f) -> f32 {
    return (n.x + 0.5 * n.y + 0.25 * n.z) / 1.75;
}
