// A rolling wave's cross-section (water/rollers): the curl of water that a breaking crest
// throws forward, as `water::rollers::cpu::section` has it on the CPU (keep the two in step).
#define_import_path seafrost::roller

// The section at s ∈ [0, 1] across it (0: behind the crest, under the water; 1: the lip's
// tip, fallen in front of the crest) of a crest of amplitude `a` (m) breaking by `b` (0..=1)
// in water `depth` m deep; `size` is the curl's radius per metre of amplitude and `lean`
// stretches it forward. Returns the offset from the crest's surface point along the wave's
// travel (x) and up (y) in metres, and the section's unit normal in the same plane (z, w).
//
// The curl: r = size · a, grown in as the wave starts to break (b from 0 to 0.15) and gone where the
// water is shallower than 0.5 m; the angle θ runs from −0.8 rad (behind the crest) to θmax,
// from 1.2 rad (a spilling lip) to 2.8 rad (plunging) as b grows; the point is
// (lean·r·sin θ, r·(cos θ − 1) + lift) with a lift of r·sin(π s) that stands the roller
// up on the crest.
fn roller_section(s: f32, a: f32, b: f32, depth: f32, size: f32, lean: f32) -> vec4f {
    let r = size * max(a, 0.0) * smoothstep(0.0, 0.15, b) * smoothstep(0.05, 0.5, depth);
    let span = mix(1.2, 2.8, smoothstep(0.1, 0.9, b)) + 0.8;
    let th = -0.8 + s * span;
    let lift = 1.0 * r * sin(3.14159265 * s);
    let x = lean * r * sin(th);
    let y = r * (cos(th) - 1.0) + lift;
    // d/dθ of (x, y); the normal is the tangent turned a quarter clockwise (up at the top)
    let dlift = 1.0 * r * 3.14159265 * cos(3.14159265 * s) / span;
    let tx = lean * r * cos(th);
    let ty = -r * sin(th) + dlift;
    let len = sqrt(tx * tx + ty * ty);
    var n = vec2f(0.0, 1.0);
    if (len > 1e-9) { n = vec2f(-ty, tx) / len; }
    return vec4f(x, y, n.x, n.y);
}
