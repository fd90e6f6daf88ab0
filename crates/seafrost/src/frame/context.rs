//! The frame context: everything the passes of one frame read, computed once by the
//! renderer's `prepare` step (`render::prepare`) before any pass is recorded. No pass
//! recomputes a camera, the sun, a cascade, a light's slot or an object's motion.

use super::SceneGpu;
use crate::camera::{Cascade, Frustum};
use crate::gpu::Gpu;
use crate::scene::{CameraPose, InReflection, Scene};
use glam::{Mat4, Vec3};

/// What one frame needs from the caller: the time, the step since the previous frame, and the
/// camera now and then (so that a viewer's fly camera and a scene's path work alike).
#[derive(Clone, Copy, Debug)]
pub struct FrameInput {
    pub time: f32,
    pub dt: f32,
    pub camera: CameraPose,
    pub prev_camera: CameraPose,
    pub frame_index: u64,
}

impl FrameInput {
    /// Frame `index` of a scene's own camera path at `fps`, starting at `start`.
    /// With `static_camera`, the camera stays at its pose at `start`.
    pub fn from_scene(
        scene: &Scene,
        start: f32,
        index: u64,
        fps: f32,
        static_camera: bool,
    ) -> FrameInput {
        let dt = 1.0 / fps;
        let time = start + index as f32 * dt;
        let (ct, pt) = if static_camera {
            (start, start)
        } else {
            (time, time - dt)
        };
        FrameInput {
            time,
            dt,
            camera: scene.camera_at(ct),
            prev_camera: scene.camera_at(pt),
            frame_index: index,
        }
    }
}

/// The main camera of the frame, now and one frame before.
#[derive(Clone, Copy, Debug)]
pub struct View {
    pub view: Mat4,
    pub prev_view: Mat4,
    pub inv_view: Mat4,
    pub prev_inv_view: Mat4,
    /// Reversed-z, infinite-far projection (the same for both frames).
    pub proj: Mat4,
    pub view_proj: Mat4,
    pub prev_view_proj: Mat4,
    pub frustum: Frustum,
    pub position: Vec3,
    pub prev_position: Vec3,
    pub forward: Vec3,
    pub near: f32,
    pub fov_y_deg: f32,
    pub aspect: f32,
}

/// The sun of the frame: direction toward it, transmitted colour, the sky's ambient.
#[derive(Clone, Copy, Debug)]
pub struct SunLight {
    pub dir: Vec3,
    pub color: Vec3,
    /// Above (or just below) the horizon: the cascades are drawn.
    pub up: bool,
    /// Up and bright: it lights the scene and may cast shafts.
    pub lit: bool,
    /// Hemisphere ambient: up, horizon, down.
    pub ambient: [Vec3; 3],
}

/// Per-frame CPU state of a drawable.
#[derive(Clone, Copy, Debug)]
pub struct DrawState {
    /// Its world matrix this frame.
    pub model: Mat4,
    pub center: Vec3,
    pub radius: f32,
    /// Its transform or bones changed since the previous frame (object motion blur draws it).
    pub moving: bool,
    /// Upper bound of any vertex's motion since the previous frame (world units).
    pub motion: f32,
    /// Its frost amount is above 0 this frame (drawn with the frost pipelines).
    pub frozen: bool,
    /// How it appears in the planar reflection; `Only` objects skip every main-view pass.
    pub in_reflection: InReflection,
    /// Its material is blended (alpha or additive): drawn by `scene.transparent`, not the
    /// prepass and `scene.opaque`.
    pub blended: bool,
}

impl DrawState {
    /// Drawn in the main view (not a reflection-only stand-in).
    pub fn main(&self) -> bool {
        self.in_reflection != InReflection::Only
    }
}

/// A point light of the frame that survived culling.
#[derive(Clone, Copy, Debug)]
pub struct LightNow {
    pub pos: Vec3,
    pub radius: f32,
    pub color: Vec3,
    /// Its cube-shadow slot, or -1.
    pub shadow_slot: i32,
}

/// The camera mirrored in the water plane, when the planar reflection is re-rendered this frame.
#[derive(Clone, Copy, Debug)]
pub struct MirrorView {
    pub frustum: Frustum,
    pub position: Vec3,
}

