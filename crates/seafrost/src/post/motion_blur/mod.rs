//! Camera and object motion blur in HDR, before tonemapping, after the seed's "Camera Motion
//! Blur" and "Object Motion Blur" (Crysis, GDC 2008), with Rosado (GPU Gems 3 ch. 27) for the
//! reprojection and McGuire et al. 2012 / Jimenez 2014 as the modern yardstick.
//!
//! # The shutter
//! The camera's shutter is open for `shutter · dt` seconds, **centred on the frame time** (an
//! offline renderer's convention). Both blurs gather symmetrically, from −½ to +½ of the
//! per-pixel blur vector, and `seafrost render --motion-reference K` averages K sharp
//! sub-frames spread over the same interval ([`reference`](mod@reference)): that average is the ground truth
//! a blur should approach.
//!
//! # Camera blur ([`camera`], pass `post.camera_blur`)
//! 1. **Velocity and mask.** Each pixel's position is rebuilt from depth and reprojected with
//!    the *effective previous camera*: the previous and current transforms slerped/lerped by
//!    the shutter ratio, as the seed says. The reprojection is done on the homogeneous point,
//!    so the sky (depth 0, a point at infinity with our reversed infinite projection) gets the
//!    exact rotational velocity without the seed's sphere around the camera. The velocity is
//!    split into a rotational part (the same reprojection at infinity) and the rest; the
//!    depth mask (0 nearer than `near_mask`, ramping to 1 over `mask_ramp`) scales the
//!    translation, and camera rotation overrides it (`rotation_override`). Pixels nearer than
//!    `near_mask` — first-person objects — and pixels of moving objects (which object blur
//!    handles with their full velocity) get velocity 0 and a zero "pull" mask.
//! 2. **Iterative gather.** Pass k takes `samples` taps over 1/samples^k of the blur vector,
//!    reading pass k−1: 8 → 64 → 512 virtual taps. Each tap is pulled back toward the centre
//!    by the mask at the tap (the seed's `tcFinal += vStep * (s - s * fDepthMask)`), so
//!    first-person and moving objects do not smear into the world. Where a pass's taps are
//!    more than a pixel apart (capped at `samples`; a later pass fills between them) they are
//!    jittered per pixel (interleaved gradient noise) to trade banding for fine noise; with a
//!    tap per pixel they are not, since there is no banding to hide.
//!
//!    **What we changed: the kernel's variance.** A bilinear tap between texels averages
//!    them, a blur of its own (f(1 − f) px² at fraction f). On a short blur, 1–3 px (a slow
//!    camera), that footprint was most of the kernel, up to 2.5× a box's variance, and the
//!    blurred frame came out farther from `--motion-reference` than the sharp one
//!    (docs/QUALITY.md). Each pass now computes its kernel's second moment along the blur
//!    (tap offsets² + footprints) and mixes the centre pixel back in until it is a box's,
//!    L²/12 (`kernel_mix` in camera_blur.wgsl), and takes at least two taps, so a blur under
//!    a pixel is a small symmetric kernel rather than the sharp pixel or one jittered tap.
//! 3. **Skipping and pass count.** The CPU compares the effective previous camera with the
//!    current one and estimates the longest blur in pixels from the rotation angle and the
//!    translation at the nearest blurred depth; under `skip_below_px` the effect records
//!    nothing. Otherwise it takes the fewest passes whose virtual tap count covers the blur at
//!    one tap per pixel.
//!
//! # Object blur ([`object`], passes `post.object_blur.{velocity,mask,dilate,gather}`)
//! 1. **Velocity** (`post.object_blur.velocity`): moving objects only are drawn again, against
//!    the prepass depth, writing screen velocity × shutter, view depth and instance id into an
//!    `Rgba16Float` target. Rigid objects use their previous transforms; skinned ones the
//!    previous frame's skinned positions (previous bones from storage buffers, `render/skin`).
//!    Objects whose transform and bones did not change are not drawn. Under `threshold_px`
//!    the velocity is written as 0 (the id stays, so camera blur leaves the object alone).
//! 2. **Mask** (`post.object_blur.mask`): an 8× smaller target holding the largest velocity
//!    length of each 8×8 block, Gaussian-blurred. Zero means "nothing can reach here":
//!    dilation and gather skip such pixels.
//! 3. **Dilation** (`post.object_blur.dilate`): 4 separable passes (horizontal, vertical,
//!    horizontal, vertical), the second pair with a 9× longer step, spread velocity and id past
//!    object edges onto pixels whose scene depth is *behind* the moving surface. Pixels that
//!    have their own velocity, or a zero mask, are copied.
//! 4. **Gather** (`post.object_blur.gather`): N taps along the clamped velocity. On an
//!    object's own pixels all taps average (taps on nearer, other objects are replaced by the
//!    centre, so nothing in front leaks in); on dilated pixels only taps that hit the object
//!    (same instance id) count, and their share is the alpha with which the smear is blended
//!    over the scene. A second pass over 1/N of the vector (64 virtual taps) runs only when
//!    the first pass's tap spacing exceeds a pixel somewhere, and only there.
//!
//! # Working together
//! Moving objects carry their *full* screen velocity (object and camera motion), and camera
//! blur leaves their pixels to object blur, so a boat crossing a turning view blurs by its
//! true relative motion (a tracked boat stays sharp) and the two blurs never stack.
//!
//! See `docs/POST.md` for what was changed from the seed and why, and `docs/QUALITY.md` for
//! the measurements against `--motion-reference`.

