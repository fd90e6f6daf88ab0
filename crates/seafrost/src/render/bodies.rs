//! The dynamic floating bodies' step in the frame's prepare step (after the water's, before
//! the objects are placed): `crate::water::float::bodies` on the water's live settings, with
//! the `floating_bodies` counter and the `water.bodies` CPU time for `seafrost bench`.

use crate::scene::Scene;

/// The frame's step of the bodies (in the prepare step, after the water's, before the objects
/// are placed): the counter [`crate::water::float::bodies::COUNTER`] and the CPU time `water.bodies`.
pub fn prepare(
    effects: &mut crate::render::effects::Effects,
    scene: &Scene,
    (t, dt): (f32, f32),
    stats: &mut crate::frame::FrameStats,
) {
    let start = std::time::Instant::now();
    let settings = effects.water.as_ref().map(|w| &w.water.settings);
    effects
        .bodies
        .prepare(scene, settings, scene.sea.level, t, dt);
    if effects.water.is_some() {
        stats.counter(
            crate::water::float::bodies::COUNTER,
            effects.bodies.count() as f64,
        );
        stats.cpu("water.bodies", start.elapsed().as_secs_f64() * 1e3);
    }
}
