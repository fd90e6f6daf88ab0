//! The viewer's adaptive render scale: interactive on a software rasteriser, sharp when still.
//!
//! On lavapipe a 1280×720 frame of the island takes about 1.8 s, so a viewer at full
//! resolution answers a mouse drag once every two seconds. Game engines' editors meet the same
//! problem on slow machines with dynamic resolution (Unreal's `r.DynamicRes`, Unity's dynamic
//! resolution scaling): while something moves, the frame is rendered smaller so that the frame
//! rate holds a target; when everything is still, the editor refines to full resolution.
//!
//! The controller here does that. Its cost model is the one dynamic-resolution controllers use:
//! the frame time is mostly proportional to the pixel count, `t ≈ k · s²` for a render scale
//! `s`, so the scale that meets a target time `T` is `s · √(T / t)`. Each moving frame moves
//! halfway toward that estimate, and renders at the step of [`STEP`] at or below it (a resize
//! re-creates the render targets, so the scale does not change for less). Fixed costs (shadow
//! maps, the ocean's FFT, the viewer's own panel and blit) make the model optimistic when it
//! shrinks and pessimistic when it grows, so the estimate approaches the scale that takes
//! exactly the target from below once it is near; rounding down then keeps the frame at or
//! under the target instead of hovering half a step above it (rounding to the nearest step
//! held the island at 7.3 fps against 8). At [`MIN_SCALE`] the controller stops shrinking.
//!
//! When nothing moves (the camera, the clock, a setting, the sun), the next frame renders at
//! the ceiling (the panel's "render scale", 1.0 by default), and after [`SETTLE_FRAMES`] still
//! frames at that scale the viewer stops re-rendering and only composites the last picture
//! under the panel ([`AdaptiveScale::hold`]), so the panel itself stays responsive.

/// The smallest render scale the controller picks (1280×720 → 160×90).
pub const MIN_SCALE: f32 = 0.125;
/// The scale changes in multiples of this.
pub const STEP: f32 = 1.0 / 32.0;
/// Still frames rendered at the ceiling before the viewer holds the picture (eye adaptation
/// and the water's temporal state settle over them, as `render`'s warm-up does).
pub const SETTLE_FRAMES: u32 = 8;
/// Moving frames rendered below this scale use the renderer's preview geometry
/// ([`AdaptiveScale::preview`]).
pub const PREVIEW_BELOW: f32 = 0.5;
/// The default target frame rate while something moves.
pub const DEFAULT_TARGET_FPS: f32 = 8.0;

#[derive(Clone, Debug, PartialEq)]
pub struct AdaptiveScale {
    /// Off: every frame renders at the ceiling.
    pub enabled: bool,
    /// Frames per second to hold while something moves, 1..=60.
    pub target_fps: f32,
    /// The scale for moving frames before quantizing (kept while still, so motion resumes at
    /// it).
    moving_scale: f32,
    /// The scale of the frame being rendered now.
    current: f32,
    /// Still frames in a row.
    still: u32,
}

impl Default for AdaptiveScale {
    fn default() -> Self {
        AdaptiveScale {
            enabled: true,
            target_fps: DEFAULT_TARGET_FPS,
            moving_scale: 1.0,
            current: 1.0,
            still: 0,
        }
    }
}

/// The largest multiple of [`STEP`] at or below `s` (a hair of slack so that a scale that is a
/// multiple up to rounding stays itself). Rounding down, not to the nearest, is what makes the
/// controller hold the target rather than hover around it: the continuous scale converges to
/// where the frame takes exactly the target time (from below, see [`AdaptiveScale::update`]),
/// and the step at or below it is never slower than that.
fn quantize(s: f32) -> f32 {
    (s / STEP + 1e-3).floor() * STEP
}

impl AdaptiveScale {
    /// The scale of the frame about to be rendered.
    pub fn current(&self) -> f32 {
        self.current
    }

    /// Whether the picture is settled and need not be rendered again (nothing moved for
    /// [`SETTLE_FRAMES`] frames at the ceiling).
    pub fn hold(&self) -> bool {
        self.still > SETTLE_FRAMES
    }

    /// Whether the frame about to be rendered is a moving one below [`PREVIEW_BELOW`], which
    /// draws the renderer's lighter preview geometry (`Renderer::set_preview`: the water's
    /// grid with a quarter of the triangles). At a small scale a CPU rasteriser's frame is
    /// mostly work that does not shrink with the pixels, so the scale alone cannot hold the
    /// target there. A still frame (the refinement at the ceiling) never does.
    pub fn preview(&self) -> bool {
        self.enabled && self.still == 0 && self.current < PREVIEW_BELOW
    }