pub mod camera;
pub mod cpu;
pub mod effect;
pub mod object;
pub mod reference;

use crate::frame::{Slot, Targets, names};
use crate::gpu::Gpu;
use crate::gpu::util;

/// Camera blur shader (velocity + mask, gather).
pub const CAMERA_WGSL: &str = include_str!("camera_blur.wgsl");
/// Object blur shaders (velocity pass, mask, dilation, gather, composite).
pub const OBJECT_WGSL: &str = include_str!("object_blur.wgsl");
/// Accumulation of `--motion-reference` sub-frames.
pub const REFERENCE_WGSL: &str = include_str!("reference.wgsl");

crate::settings_struct! {
    /// Camera motion blur settings (`[render.camera_blur]`). The shutter lives here because it
    /// is the camera's: object blur and `--motion-reference` use the same value.
    #[derive(Clone, Debug, PartialEq)]
    pub struct CameraBlurSettings in "camera_blur" {
        /// Camera motion blur on/off (object blur is separate).
        pub enabled: bool = true => "enabled";
        /// Shutter ratio: exposure time / frame delta, in [0, 1]. 0.5 is a "180°" film shutter;
        /// 0 turns both blurs into no-ops. Used by object blur and `--motion-reference` too.
        pub shutter: f32 = 0.5 => "shutter (× frame time; both blurs)", range(0.0, 1.0);
        /// First-person mask: pixels nearer than this view depth (metres) get no camera blur,
        /// [0, 10]. The seed used 1 m (`saturate(fDepth - 1.0)`). Artifact: real geometry nearer
        /// than this stays sharp too.
        pub near_mask: f32 = 1.0 => "first-person mask (m)", range(0.0, 10.0);
        /// Depth (metres) over which the mask ramps from 0 to 1 beyond `near_mask`, [0, 100].
        pub mask_ramp: f32 = 1.0 => "mask ramp (m)", range(0.0, 100.0);
        /// How far camera rotation overrides the depth ramp, [0, 1]: 1 = rotation blurs at full
        /// strength from `near_mask` on (rotation blur does not depend on depth).
        pub rotation_override: f32 = 1.0 => "rotation overrides mask", range(0.0, 1.0);
        /// Taps per pass, 2..=16 (the seed: 8).
        pub samples: u32 = 8 => "taps per pass", range(2, 16);
        /// Most passes, 1..=3: 8 → 64 → 512 virtual taps with 8 samples.
        pub max_passes: u32 = 3 => "most passes", range(1, 3);
        /// Iterative passes (the seed) or, when false, one pass with the same number of virtual
        /// taps (samples^passes, at most 4096) — the comparison baseline of `docs/QUALITY.md`.
        pub iterative: bool = true => "iterative (off: one pass, same virtual taps)";
        /// Longest blur, as a fraction of the image height, [0.001, 0.5]. Camera motion is smooth,
        /// so this only bounds the cost; 512 virtual taps cover 0.25 of 720 p at a tap per 0.35 px.
        pub max_length: f32 = 0.25 => "longest blur (× height)", range(0.001, 0.5);
        /// Skip the effect when the estimated longest blur is under this many pixels, [0, 16].
        pub skip_below_px: f32 = 0.5 => "skip below (px)", range(0.0, 16.0);
        /// Per-pixel jitter of the taps, [0, 1], where they are more than a pixel apart (0 =
        /// taps at fixed offsets: banding). With a tap per pixel the taps are never jittered.
        pub jitter: f32 = 1.0 => "jitter", range(0.0, 1.0);
        /// Blur the water by its own motion too (the waves' displacement between frames and
        /// the drift of their slope pattern), not only by the camera's, wherever camera blur
        /// runs. The water alone does not start it: with a still camera the water's blur
        /// moved frames away from the reference (docs/QUALITY.md).
        pub water: bool = true => "the water's own motion";
    }
}

