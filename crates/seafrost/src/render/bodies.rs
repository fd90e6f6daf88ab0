//! The dynamic floating bodies' step in the frame's prepare step (after the water's live
//! settings, before the wave field, which free bodies push where they are, and before the
//! objects are placed): `crate::water::float::bodies` on the water's live settings, with
//! the `floating_bodies` and `floating_field_steps` counters and the `water.bodies` CPU time
//! for `seafrost bench`.

use crate::scene::Scene;

/// The counter of the wave-field steps the bodies' fields took this frame
/// (`crate::water::float::wake`).
pub const FIELD_COUNTER: &str = "floating_field_steps";

/// The frame's step of the bodies (in the prepare step, before the water's, so that the wave
/// field can be pushed by the free bodies' poses; before the objects are placed): the counter
/// [`crate::water::float::bodies::COUNTER`] and the CPU time `water.bodies`.
pub fn prepare(
    effects: &mut crate::render::effects::Effects,
    scene: &Scene,
    interaction: &crate::water::interaction::InteractionSettings,
    (t, dt): (f32, f32),
    stats: &mut crate::frame::FrameStats,
) {
    let start = std::time::Instant::now();
    let shore = effects.water.as_ref().and_then(|w| w.water.shore_waves());
    effects.bodies.set_shore(shore);
    let settings = effects.water.as_ref().map(|w| &w.water.settings);
    let kinematic = |tau: f32| super::prepare::object_worlds(scene, tau, None);
    effects.bodies.prepare_with_wake(
        scene,
        settings,
        Some((interaction, &kinematic)),
        scene.sea.level,
        t,
        dt,
    );
    if effects.water.is_some() {
        stats.counter(
            crate::water::float::bodies::COUNTER,
            effects.bodies.count() as f64,
        );
        stats.counter(FIELD_COUNTER, effects.bodies.field_steps_last_frame as f64);
        stats.cpu("water.bodies", start.elapsed().as_secs_f64() * 1e3);
    }
}
