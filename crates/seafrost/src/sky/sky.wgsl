// Procedural atmospheric sky: single scattering of Rayleigh and Mie in a spherical
// atmosphere (Nishita et al. 1993; the formulation of Scratchapixel's "Simulating the Colors
// of the Sky"). `fs_lut` fills a latitude-longitude radiance table each frame, since the sun
// moves; `fs_sky` draws the background from it, plus the sun disk.
// Keep `atmosphere` in sync with the CPU twin in `render/sky/mod.rs`.

#import seafrost::common::{FullscreenOut, PI, TAU, fullscreen_vertex, sky_uv}
#import seafrost::frame::{Frame, world_from_uv_depth}

const EARTH_R: f32 = 6360e3;
const ATMOS_R: f32 = 6420e3;
const H_R: f32 = 7994.0;
const H_M: f32 = 1200.0;
const BETA_R: vec3f = vec3f(5.8e-6, 13.5e-6, 33.1e-6);
const BETA_M: f32 = 21e-6;
const MIE_G: f32 = 0.76;

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var sky_lut: texture_2d<f32>;
@group(0) @binding(2) var lut_sampler: sampler;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

// Distance along the ray (origin o, unit dir d) to the far intersection with a sphere of
// radius r centred at the planet's centre; negative when there is none.
fn ray_sphere_far(o: vec3f, d: vec3f, r: f32) -> f32 {
    let b = dot(o, d);
    let c = dot(o, o) - r * r;
    let disc = b * b - c;
    if (disc < 0.0) { return -1.0; }
    return -b + sqrt(disc);
}

// Sky radiance for a unit sun illuminance, seen from 1 m above sea level along `dir`.
fn atmosphere(dir: vec3f, sun: vec3f, rayleigh: f32, mie: f32) -> vec3f {
    let o = vec3f(0.0, EARTH_R + 1.0, 0.0);
    let t_max = ray_sphere_far(o, dir, ATMOS_R);
    let steps = 16;
    let light_steps = 8;
    let seg = t_max / f32(steps);
    let mu = dot(dir, sun);
    let phase_r = 3.0 / (16.0 * PI) * (1.0 + mu * mu);
    let g = MIE_G;
    let phase_m = 3.0 / (8.0 * PI) * ((1.0 - g * g) * (1.0 + mu * mu)) / ((2.0 + g * g) * pow(1.0 + g * g - 2.0 * g * mu, 1.5));
    let br = BETA_R * rayleigh;
    let bm = BETA_M * mie;
    var sum_r = vec3f(0.0);
    var sum_m = vec3f(0.0);
    var od_r = 0.0;
    var od_m = 0.0;
    for (var i = 0; i < steps; i = i + 1) {
        let p = o + dir * (seg * (f32(i) + 0.5));
        let h = length(p) - EARTH_R;
        let hr = exp(-h / H_R) * seg;
        let hm = exp(-h / H_M) * seg;
        od_r = od_r + hr;
        od_m = od_m + hm;
        let tl = ray_sphere_far(p, sun, ATMOS_R);
        let lseg = tl / f32(light_steps);
        var lr = 0.0;
        var lm = 0.0;
        var blocked = false;
        for (var j = 0; j < light_steps; j = j + 1) {
            let q = p + sun * (lseg * (f32(j) + 0.5));
            let hq = length(q) - EARTH_R;
            if (hq < 0.0) { blocked = true; break; }
            lr = lr + exp(-hq / H_R) * lseg;
            lm = lm + exp(-hq / H_M) * lseg;
        }
        if (!blocked) {
            let tau = br * (od_r + lr) + vec3f(bm * 1.1 * (od_m + lm));
            let att = exp(-tau);
            sum_r = sum_r + att * hr;
            sum_m = sum_m + att * hm;
        }
    }
    return sum_r * br * phase_r + sum_m * bm * phase_m;
}

fn lut_dir(uv: vec2f) -> vec3f {
    let phi = (uv.x - 0.5) * TAU;
    let theta = uv.y * PI;
    return vec3f(sin(theta) * sin(phi), cos(theta), -sin(theta) * cos(phi));
}

// Radiance table: u = azimuth, v = polar angle from the zenith. Below the horizon the ground
// direction repeats the horizon, darkened (the ocean and land fill it in the frame anyway).
@fragment
fn fs_lut(in: FullscreenOut) -> @location(0) vec4f {
    var d = lut_dir(in.uv);
    var k = 1.0;
    if (d.y < 0.0) {
        k = 0.35;
        d = normalize(vec3f(d.x, 0.0, d.z) + vec3f(0.0, 0.001, 0.0));
    }
    let sun = frame.sun_dir.xyz;
    // A faint floor so the night sky is not pure black.
    let night = vec3f(0.0015, 0.002, 0.004);
    let c = atmosphere(d, sun, frame.sky.x, frame.sky.y) * frame.sky.w + night;
    return vec4f(c * k, 1.0);
}

struct SkyOut {
    @invariant @builtin(position) position: vec4f,
    @location(0) uv: vec2f,
};

// The full-screen triangle at the far plane (device depth 0 with reversed z), invariant.
@vertex
fn vs_sky(@builtin(vertex_index) i: u32) -> SkyOut {
    let t = fullscreen_vertex(i);
    var o: SkyOut;
    o.position = t.position;
    o.uv = t.uv;
    return o;
}

@fragment
fn fs_sky(in: SkyOut) -> @location(0) vec4f {
    let far = world_from_uv_depth(frame, in.uv, 1e-6);
    let dir = normalize(far - frame.camera_pos.xyz);
    var c = textureSampleLevel(sky_lut, lut_sampler, sky_uv(dir), 0.0).rgb;
    // Sun disk, 0.53° across, with limb darkening, carried by the transmitted sun colour.
    let cos_sun = dot(dir, frame.sun_dir.xyz);
    let disk_cos = cos(0.00465 * frame.sky.z);
    if (cos_sun > disk_cos && dir.y > 0.0) {
        let r = sqrt(max(0.0, 1.0 - (1.0 - cos_sun) / (1.0 - disk_cos)));
        c = c + frame.sun_color.rgb * (0.6 + 0.4 * r) * 2000.0;
    }
    return vec4f(c, 1.0);
}