/// The viewer's section (`seafrost view`), drawn from the schema.
impl crate::schema::Panel for CameraBlurSettings {
    const TITLE: &'static str = "Camera motion blur";
    const ROWS: &'static [crate::schema::Row] = &[
        crate::schema::Row::Keys(&["enabled", "shutter"]),
        crate::schema::Row::When {
            key: "enabled",
            on: true,
            rows: &[crate::schema::Row::Keys(&[
                "near_mask",
                "mask_ramp",
                "rotation_override",
                "samples",
                "max_passes",
                "iterative",
                "max_length",
                "skip_below_px",
                "jitter",
                "water",
            ])],
        },
    ];
}

crate::settings_struct! {
    /// Object motion blur settings (`[render.object_blur]`).
    #[derive(Clone, Debug, PartialEq)]
    pub struct ObjectBlurSettings in "object_blur" {
        /// Object motion blur on/off.
        pub enabled: bool = true => "enabled";
        /// Taps per gather pass, 2..=32.
        pub samples: u32 = 8 => "taps per pass", range(2, 32);
        /// Most gather passes, 1..=2 (the second refines where the first's taps are over a pixel
        /// apart).
        pub max_passes: u32 = 2 => "most passes", range(1, 2);
        /// Iterative passes, or one pass with samples^passes taps (comparison baseline).
        pub iterative: bool = true => "iterative (off: one pass, same virtual taps)";
        /// Velocities under this many pixels are written as 0 by the velocity pass, [0, 8].
        pub threshold_px: f32 = 0.5 => "velocity threshold (px)", range(0.0, 8.0);
        /// Velocity clamp, as a fraction of the image height, [0.001, 0.5] (the seed's
        /// `vMaxRange`: jerky animation would otherwise smear across the screen).
        pub max_length: f32 = 0.1 => "velocity clamp (× height)", range(0.001, 0.5);
        /// Per-pixel jitter of the taps, [0, 1].
        pub jitter: f32 = 1.0 => "jitter", range(0.0, 1.0);
    }
}

