// particles.simulate: one invocation per particle slot runs this frame's fixed steps for its
// slot (spawn, integrate, collide with the water, die), then appends the live particle to its
// blend mode's draw list (an atomic count that is the indirect draw's instance count).
// The CPU twin is particles/cpu.rs; keep the two in step.
#import seafrost::waterline::wave_height

struct Particle {
    pos: vec3f,
    age: u32,
    vel: vec3f,
    id: u32,
};

// One sprite of the draw lists (the draw's instance vertex buffer).
struct Instance {
    pos_size: vec4f, // world position (extrapolated to the frame's time), diameter (m)
    color: vec4f,    // linear rgb, opacity
    misc: vec4f,     // soft distance (m), lit, sprite (0 soft, 1 smoke), random in [0, 1)
};

// Keep in sync with `EmitterGpu` in particles/mod.rs.
struct Emitter {
    position: vec4f,        // xyz, shape (0 point, 1 sphere, 2 box, 3 disc, 4 fed by bursts)
    extent: vec4f,          // xyz, velocity spread (m/s); fed: first burst, bursts, ball radius (m)
    velocity: vec4f,        // xyz, drag (1/s)
    gravity: vec4f,         // xyz, restitution
    wind: vec4f,            // xyz, lit
    look: vec4f,            // size at birth, at death, soft distance, sprite
    color0: vec4f,
    color1: vec4f,
    slots: vec4u,           // first slot, capacity, lifetime steps, seed
    spawn: vec4u,           // spawn index of the first step's first birth (low 32 bits), the same mod capacity, on_water (0 die, 1 bounce, 2 ignore), foam counts per drowned particle
};

// A fed emitter's burst (particles/spray.rs `BurstGpu`).
struct Burst {
    position: vec4f, // xyz, velocity spread (m/s)
    velocity: vec4f, // xyz (m/s), unused
    range: vec4u,    // the frame's first birth that is this burst's, count, unused, unused
};

// Keep in sync with `SimUniform` in particles/mod.rs.
struct Sim {
    counts: vec4u, // steps this frame, emitters, reset (1: clear every slot first), total slots
    lists: vec4u,  // unused, compact (1: append to the lists, 0: one instance per slot), unused, unused
    water: vec4f,  // sea level (m), tile size L (m), tile texels N, water (1) or none (0)
    frame: vec4f,  // seconds past the last step (extrapolation), step (s), ceiling (world y no point of the water reaches), unused
    foam: vec4f,   // the foam map's window: centre x, z (m), cell (m), cells per side (0: no foam)
};

const DEAD: u32 = 0xffffffffu;
const TAU: f32 = 6.28318530718;
// Rows of the spawn table per step (MAX_EMITTERS).
const ROW: u32 = 16u;

@group(0) @binding(0) var<storage, read> sim: Sim;
@group(0) @binding(1) var<storage, read> emitters: array<Emitter, 16>;
// Births before each of this frame's steps, relative to the first: [step * ROW + emitter].
@group(0) @binding(2) var<storage, read> spawn_table: array<u32>;
@group(0) @binding(3) var<storage, read_write> particles: array<Particle>;
@group(0) @binding(4) var<storage, read_write> instances: array<Instance>;
// One indirect draw per emitter: vertex count, instance count, first vertex, first instance.
@group(0) @binding(5) var<storage, read_write> draw_args: array<atomic<u32>, 64>;
// The FFT ocean's displacement [λDx, h, λDz, J] (a 1×1 zero texture with a flat sea).
@group(0) @binding(6) var displacement: texture_2d<f32>;
// The water's particle-foam counts (water/particle_foam.rs), toroidal cells around the camera.
@group(0) @binding(7) var<storage, read_write> foam_counts: array<atomic<u32>>;
// This frame's bursts of the fed emitters (each emitter's range: extent.x, extent.y).
@group(0) @binding(8) var<storage, read> bursts: array<Burst>;