/// Where the camera is relative to the water (computed on the CPU from the very surface that
/// is drawn: the FFT frame's inverted displacement, or the sum of sines).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WaterCamera {
    /// The scene has water (and the underwater effects are on).
    pub present: bool,
    /// The surface's height above the camera's (x, z), world metres.
    pub surface: f32,
    /// The camera's eye is below the surface.
    pub below: bool,
    /// Some of the near plane is in the water: the waterline may cross the screen, and the
    /// underwater passes run (`below` or `at_surface`).
    pub at_surface: bool,
    /// Seconds since the eye last left the water (None: not since the renderer started, or
    /// it is below now). Drives the drops on the lens.
    pub since_surfaced: Option<f32>,
}

impl WaterCamera {
    /// Some of the view starts in the water: the underwater passes have work.
    pub fn in_water(&self) -> bool {
        self.present && (self.below || self.at_surface)
    }
}

/// Everything the passes of one frame read. Built once per frame by the renderer.
pub struct FrameContext<'a> {
    pub gpu: &'a Gpu,
    pub scene: &'a Scene,
    pub input: FrameInput,
    /// Size of the frame's targets.
    pub size: (u32, u32),
    /// Frames rendered before this one (not counting motion-reference sub-frames).
    pub frames_rendered: u64,
    pub view: View,
    pub sun: SunLight,
    /// One per drawable of [`SceneGpu::drawables`].
    pub draws: Vec<DrawState>,
    /// The sun's cascades (empty when the sun is down).
    pub cascades: Vec<Cascade>,
    /// Visible point lights, in light-batch order.
    pub lights: Vec<LightNow>,
    /// Shadow-casting lights: (index into `lights`, its six face matrices), one per slot.
    pub shadow_slots: Vec<(usize, [Mat4; 6])>,
    /// Light batches of [`crate::frame::uniforms::LIGHTS_PER_PASS`] (at least 1); the
    /// reflection's batch follows them ([`Self::reflection_batch`]).
    pub light_batches: usize,
    /// The mirrored camera, when the reflection is re-rendered this frame.
    pub mirror: Option<MirrorView>,
    /// The camera and the water.
    pub water_camera: WaterCamera,
    /// A `--motion-reference` sub-frame: the HDR image is summed and post is skipped.
    pub reference_subframe: bool,
    /// The scene on the GPU: drawables, meshes, materials, shared bind groups.
    pub gpu_scene: &'a SceneGpu,
}

impl FrameContext<'_> {
    /// The dynamic offset of the planar reflection's light batch: the first
    /// [`crate::frame::uniforms::REFLECTION_LIGHTS`] lights, after the main view's batches.
    pub fn reflection_batch(&self) -> u32 {
        crate::frame::gpu_scene::UniformArray::offset(self.light_batches)
    }
    /// The drawables visible in the main view (frustum-culled, reflection-only ones left out).
    pub fn visible(&self) -> impl Iterator<Item = usize> + '_ {
        self.draws
            .iter()
            .enumerate()
            .filter(|(_, s)| {
                !s.blended && s.main() && self.view.frustum.intersects_sphere(s.center, s.radius)
            })
            .map(|(i, _)| i)
    }

    /// The visible blended drawables, farthest first (their bounding spheres' centres from
    /// the camera): the order `scene.transparent` draws them in.
    pub fn visible_blended(&self) -> Vec<usize> {
        let eye = self.view.position;
        let mut v: Vec<(f32, usize)> = self
            .draws
            .iter()
            .enumerate()
            .filter(|(_, s)| {
                s.blended && s.main() && self.view.frustum.intersects_sphere(s.center, s.radius)
            })
            .map(|(i, s)| (s.center.distance_squared(eye), i))
            .collect();
        v.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        v.into_iter().map(|(_, i)| i).collect()
    }
    /// Spheres of the visible point lights.
    pub fn light_spheres(&self) -> Vec<(Vec3, f32)> {
        self.lights.iter().map(|l| (l.pos, l.radius)).collect()
    }
}
