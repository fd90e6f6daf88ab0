//! The viewer's "drop a crate" (key C, and the panel's "Floating bodies" section): a wooden
//! crate ([`seafrost::scene::buoyant::add_dropped_crate`]) appears 6 m in front of the
//! camera with its bottom 2 m above the water there and falls at the clock's current time; the
//! renderer simulates it as a free buoyant body (`seafrost::water::float::bodies`), so it
//! splashes, bobs and settles. The scene is rebuilt with it (as a reload is), the camera and
//! the clock kept, and the other bodies' simulation carried over. Before its release (the
//! clock taken back) it hangs where it was dropped.

use super::Viewer;
use glam::Vec3;
use seafrost::render::Renderer;
use seafrost::scene::buoyant::{CRATE_HALF_EXTENTS, add_dropped_crate};
use seafrost::water::float::bodies;
use seafrost_ocean::WaterSurface;

/// How far in front of the camera the crate appears, m.
const AHEAD: f32 = 6.0;
/// How high its bottom starts above the water, m.
const DROP_HEIGHT: f32 = 2.0;

impl Viewer {
    pub(super) fn drop_crate(&mut self) {
        let pose = self.pose_now();
        let fwd = pose.target - pose.position;
        let flat = Vec3::new(fwd.x, 0.0, fwd.z).normalize_or(Vec3::NEG_Z);
        let at = pose.position + flat * AHEAD;
        let water = self
            .renderer
            .water_surface()
            .map(|w| w.height_at(at.x, at.z))
            .unwrap_or(0.0)
            + self.scene.sea.level;
        let centre = Vec3::new(at.x, water + DROP_HEIGHT + CRATE_HALF_EXTENTS[1], at.z);
        let yaw = flat.x.atan2(flat.z);
        let mut scene = self.scene.clone();
        // Released one body step from now, after every step the bodies have taken, so that
        // the new renderer carries their runs on ([`Renderer::carry_bodies_from`]).
        let release = self.clock.time + bodies::STEP_S as f32;
        let i = add_dropped_crate(&mut scene, centre, yaw, release);
        let settings = self.renderer.settings.clone();
        match Renderer::new(&self.gpu, &scene, self.renderer.size(), settings) {
            Ok(mut r) => {
                r.carry_bodies_from(&mut self.renderer);
                self.renderer = r;
                self.scene = scene;
                self.blit.set_source(&self.gpu, self.renderer.output());
                self.tools.last_written = Some(format!(
                    "dropped {} at ({:.1}, {:.1}, {:.1}), t = {:.2} s",
                    self.scene.objects[i].name, centre.x, centre.y, centre.z, self.clock.time
                ));
            }
            Err(e) => self.message = Some(format!("could not drop a crate: {e}")),
        }
    }
}