/// The viewer's section (`seafrost view`), drawn from the schema.
impl crate::schema::Panel for ObjectBlurSettings {
    const TITLE: &'static str = "Object motion blur";
    const ROWS: &'static [crate::schema::Row] = &[
        crate::schema::Row::Keys(&["enabled"]),
        crate::schema::Row::When {
            key: "enabled",
            on: true,
            rows: &[crate::schema::Row::Keys(&[
                "samples",
                "max_passes",
                "iterative",
                "threshold_px",
                "max_length",
                "jitter",
            ])],
        },
    ];
}

impl CameraBlurSettings {
    /// Check every range; the message names the setting.
    pub fn validate(&self) -> Result<(), String> {
        crate::schema::check(self)
    }
}

impl ObjectBlurSettings {
    /// Check every range; the message names the setting.
    pub fn validate(&self) -> Result<(), String> {
        crate::schema::check(self)
    }
}

/// `[render.camera_blur]` of a scene file, see [`CameraBlurSettings`].
pub type CameraBlurDesc = crate::schema::Overrides<CameraBlurSettings>;
/// `[render.object_blur]` of a scene file, see [`ObjectBlurSettings`].
pub type ObjectBlurDesc = crate::schema::Overrides<ObjectBlurSettings>;

/// Largest number of taps one gather pass takes (single-pass baselines included).
pub const MAX_TAPS: u32 = 4096;

/// Object blur's two full-resolution layer targets (the premultiplied smear of the first
/// gather, and of the refining one), HDR format. They hold a layer, not a copy of the scene:
/// the scene colour is the schedule's HDR pair ([`crate::frame::Targets::pair`]).
pub struct Layers {
    pub views: [wgpu::TextureView; 2],
}

impl Layers {
    pub fn new(gpu: &Gpu, size: (u32, u32)) -> Layers {
        let mk = |label| {
            util::render_target(
                gpu,
                label,
                size,
                crate::gpu::formats::HDR_FORMAT,
                wgpu::TextureUsages::empty(),
            )
            .create_view(&wgpu::TextureViewDescriptor::default())
        };
        Layers {
            views: [mk("post.object_blur.layer0"), mk("post.object_blur.layer1")],
        }
    }
}

/// A uniform buffer per pass, so that several passes of one frame can have their own values
/// (`queue.write_buffer` calls all land before the submission runs).
pub(crate) struct UniformPool {
    buffers: Vec<wgpu::Buffer>,
}

impl UniformPool {
    pub(crate) fn new(gpu: &Gpu, label: &str, count: usize, size: usize) -> Self {
        UniformPool {
            buffers: (0..count)
                .map(|_| util::uniform_buffer(gpu, label, size))
                .collect(),
        }
    }
    /// The same with read-only storage buffers ([`util::storage_buffer`]).
    pub(crate) fn storage(gpu: &Gpu, label: &str, count: usize, size: usize) -> Self {
        UniformPool {
            buffers: (0..count)
                .map(|_| util::storage_buffer(gpu, label, size))
                .collect(),
        }
    }
    pub(crate) fn write<T: bytemuck::Pod>(&self, gpu: &Gpu, i: usize, v: &T) -> &wgpu::Buffer {
        gpu.queue
            .write_buffer(&self.buffers[i], 0, bytemuck::bytes_of(v));
        &self.buffers[i]
    }
}