// Binary-search steps over a fed emitter's bursts (spray::SEARCH_STEPS).
const SEARCH_STEPS: u32 = 13u;

fn pcg(v: u32) -> u32 {
    let s = v * 747796405u + 2891336453u;
    let w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    return (w >> 22u) ^ w;
}

fn rnd(seed: u32, k: u32, c: u32) -> f32 {
    let h = pcg(pcg(seed ^ pcg(k)) + c);
    return f32(h >> 8u) * (1.0 / 16777216.0);
}

fn sphere_dir(u: f32, v: f32) -> vec3f {
    let z = 2.0 * u - 1.0;
    let r = sqrt(max(1.0 - z * z, 0.0));
    let phi = TAU * v;
    return vec3f(r * cos(phi), z, r * sin(phi));
}

// Particle k, birth r of this frame, of a fed emitter (spray::spawn_burst): the burst whose
// running sum holds r, by a fixed-length search (no early exit), then a ball around it.
fn spawn_burst(e: Emitter, k: u32, r: u32) -> Particle {
    let seed = e.slots.w;
    var lo = u32(e.extent.x);
    var hi = lo + u32(e.extent.y);
    for (var it = 0u; it < SEARCH_STEPS; it = it + 1u) {
        if (hi - lo > 1u) {
            let mid = (lo + hi) / 2u;
            if (bursts[mid].range.x <= r) { lo = mid; } else { hi = mid; }
        }
    }
    let b = bursts[lo];
    let d = sphere_dir(rnd(seed, k, 1u), rnd(seed, k, 2u));
    let rad = e.extent.z * pow(rnd(seed, k, 0u), 1.0 / 3.0);
    let v = sphere_dir(rnd(seed, k, 4u), rnd(seed, k, 5u));
    let sp = b.position.w * pow(rnd(seed, k, 3u), 1.0 / 3.0);
    var p: Particle;
    p.pos = b.position.xyz + d * rad;
    p.age = 0u;
    p.vel = b.velocity.xyz + v * sp;
    p.id = k;
    return p;
}

fn spawn(e: Emitter, k: u32, r: u32) -> Particle {
    if (u32(e.position.w) == 4u) { return spawn_burst(e, k, r); }
    let seed = e.slots.w;
    let shape = u32(e.position.w);
    let x = e.extent.xyz;
    var offset = vec3f(0.0);
    if (shape == 1u) {
        offset = sphere_dir(rnd(seed, k, 1u), rnd(seed, k, 2u)) * (x.x * pow(rnd(seed, k, 0u), 1.0 / 3.0));
    } else if (shape == 2u) {
        offset = (2.0 * vec3f(rnd(seed, k, 0u), rnd(seed, k, 1u), rnd(seed, k, 2u)) - 1.0) * x;
    } else if (shape == 3u) {
        let rad = x.x * sqrt(rnd(seed, k, 0u));
        let phi = TAU * rnd(seed, k, 1u);
        offset = vec3f(rad * cos(phi), 0.0, rad * sin(phi));
    }
    let d = sphere_dir(rnd(seed, k, 4u), rnd(seed, k, 5u));
    let sp = e.extent.w * pow(rnd(seed, k, 3u), 1.0 / 3.0);
    var p: Particle;
    p.pos = e.position.xyz + offset;
    p.age = 0u;
    p.vel = e.velocity.xyz + d * sp;
    p.id = k;
    return p;
}

fn surface_height(x: f32, z: f32) -> f32 {
    return sim.water.x + wave_height(displacement, vec2f(x, z), sim.water.y, sim.water.z);
}