    /// Pick the scale of the next frame. `moving`: something changed since the last frame;
    /// `last_frame_ms`: how long the last frame took (wall clock) at [`AdaptiveScale::current`]
    /// (None when unknown, e.g. the first frame or a held one); `ceiling`: the panel's render
    /// scale, the most this returns.
    pub fn update(&mut self, moving: bool, last_frame_ms: Option<f64>, ceiling: f32) -> f32 {
        let ceiling = ceiling.clamp(MIN_SCALE, 1.0);
        if !self.enabled {
            self.moving_scale = ceiling;
            self.current = ceiling;
            self.still = if moving { 0 } else { self.still + 1 };
            return ceiling;
        }
        if !moving {
            self.still = self.still.saturating_add(1);
            self.current = ceiling;
            return ceiling;
        }
        self.still = 0;
        if let Some(ms) = last_frame_ms.filter(|m| m.is_finite() && *m > 0.0) {
            let target_ms = 1000.0 / f64::from(self.target_fps.clamp(1.0, 60.0));
            // The scale that would have met the target at the last frame's cost per pixel.
            let ideal = (f64::from(self.current) * (target_ms / ms).sqrt()) as f32;
            self.moving_scale += 0.5 * (ideal - self.moving_scale);
        }
        self.moving_scale = self.moving_scale.clamp(MIN_SCALE, ceiling);
        self.current = quantize(self.moving_scale).clamp(MIN_SCALE, ceiling);
        self.current
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A frame's wall time at scale `s` for a renderer with `fixed` ms of resolution-independent
    /// work and `full` ms of per-pixel work at scale 1.
    fn cost(s: f32, fixed: f64, full: f64) -> f64 {
        fixed + full * f64::from(s * s)
    }

    #[test]
    fn preview_geometry_only_while_moving_at_a_small_scale() {
        let mut a = AdaptiveScale::default();
        for _ in 0..3 {
            a.update(true, Some(1800.0), 1.0);
        }
        assert!(a.current() < PREVIEW_BELOW && a.preview());
        a.update(false, None, 1.0);
        assert!(
            !a.preview(),
            "the still frame at the ceiling is the full picture"
        );
        a.update(true, Some(10.0), 1.0);
        assert!(a.current() >= PREVIEW_BELOW && !a.preview());
        let mut off = AdaptiveScale {
            enabled: false,
            ..Default::default()
        };
        for _ in 0..3 {
            off.update(true, Some(1800.0), 0.25);
        }
        assert!(!off.preview(), "--no-adaptive renders as render does");
    }

    #[test]
    fn holds_the_target_while_moving() {
        // Lavapipe-like: 1.8 s at full scale, 40 ms fixed.
        let mut a = AdaptiveScale::default();
        let mut ms = None;
        for _ in 0..30 {
            let s = a.update(true, ms, 1.0);
            ms = Some(cost(s, 40.0, 1760.0));
        }
        let fps = 1000.0 / ms.unwrap();
        assert!(
            (fps - 8.0).abs() < 8.0 * 0.15,
            "fps {fps:.2} at scale {}",
            a.current()
        );
        assert!(a.current() < 0.35 && a.current() >= MIN_SCALE);
    }

    #[test]
    fn holds_at_or_above_the_target_with_large_fixed_costs() {
        // Island-like on lavapipe (measured 2026-12-24): 557 ms at full scale, about 115 ms
        // of it fixed (shadow maps, prepass vertices, the panel and the blit), so the scale
        // that meets 125 ms lies between two steps.
        let mut a = AdaptiveScale::default();
        let mut ms = None;
        let mut tail = Vec::new();
        for i in 0..60 {
            let s = a.update(true, ms, 1.0);
            ms = Some(cost(s, 115.0, 442.0));
            if i >= 40 {
                tail.push(ms.unwrap());
            }
        }
        for t in &tail {
            let fps = 1000.0 / t;
            assert!(
                (8.0..8.0 * 1.15).contains(&fps),
                "fps {fps:.2} at scale {}",
                a.current()
            );
        }
    }

    #[test]
    fn a_fast_machine_stays_at_the_ceiling() {
        let mut a = AdaptiveScale::default();
        let mut ms = None;
        for _ in 0..20 {
            let s = a.update(true, ms, 1.0);
            ms = Some(cost(s, 1.0, 10.0));
        }
        assert_eq!(a.current(), 1.0);
        // ... and the panel's render scale is the ceiling.
        let s = a.update(true, ms, 0.5);
        assert_eq!(s, 0.5);
    }

    #[test]
    fn fixed_costs_above_the_target_bottom_out_at_the_minimum() {
        let mut a = AdaptiveScale::default();
        let mut ms = None;
        for _ in 0..40 {
            let s = a.update(true, ms, 1.0);
            ms = Some(cost(s, 300.0, 1500.0));
        }
        assert_eq!(a.current(), MIN_SCALE);
    }

    #[test]
    fn refines_when_still_then_holds_and_resumes_at_the_moving_scale() {
        let mut a = AdaptiveScale::default();
        let mut ms = None;
        for _ in 0..30 {
            let s = a.update(true, ms, 1.0);
            ms = Some(cost(s, 40.0, 1760.0));
        }
        let moving = a.current();
        assert!(moving < 1.0);
        assert_eq!(a.update(false, ms, 1.0), 1.0, "still: full resolution");
        assert!(!a.hold());
        for _ in 0..SETTLE_FRAMES {
            a.update(false, Some(1800.0), 1.0);
        }
        assert!(a.hold(), "settled after {SETTLE_FRAMES} more still frames");
        // Motion again: back to the moving scale at once, not from the full frame's cost.
        let s = a.update(true, None, 1.0);
        assert_eq!(s, moving);
        assert!(!a.hold());
    }

    #[test]
    fn scales_are_quantized_and_steady() {
        let mut a = AdaptiveScale::default();
        let mut ms = None;
        let mut seen = Vec::new();
        for _ in 0..60 {
            let s = a.update(true, ms, 1.0);
            assert_eq!(quantize(s), s);
            seen.push(s);
            ms = Some(cost(s, 40.0, 1760.0));
        }
        // Converged: the last 20 frames use at most two neighbouring scales.
        let tail = &seen[40..];
        let lo = tail.iter().cloned().fold(f32::MAX, f32::min);
        let hi = tail.iter().cloned().fold(f32::MIN, f32::max);
        assert!(hi - lo <= STEP + 1e-6, "{tail:?}");
    }

    #[test]
    fn disabled_is_the_ceiling() {
        let mut a = AdaptiveScale {
            enabled: false,
            ..Default::default()
        };
        assert_eq!(a.update(true, Some(5000.0), 0.75), 0.75);
        assert_eq!(a.update(false, Some(5000.0), 0.75), 0.75);
    }
}