/// Interleaved gradient noise (Jimenez 2014), the per-pixel jitter of the gathers. CPU twin of
/// `ign()` in the WGSL.
pub fn ign(x: f32, y: f32) -> f32 {
    let f = (x * 0.067_110_56 + y * 0.005_837_15).fract();
    (52.982_918 * f).fract()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_ranges_reject() {
        CameraBlurSettings::default().validate().unwrap();
        ObjectBlurSettings::default().validate().unwrap();
        let bad = CameraBlurSettings {
            shutter: 1.5,
            ..Default::default()
        };
        assert!(bad.validate().unwrap_err().contains("camera_blur.shutter"));
        let bad = CameraBlurSettings {
            samples: 1,
            ..Default::default()
        };
        assert!(bad.validate().unwrap_err().contains("camera_blur.samples"));
        let bad = CameraBlurSettings {
            jitter: f32::NAN,
            ..Default::default()
        };
        assert!(bad.validate().is_err());
        let bad = ObjectBlurSettings {
            max_passes: 3,
            ..Default::default()
        };
        assert!(
            bad.validate()
                .unwrap_err()
                .contains("object_blur.max_passes")
        );
    }

    /// Every field is in the scene-file table: a value that differs from the default in every
    /// field survives `from_settings` → `apply`. (A new field must be added to this literal,
    /// and then fails here until it is also in the table.)
    #[test]
    fn scene_file_tables_carry_every_field() {
        let c = CameraBlurSettings {
            enabled: false,
            shutter: 0.3,
            near_mask: 2.0,
            mask_ramp: 3.0,
            rotation_override: 0.5,
            samples: 5,
            max_passes: 2,
            iterative: false,
            max_length: 0.2,
            skip_below_px: 1.0,
            jitter: 0.5,
            water: false,
        };
        let mut back = CameraBlurSettings::default();
        CameraBlurDesc::from_settings(&c).apply(&mut back);
        assert_eq!(back, c);
        let o = ObjectBlurSettings {
            enabled: false,
            samples: 5,
            max_passes: 1,
            iterative: false,
            threshold_px: 1.0,
            max_length: 0.2,
            jitter: 0.5,
        };
        let mut back = ObjectBlurSettings::default();
        ObjectBlurDesc::from_settings(&o).apply(&mut back);
        assert_eq!(back, o);
    }

    #[test]
    fn ign_is_in_unit_range() {
        for y in 0..64 {
            for x in 0..64 {
                let v = ign(x as f32, y as f32);
                assert!((0.0..1.0).contains(&v));
            }
        }
    }
}

/// Both blurs and object blur's layer targets. The effect records the object velocity pass
/// ([`effect`]), then [`MotionBlur::record`] runs the rest of the chain on the schedule's HDR
/// pair and leaves the result as its current texture.
pub struct MotionBlur {
    pub camera: camera::CameraBlur,
    pub object: object::ObjectBlur,
    layers: Layers,
}

impl MotionBlur {
    pub fn new(
        gpu: &Gpu,
        size: (u32, u32),
        frame_layout: &wgpu::BindGroupLayout,
        object_layout: &wgpu::BindGroupLayout,
    ) -> MotionBlur {
        MotionBlur {
            camera: camera::CameraBlur::new(gpu, size),
            object: object::ObjectBlur::new(gpu, size, frame_layout, object_layout),
            layers: Layers::new(gpu, size),
        }
    }

    pub fn resize(&mut self, gpu: &Gpu, size: (u32, u32)) {
        self.camera.resize(gpu, size);
        self.object.resize(gpu, size);
        self.layers = Layers::new(gpu, size);
    }