// Add `amount` counts of foam at world (x, z) (particle_foam::cell_of).
fn splat_foam(x: f32, z: f32, amount: u32) {
    let cell = sim.foam.z;
    let n = i32(sim.foam.w);
    let half = 0.5 * sim.foam.w * cell - 2.0 * cell;
    if (n < 1 || amount == 0u || abs(x - sim.foam.x) >= half || abs(z - sim.foam.y) >= half) { return; }
    let i = ((i32(floor(x / cell)) % n) + n) % n;
    let j = ((i32(floor(z / cell)) % n) + n) % n;
    atomicAdd(&foam_counts[j * n + i], amount);
}

// One step of h seconds (cpu::step_particle).
fn step(e: Emitter, p_in: Particle, h: f32) -> Particle {
    var p = p_in;
    if (p.age == DEAD) { return p; }
    let a = e.gravity.xyz + e.velocity.w * (e.wind.xyz - p.vel);
    p.vel = p.vel + a * h;
    p.pos = p.pos + p.vel * h;
    p.age = p.age + 1u;
    let on_water = e.spawn.z;
    // Above the ceiling (the highest texel of the displacement, plus a margin) the surface
    // cannot be higher than the particle: the same answer without the 9 bilinear lookups.
    if (on_water != 2u && sim.water.w > 0.5 && p.pos.y < sim.frame.z) {
        let y = surface_height(p.pos.x, p.pos.z);
        if (p.pos.y < y) {
            if (on_water == 0u) {
                p.age = DEAD;
                splat_foam(p.pos.x, p.pos.z, e.spawn.w);
                return p;
            }
            p.pos.y = y;
            if (p.vel.y < 0.0) { p.vel.y = -p.vel.y * e.gravity.w; }
        }
    }
    if (p.age >= e.slots.z) { p.age = DEAD; }
    return p;
}

@compute @workgroup_size(64)
fn simulate(@builtin(global_invocation_id) gid: vec3u) {
    let i = gid.x;
    if (i >= sim.counts.w) { return; }
    // the emitter whose slots hold i (their order is by blend mode, not the scene's)
    var ei = 0u;
    for (var k = 0u; k < sim.counts.y; k = k + 1u) {
        let s = emitters[k].slots;
        if (i >= s.x && i < s.x + s.y) { ei = k; }
    }
    let e = emitters[ei];
    let slot = i - e.slots.x;
    let cap = e.slots.y;
    var p = particles[i];
    if (sim.counts.z == 1u) { p.age = DEAD; }
    // The births r (relative to the frame's first) that land in this slot: r ≡ q (mod cap).
    let q = (slot + cap - e.spawn.y) % cap;
    let h = sim.frame.y;
    // A dead slot that no birth of this frame reaches (its first would be birth q) has
    // nothing to step: most of a spray emitter's slots, most frames.
    let births = spawn_table[sim.counts.x * ROW + ei];
    if (p.age != DEAD || q < births) {
        for (var j = 0u; j < sim.counts.x; j = j + 1u) {
            let r0 = spawn_table[j * ROW + ei];
            let r1 = spawn_table[(j + 1u) * ROW + ei];
            if (r1 > q) {
                let r = q + cap * ((r1 - 1u - q) / cap);
                if (r >= r0) { p = spawn(e, e.spawn.x + r, r); }
            }
            p = step(e, p, h);
        }
    }
    particles[i] = p;

    // The emitter's draw list, over its own slots' range of the instances.
    var out = i;
    if (sim.lists.y == 1u) {
        if (p.age == DEAD) { return; }
        out = e.slots.x + atomicAdd(&draw_args[ei * 4u + 1u], 1u);
    }
    let t = f32(p.age) / f32(e.slots.z);
    let r = rnd(e.slots.w, p.id, 6u);
    var inst: Instance;
    let size = mix(e.look.x, e.look.y, t) * (0.8 + 0.4 * r);
    inst.pos_size = vec4f(p.pos + p.vel * sim.frame.x, select(size, 0.0, p.age == DEAD));
    inst.color = mix(e.color0, e.color1, t);
    inst.misc = vec4f(e.look.z, e.wind.w, e.look.w, r);
    instances[out] = inst;
}
