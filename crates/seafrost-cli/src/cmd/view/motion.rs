//! The viewer's frame delta: motion at a nominal frame rate, never the wall clock's.
//!
//! Camera and object motion blur, the water's velocity and eye adaptation read the frame's
//! `dt` and the camera "one frame before". A game at 30 fps blurs over 1/30 s of motion. The
//! viewer on a software rasteriser draws a frame every second or two; with the wall clock's
//! delta, the whole island would smear across the screen. So the viewer renders every frame as
//! a frame of a game running at the nominal rate ([`super::panel::ViewerOptions::nominal_fps`],
//! the scene's `[camera] fps` where it has one, else 30):
//! - `dt` is `1 / fps`;
//! - on the scene's camera path, the camera before is the path's pose at `time − dt`, exactly
//!   as `seafrost render --fps` does, so a paused viewer frame and `render` at the same time
//!   agree;
//! - with the fly camera, the camera before is the last rendered pose, moved back along the
//!   motion since then to where it was `dt` ago (linear in position and target).
//!
//! The scene's time still follows the wall clock (or the time controls).

use seafrost::render::FrameInput;
use seafrost::scene::{CameraPose, Scene};

/// The camera `nominal_dt` before `now`, on a motion from `last` (rendered `wall_dt` seconds
/// ago) to `now`: the same pose when nothing moved or no time passed.
pub fn pose_before(
    now: &CameraPose,
    last: &CameraPose,
    wall_dt: f32,
    nominal_dt: f32,
) -> CameraPose {
    // (NaN fails both tests and means no motion too.)
    let moved = wall_dt > 1e-6 && nominal_dt > 0.0;
    if !moved {
        return *now;
    }
    // Fraction of the way back to `last`. Above 1 (a frame faster than the nominal rate) it
    // extrapolates; the cap keeps one stalled frame from inventing a huge motion.
    let f = (nominal_dt / wall_dt).min(4.0);
    CameraPose {
        position: now.position + (last.position - now.position) * f,
        target: now.target + (last.target - now.target) * f,
        roll: now.roll + (last.roll - now.roll) * f,
    }
}

/// Where the frame's camera comes from.
pub enum CameraSource<'a> {
    /// The scene's own path.
    Path,
    /// A free camera: its pose now, and the last rendered pose with the wall time since then
    /// (None after a cut).
    Free {
        now: CameraPose,
        last: Option<(&'a CameraPose, f32)>,
    },
}

/// The frame input at scene `time`, with motion over one frame at `nominal_fps`.
pub fn frame_input(
    scene: &Scene,
    time: f32,
    nominal_fps: f32,
    camera: CameraSource<'_>,
    frame_index: u64,
) -> FrameInput {
    let dt = 1.0 / nominal_fps.max(1.0);
    let (now, before) = match camera {
        CameraSource::Path => (scene.camera_at(time), scene.camera_at(time - dt)),
        CameraSource::Free { now, last } => {
            let before = match last {
                Some((last, wall_dt)) => pose_before(&now, last, wall_dt, dt),
                None => now,
            };
            (now, before)
        }
    };
    FrameInput {
        time,
        dt,
        camera: now,
        prev_camera: before,
        frame_index,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn pose(x: f32) -> CameraPose {
        CameraPose {
            position: Vec3::new(x, 1.0, 0.0),
            target: Vec3::new(x, 1.0, -1.0),
            roll: 0.0,
        }
    }

    #[test]
    fn a_slow_frame_blurs_over_the_nominal_step_only() {
        // 2 m in 1.8 s (a lavapipe frame); at 30 fps the camera moved 2 / 1.8 / 30 m.
        let p = pose_before(&pose(2.0), &pose(0.0), 1.8, 1.0 / 30.0);
        let want = 2.0 - 2.0 / 1.8 / 30.0;
        assert!((p.position.x - want).abs() < 1e-5, "{}", p.position.x);
        assert!((p.target.x - want).abs() < 1e-5);
    }

    #[test]
    fn no_motion_or_no_time_is_no_blur() {
        assert_eq!(
            pose_before(&pose(1.0), &pose(1.0), 0.5, 1.0 / 30.0),
            pose(1.0)
        );
        assert_eq!(
            pose_before(&pose(1.0), &pose(0.0), 0.0, 1.0 / 30.0),
            pose(1.0)
        );
    }

    #[test]
    fn a_fast_frame_extrapolates_with_a_cap() {
        // 120 fps frames at a 30 fps nominal rate: the step before is 4 frames back.
        let p = pose_before(&pose(1.0), &pose(0.9), 1.0 / 120.0, 1.0 / 30.0);
        assert!((p.position.x - 0.6).abs() < 1e-5, "{}", p.position.x);
        let p = pose_before(&pose(1.0), &pose(0.9), 1e-4, 1.0 / 30.0);
        assert!(
            (p.position.x - 0.6).abs() < 1e-5,
            "capped at 4×: {}",
            p.position.x
        );
    }

    #[test]
    fn the_path_matches_render() {
        let scene = seafrost::testbed::courtyard(2);
        let fps = 24.0;
        let v = frame_input(&scene, 3.0, fps, CameraSource::Path, 7);
        let r = FrameInput::from_scene(&scene, 3.0 - 7.0 / fps, 7, fps, false);
        assert!((v.time - r.time).abs() < 1e-5);
        assert!((v.dt - r.dt).abs() < 1e-7);
        assert!(v.camera.position.distance(r.camera.position) < 1e-4);
        assert!(v.prev_camera.position.distance(r.prev_camera.position) < 1e-4);
    }
}