    /// Camera blur (when `cam` is Some), then the object blur mask, dilation and gather (when
    /// `obj` is Some; the velocity pass must have been recorded this frame). Each stage opens
    /// its GPU timing scope and records its passes in `stats`.
    ///
    /// The scene colour is `tg`'s HDR pair: every camera-blur pass reads its current texture
    /// and writes the other, and so does object blur's last gather after camera blur. Object
    /// blur alone works in place: it gathers into its layer targets and composites the layer
    /// over the current texture (one extra full-screen pass, but the pair's second texture is
    /// never needed).
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &self,
        gpu: &Gpu,
        profiler: &wgpu_profiler::GpuProfiler,
        encoder: &mut wgpu::CommandEncoder,
        stats: &mut crate::frame::FrameStats,
        cs: &CameraBlurSettings,
        os: &ObjectBlurSettings,
        cam: Option<&camera::CameraPlan>,
        obj: Option<&object::ObjectPlan>,
        tg: &mut Targets,
        near: f32,
        water_motion: Option<&wgpu::TextureView>,
    ) {
        let mut in_place = true;
        if let Some(cp) = cam {
            tg.ensure_pair(gpu, Slot::Hdr);
            let scope = profiler.scope(names::CAMERA_BLUR, encoder);
            let enc: &mut wgpu::CommandEncoder = scope.recorder;
            self.camera.record_velocity(
                gpu,
                enc,
                cs,
                cp,
                near,
                &tg.depth_view,
                obj.map(|_| self.object.velocity_view()),
                water_motion,
            );
            for k in 0..cp.passes {
                let (src, dst) = tg.pair_views(Slot::Hdr).expect("the HDR pair");
                self.camera
                    .record_gather(gpu, enc, cs, cp, near, k, src, dst);
                tg.swap(Slot::Hdr);
            }
            in_place = cp.passes == 0;
            stats.ran(names::CAMERA_BLUR);
            stats.pass(names::CAMERA_BLUR).draw_calls += 1 + cp.passes;
            stats.counter("camera_blur.passes", cp.passes as f64);
            stats.counter("camera_blur.virtual_taps", cp.virtual_taps as f64);
            stats.counter("camera_blur.estimate_px", cp.estimate_px as f64);
        }
        let Some(op) = obj else { return };
        let inputs = object::ObjectInputs {
            depth: &tg.depth_view,
            id: &tg.id_view,
            near,
        };
        {
            let scope = profiler.scope(names::OBJECT_BLUR_MASK, encoder);
            let n = self.object.record_mask(gpu, scope.recorder, os, op, near);
            stats.ran(names::OBJECT_BLUR_MASK);
            stats.pass(names::OBJECT_BLUR_MASK).draw_calls += n;
        }
        {
            let scope = profiler.scope(names::OBJECT_BLUR_DILATE, encoder);
            let n = self
                .object
                .record_dilate(gpu, scope.recorder, os, op, &inputs);
            stats.ran(names::OBJECT_BLUR_DILATE);
            stats.pass(names::OBJECT_BLUR_DILATE).draw_calls += n;
        }
        let scope = profiler.scope(names::OBJECT_BLUR_GATHER, encoder);
        let enc: &mut wgpu::CommandEncoder = scope.recorder;
        let [layer0, layer1] = &self.layers.views;
        let draws = if in_place {
            // The scene stays where it is: the layer(s), then the layer over the scene.
            let scene = tg.hdr_current();
            self.object
                .record_gather(gpu, enc, os, op, &inputs, 0, scene, None, false, layer0);
            let last = if op.passes == 1 {
                layer0
            } else {
                self.object.record_gather(
                    gpu,
                    enc,
                    os,
                    op,
                    &inputs,
                    1,
                    scene,
                    Some(layer0),
                    false,
                    layer1,
                );
                layer1
            };
            self.object.record_composite(gpu, enc, last, scene);
            op.passes + 1
        } else {
            // The last gather writes the composite into the pair's other texture.
            let (scene, out) = tg.pair_views(Slot::Hdr).expect("the HDR pair");
            if op.passes == 1 {
                self.object
                    .record_gather(gpu, enc, os, op, &inputs, 0, scene, None, true, out);
            } else {
                self.object
                    .record_gather(gpu, enc, os, op, &inputs, 0, scene, None, false, layer0);
                self.object.record_gather(
                    gpu,
                    enc,
                    os,
                    op,
                    &inputs,
                    1,
                    scene,
                    Some(layer0),
                    true,
                    out,
                );
            }
            op.passes
        };
        if !in_place {
            tg.swap(Slot::Hdr);
        }
        stats.ran(names::OBJECT_BLUR_GATHER);
        stats.pass(names::OBJECT_BLUR_GATHER).draw_calls += draws;
        stats.counter("object_blur.passes", op.passes as f64);
        stats.counter("object_blur.virtual_taps", op.virtual_taps as f64);
    }
}
