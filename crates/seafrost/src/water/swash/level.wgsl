// The swash's cycle (water/swash), as `water::swash::cpu` has it on the CPU (keep the two in
// step): the run-up's level through one wave period, and how wet and how foamy it leaves a
// point of the beach.
#define_import_path seafrost::swash

// Fraction of the period that the uprush takes; the backwash takes the rest.
const UPRUSH: f32 = 0.3;

// The sheet's edge at cycle progress q ∈ [0, 1) (0: the wave arrives), as a fraction of the
// run-up height: up fast (a quarter sine over UPRUSH), back slowly (a parabola to 0).
fn swash_level(q: f32) -> f32 {
    let up = sin(0.5 * 3.14159265 * clamp(q / UPRUSH, 0.0, 1.0));
    let back = (1.0 - q) / (1.0 - UPRUSH);
    return select(back * back, up, q < UPRUSH);
}

// 1 inside the run-up; fading out over its top 15 % and below the sea (the sand under the
// water is the water's to shade)
fn swash_inside(l: f32) -> f32 {
    return (1.0 - smoothstep(0.85, 1.0, l)) * smoothstep(-0.3, 0.0, l);
}

// How wet a point at level l (its height above the sea over the run-up height) is at
// progress q: 1 while the sheet covers it, drying as exp(−Δ/dry) over the Δ periods since
// the backwash left it, never below `damp` inside the run-up (the sand stays damp between
// waves); 0 above the run-up and under the sea (`swash_inside`).
fn swash_wetness(l: f32, q: f32, dry: f32, damp: f32) -> f32 {
    let lc = clamp(l, 0.0, 1.0);
    // when the uprush reaches it and the backwash leaves it, in this cycle
    let q_in = UPRUSH * asin(lc) / (0.5 * 3.14159265);
    let q_out = 1.0 - (1.0 - UPRUSH) * sqrt(lc);
    let covered = q >= q_in && q <= q_out;
    let since = select(q - q_out, q + 1.0 - q_out, q < q_in);
    let w = select(max(exp(-since / max(dry, 1e-3)), damp), 1.0, covered);
    return w * swash_inside(l);
}

// The foam the sheet carries at a point at level l, at progress q: a band just behind its
// edge (the bore's front), bright in the uprush and thinning as it runs back.
fn swash_foam(l: f32, q: f32) -> f32 {
    let edge = swash_level(q);
    let behind = edge - l;
    let band = smoothstep(0.0, 0.02, behind) * (1.0 - smoothstep(0.03, 0.14, behind));
    let strength = select(mix(1.0, 0.35, (q - UPRUSH) / (1.0 - UPRUSH)), 1.0, q < UPRUSH);
    return band * strength * swash_inside(l);
}
