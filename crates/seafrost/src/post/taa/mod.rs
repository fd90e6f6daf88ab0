//! Temporal anti-aliasing (`post.taa`, `[render] antialiasing = "taa"`), after Karis,
//! "High Quality Temporal Supersampling" (SIGGRAPH 2014) and Pedersen, "Temporal Reprojection
//! Anti-Aliasing in INSIDE" (GDC 2016).
//!
//! **Jitter.** When TAA is on, the prepare step moves the main view's projection by a
//! sub-pixel offset each frame ([`jitter_px`]: the Halton (2, 3) sequence of `samples` points,
//! centred so that its mean over a cycle is the pixel centre). The offset is a translation in
//! clip space applied to both the current and the previous view-projection, so the prepass
//! velocity `(now − before)` holds no jitter: a still camera has zero velocity.
//!
//! **Resolve** (`taa.wgsl`, `fs_resolve`), per pixel:
//! 1. the 3×3 neighbourhood of the current frame, in Karis' reversible tonemap of the exposed
//!    colour (x / (1 + luma x), so a sun glint weighs like white and cannot smear), in YCoCg;
//! 2. velocity dilation: the velocity of the nearest surface of the 3×3 (the largest
//!    reversed-z depth). On objects (id ≠ 0) it is the prepass velocity (camera, objects,
//!    skinned meshes), also under the water (what shows there is mostly the object,
//!    refracted: measured nearer the reference than the water's own motion there); on the sky
//!    the camera's reprojection of the depth; on the water over no object that reprojection
//!    of its depth plus the waves' own screen motion (`water.surface`'s second target,
//!    `Water::motion_view`);
//! 3. the history, Catmull-Rom (4×4 texels) at `uv − velocity`, clipped (Playdead's clip toward the centre, not
//!    a clamp) to the variance box mean ± `clip_gamma`·σ intersected with the min/max box;
//! 4. history rejection: off screen, on a reset (first frame, a resize, a camera cut, TAA just
//!    switched on), and on disocclusion — the velocity stored with the history where it is
//!    read differs from this pixel's by more than `reject_px` + ¼ of its speed (a background
//!    pixel uncovered behind a moving object finds the object's velocity there) — the current
//!    frame's weight goes to 1; and the reactive mask: where the particles cover the pixel
//!    (`particles::coverage`, they have no velocity) the weight goes toward 1 with their
//!    coverage × `reactive`, and where the water is seen by `water_reactive` (its shading
//!    changes faster than its surface moves: each wavelength has its own phase speed);
//! 5. blend: the current frame weighs `blend` (0.08 by default: an exponential history of ~12 frames),
//!    more in motion: at least `blend + motion_response · speed` (pixels a frame), up to 0.6.
//!
//! The history (linear HDR, `Rgba16Float`) and the velocity it was resolved with (`Rg16Float`)
//! are two ping-pong pairs owned by the effect, re-made on resize. A second full-screen pass
//! (`fs_sharpen`) writes the frame's HDR colour: the resolved image with an unsharp mask
//! (`sharpen`, over the 4 neighbours, in the weighted space, clamped to their range so no halo
//! appears). The sharpened image is not fed back into the history.
//!
//! **Where it runs: on the linear HDR colour, after the water and before motion blur, sun
//! shafts, bloom, exposure and tonemapping** (Unreal's place). Reasons: motion blur and bloom
//! then spread a stable, anti-aliased image (bloom of a crawling glint crawls; motion blur of
//! a jittered image would blur the jitter), the exposure histogram sees the stable image, and
//! the grade's grain (a new value per pixel each frame) stays grain instead of being averaged
//! away, which happens to anything temporal after the grade. The cost of HDR — a glint of
//! luminance 50 dominating any linear average and ghosting — is what Karis' weighting removes;
//! it uses the last adapted exposure (`post.exposure`'s state, one frame old; the fixed
//! exposure when eye adaptation is off), so the weighting is done on what the display sees.
//!
//! [`cpu`] is the CPU twin of the resolve and the sharpening of one pixel; a test compares it
//! with the GPU on a synthetic input.

pub mod cpu;

use crate::frame::{FrameContext, Recorder, Slot, names};
use crate::gpu::Gpu;
use crate::gpu::formats::{HDR_FORMAT, VELOCITY_FORMAT};
use crate::gpu::util;
use crate::post::exposure::{ExposureSettings, ev100_to_exposure};
use crate::post::fxaa::{Antialiasing, AntialiasingSettings};
use crate::scene::CameraPose;
use glam::{Mat4, Vec2};

pub const WGSL: &str = include_str!("taa.wgsl");

crate::settings_struct! {
    /// Temporal anti-aliasing's parameters (`[render.taa]`; the mode is
    /// `[render] antialiasing = "taa"`).
    #[derive(Clone, Debug, PartialEq)]
    pub struct TaaSettings in "taa" {
        /// The current frame's weight in the blend, [0.02, 1] (0.1: ~10 frames of history;
        /// 1: no history).
        pub blend: f32 = 0.08 => "current frame weight", range(0.02, 1.0);
        /// Unsharp mask of the resolved image, [0, 1] (0: none).
        pub sharpen: f32 = 0.25 => "sharpening", range(0.0, 1.0);
        /// Points of the Halton (2, 3) jitter cycle, [2, 16] (8 or 16 are usual).
        pub samples: u32 = 8 => "jitter samples", range(2, 16);
        /// Width of the variance box the history is clipped to, in σ, [0.5, 4].
        pub clip_gamma: f32 = 1.25 => "variance clip (σ)", range(0.5, 4.0);
        /// Falloff k of the reconstruction filter of the current frame, exp(−k d²) over the
        /// 3×3 samples at their jittered positions, [1, 8] (2.29 is Karis' fit of a
        /// Blackman-Harris; 4, the default, is sharper and nearer the supersampled image:
        /// docs/QUALITY.md; larger: sharper, less anti-aliased).
        pub filter_k: f32 = 4.0 => "reconstruction falloff", range(1.0, 8.0);
        /// Disocclusion threshold: the velocity difference (pixels), plus ¼ of the pixel's
        /// speed, above which the history is dropped, [0.1, 16].
        pub reject_px: f32 = 1.0 => "disocclusion threshold (px)", range(0.1, 16.0);
        /// Reactive mask, [0, 1]: how far the particles' coverage of a pixel
        /// (`particles.draw`'s second target) raises the current frame's weight toward 1.
        /// Particles have no velocity, so their history would be smeared (Unreal's
        /// responsive AA, FSR 2's reactive mask); 0: off.
        pub reactive: f32 = 1.0 => "reactive mask (particles)", range(0.0, 1.0);
        /// The water's reactive weight, [0, 1]: how far the current frame's weight is raised
        /// toward 1 where the water is seen (`water.surface`'s coverage). Its shading changes
        /// faster than its surface moves (every wavelength at its own phase speed), so a long
        /// history there lags and is clipped; 0.5 (a weight of 0.54 at the default blend) was
        /// nearest the supersampled image on the island's shots (docs/QUALITY.md, "TAA").
        /// It scales with `[render.water] time_scale` up to 1 (none with the water held).
        pub water_reactive: f32 = 0.5 => "reactive (water)", range(0.0, 1.0);
        /// The current frame's weight added per pixel of screen motion a frame, [0, 1], up to
        /// a weight of 0.6 ([`cpu::MOTION_WEIGHT_MAX`]): a moving image's history is
        /// resampled every frame and softens (engines raise the weight with the speed too).
        /// 0.2 was nearest the supersampled image on the island's flight, with no more
        /// flicker against it than 0.05 (docs/QUALITY.md, "The weight in motion").
        pub motion_response: f32 = 0.2 => "weight per px of motion", range(0.0, 1.0);
    }
}

/// The viewer's section (`seafrost view`), drawn from the schema.
impl crate::schema::Panel for TaaSettings {
    const TITLE: &'static str = "TAA";
    const ROWS: &'static [crate::schema::Row] = &[crate::schema::Row::Keys(&[
        "blend",
        "sharpen",
        "samples",
        "clip_gamma",
        "filter_k",
        "reject_px",
        "reactive",
        "water_reactive",
        "motion_response",
    ])];
}

/// `[render.taa]` of a scene file, see [`TaaSettings`].
pub type TaaDesc = crate::schema::Overrides<TaaSettings>;

/// The radical inverse of `i` in base `b` (the Halton sequence).
pub fn halton(mut i: u32, b: u32) -> f32 {
    let (mut f, mut r) = (1.0f64, 0.0f64);
    while i > 0 {
        f /= b as f64;
        r += f * (i % b) as f64;
        i /= b;
    }
    r as f32
}

/// The jitter of frame `frame`, in pixels (x right, y down): point `frame % samples + 1` of
/// the Halton (2, 3) sequence minus the cycle's mean, so that the offsets of a cycle average
/// to the pixel centre. Each component is within (−0.5, 0.5).
pub fn jitter_px(frame: u64, samples: u32) -> Vec2 {
    let n = samples.max(1);
    let point = |k: u32| Vec2::new(halton(k, 2), halton(k, 3));
    let mean = (1..=n).map(point).sum::<Vec2>() / n as f32;
    point((frame % n as u64) as u32 + 1) - mean
}

/// [`jitter_px`] as a clip-space translation for an image of `size` (what the prepare step
/// puts in front of the projection).
pub fn jitter_clip(frame: u64, samples: u32, (w, h): (u32, u32)) -> Mat4 {
    let j = jitter_px(frame, samples);
    Mat4::from_translation(glam::Vec3::new(
        2.0 * j.x / w.max(1) as f32,
        -2.0 * j.y / h.max(1) as f32,
        0.0,
    ))
}

/// The water's reactive weight at the water's pace (`[render.water] time_scale`): it is for
/// the change of the water's shading from frame to frame, which goes with the pace of its
/// waves, so it scales with the pace up to 1, and is 0 with the water held.
pub fn water_weight(s: &TaaSettings, water_pace: f32) -> f32 {
    s.water_reactive * water_pace.clamp(0.0, 1.0)
}

/// The uniform block of `taa.wgsl`. Keep in sync with taa.wgsl (`struct Taa`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct TaaUniform {
    /// Image size (pixels), blend, sharpen.
    pub params: [f32; 4],
    /// Reset (1), disocclusion threshold (px), fixed exposure, auto exposure (1).
    pub params2: [f32; 4],
    /// Variance clip width (σ), this frame's jitter (pixels, x right, y down), the
    /// reconstruction's falloff.
    pub params3: [f32; 4],
    /// Clip space now to clip space one frame before (the camera's motion).
    pub reproject: [[f32; 4]; 4],
    /// The reactive mask's strength (particles), the water's, the weight per pixel of motion,
    /// then unused.
    pub params4: [f32; 4],
}

impl TaaUniform {
    /// The uniform of a frame; set `params3[1..3]` to its jitter (zero here). The water's
    /// weight is the one at the normal pace ([`water_weight`] at 1; `record` scales it).
    pub fn new(size: (u32, u32), s: &TaaSettings, reset: bool, exposure: (f32, bool)) -> Self {
        TaaUniform {
            params: [size.0 as f32, size.1 as f32, s.blend, s.sharpen],
            params2: [
                if reset { 1.0 } else { 0.0 },
                s.reject_px,
                exposure.0,
                if exposure.1 { 1.0 } else { 0.0 },
            ],
            params3: [s.clip_gamma, 0.0, 0.0, s.filter_k],
            reproject: Mat4::IDENTITY.to_cols_array_2d(),
            params4: [s.reactive, s.water_reactive, s.motion_response, 0.0],
        }
    }
}

/// What one TAA resolve reads and writes (the renderer's targets, or a test's textures).
pub struct TaaViews<'a> {
    /// This frame's HDR colour (jittered).
    pub current: &'a wgpu::TextureView,
    /// The previous resolve (linear HDR).
    pub history: &'a wgpu::TextureView,
    pub depth: &'a wgpu::TextureView,
    pub velocity: &'a wgpu::TextureView,
    pub id: &'a wgpu::TextureView,
    /// The velocity the previous resolve used.
    pub prev_velocity: &'a wgpu::TextureView,
    /// `post.exposure`'s state (`[multiplier, ...]`).
    pub exposure: &'a wgpu::Buffer,
    /// The water's own motion and coverage (`Water::motion_view`), when the frame has water.
    pub water_motion: Option<&'a wgpu::TextureView>,
    /// The particles' coverage (`Particles::coverage_view`), when particles were drawn.
    pub coverage: Option<&'a wgpu::TextureView>,
    /// This resolve (linear HDR), the next frame's history.
    pub history_out: &'a wgpu::TextureView,
    pub velocity_out: &'a wgpu::TextureView,
    /// The sharpened image (the frame's HDR colour from here on).
    pub output: &'a wgpu::TextureView,
}

struct Tex {
    _texture: wgpu::Texture,
    view: wgpu::TextureView,
}

fn tex(gpu: &Gpu, label: &str, size: (u32, u32), format: wgpu::TextureFormat) -> Tex {
    let t = util::render_target(gpu, label, size, format, wgpu::TextureUsages::COPY_SRC);
    let view = t.create_view(&wgpu::TextureViewDescriptor::default());
    Tex { _texture: t, view }
}

/// The TAA effect: its pipelines and its history (two ping-pong pairs).
pub struct Taa {
    resolve: wgpu::RenderPipeline,
    sharpen: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
    history: [Tex; 2],
    velocity: [Tex; 2],
    /// Which texture of each pair holds the last resolve.
    last: usize,
    size: (u32, u32),
    /// The history holds a resolve of the frame before (false after a resize, or while TAA is
    /// off).
    valid: bool,
    /// The camera and the frame of the last resolve (a camera cut is a frame whose previous
    /// camera is not it).
    last_camera: Option<(CameraPose, u64)>,
    /// Stand-in for the water's motion and the particles' coverage when the frame has none
    /// (zero).
    no_water: wgpu::TextureView,
}

/// The previous camera of a frame is not the camera of the last resolve: a cut (or a jump of
/// the viewer's camera).
pub fn is_cut(last: &CameraPose, prev: &CameraPose) -> bool {
    let d = |p: &CameraPose| (p.target - p.position).normalize_or_zero();
    let scale = 1.0 + last.position.length();
    (last.position - prev.position).length() > 1e-4 * scale
        || d(last).dot(d(prev)) < 1.0 - 1e-6
        || (last.roll - prev.roll).abs() > 1e-5
}

impl Taa {
    pub fn new(gpu: &Gpu, size: (u32, u32)) -> Taa {
        let fs = wgpu::ShaderStages::FRAGMENT;
        let d2 = wgpu::TextureViewDimension::D2;
        let layout = gpu
            .device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("post.taa"),
                entries: &[
                    util::layout::uniform(0, fs, false),
                    util::layout::texture(1, fs, d2, false),
                    util::layout::texture(2, fs, d2, false),
                    // Depth32Float as unfilterable float (GL has no textureLoad on depth)
                    util::layout::texture(3, fs, d2, false),
                    util::layout::texture(4, fs, d2, false),
                    util::layout::utexture(5, fs),
                    util::layout::texture(6, fs, d2, false),
                    util::layout::storage(7, fs, true),
                    util::layout::texture(8, fs, d2, false),
                    util::layout::texture(9, fs, d2, false),
                ],
            });
        let pl = gpu
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("post.taa"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
        let module = gpu.shader("post.taa", WGSL);
        let target = |format| {
            Some(wgpu::ColorTargetState {
                format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })
        };
        let resolve = gpu
            .device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("post.taa.resolve"),
                layout: Some(&pl),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_fullscreen"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_resolve"),
                    compilation_options: Default::default(),
                    targets: &[target(HDR_FORMAT), target(VELOCITY_FORMAT)],
                }),
                multiview_mask: None,
                cache: None,
            });
        let sharpen = util::fullscreen_pipeline(
            gpu,
            "post.taa.sharpen",
            &pl,
            &module,
            "fs_sharpen",
            HDR_FORMAT,
            None,
        );
        let uniform = util::uniform_buffer(gpu, "post.taa", std::mem::size_of::<TaaUniform>());
        let (history, velocity) = Self::textures(gpu, size);
        Taa {
            resolve,
            sharpen,
            layout,
            uniform,
            history,
            velocity,
            last: 0,
            size,
            valid: false,
            last_camera: None,
            no_water: util::solid_texture(
                gpu,
                "post.taa.no_water",
                [0; 4],
                wgpu::TextureFormat::Rgba8Unorm,
            ),
        }
    }

    fn textures(gpu: &Gpu, size: (u32, u32)) -> ([Tex; 2], [Tex; 2]) {
        let h = |l| tex(gpu, l, size, HDR_FORMAT);
        let v = |l| tex(gpu, l, size, VELOCITY_FORMAT);
        (
            [h("taa.history.0"), h("taa.history.1")],
            [v("taa.velocity.0"), v("taa.velocity.1")],
        )
    }

    /// New history targets at `size`; the next frame starts without history.
    pub fn resize(&mut self, gpu: &Gpu, size: (u32, u32)) {
        if size != self.size {
            (self.history, self.velocity) = Self::textures(gpu, size);
            self.size = size;
        }
        self.valid = false;
    }

    /// Forget the history (the next frame is a reset).
    pub fn reset(&mut self) {
        self.valid = false;
    }

    fn group(&self, gpu: &Gpu, v: &TaaViews, history: &wgpu::TextureView) -> wgpu::BindGroup {
        let tv = wgpu::BindingResource::TextureView;
        let entries = [
            self.uniform.as_entire_binding(),
            tv(v.current),
            tv(history),
            tv(v.depth),
            tv(v.velocity),
            tv(v.id),
            tv(v.prev_velocity),
            v.exposure.as_entire_binding(),
            tv(v.water_motion.unwrap_or(&self.no_water)),
            tv(v.coverage.unwrap_or(&self.no_water)),
        ];
        let entries: Vec<wgpu::BindGroupEntry> = entries
            .into_iter()
            .enumerate()
            .map(|(i, resource)| wgpu::BindGroupEntry {
                binding: i as u32,
                resource,
            })
            .collect();
        gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post.taa"),
            layout: &self.layout,
            entries: &entries,
        })
    }

    /// Record the resolve and the sharpening on explicit views. Writes the uniform with
    /// `queue.write_buffer`: record at most once per submission.
    pub fn record_views(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        v: &TaaViews,
        u: &TaaUniform,
    ) {
        gpu.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(u));
        let resolve_group = self.group(gpu, v, v.history);
        let sharpen_group = self.group(gpu, v, v.history_out);
        let attach = |view| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("post.taa.resolve"),
                color_attachments: &[attach(v.history_out), attach(v.velocity_out)],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.resolve);
            pass.set_bind_group(0, &resolve_group, &[]);
            pass.draw(0..3, 0..1);
        }
        util::fullscreen_pass(
            encoder,
            "post.taa.sharpen",
            v.output,
            &self.sharpen,
            &sharpen_group,
        );
    }

    /// `post.taa` (skipped unless the mode is TAA, and in `--motion-reference` sub-frames):
    /// resolve into the effect's history, sharpen into the HDR pair's other texture.
    /// `water_pace` is the water's `time_scale` (its reactive weight scales with it, up to 1).
    pub fn record(
        &mut self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        (aa, s, exposure): (&AntialiasingSettings, &TaaSettings, &ExposureSettings),
        exposure_state: &wgpu::Buffer,
        (water_motion, coverage): (Option<&wgpu::TextureView>, Option<&wgpu::TextureView>),
        water_pace: f32,
    ) -> bool {
        if aa.mode != Antialiasing::Taa || ctx.reference_subframe {
            self.valid = false;
            return false;
        }
        let frame = ctx.frames_rendered;
        let continues = self
            .last_camera
            .is_some_and(|(cam, f)| f + 1 == frame && !is_cut(&cam, &ctx.input.prev_camera));
        let reset = !self.valid || frame == 0 || !continues || ctx.size != self.size;
        let fixed = ev100_to_exposure(exposure.fixed_ev) * 2f32.powf(exposure.compensation);
        let mut u = TaaUniform::new(ctx.size, s, reset, (fixed, exposure.auto));
        u.params4[1] = water_weight(s, water_pace);
        let v = &ctx.view;
        u.reproject = (v.prev_view_proj * v.view_proj.inverse()).to_cols_array_2d();
        let j = jitter_px(frame, s.samples);
        (u.params3[1], u.params3[2]) = (j.x, j.y);
        let (old, new) = (self.last, 1 - self.last);
        rec.targets.ensure_pair(ctx.gpu, Slot::Hdr);
        rec.scope(names::TAA, |enc, stats, tg| {
            let (current, output) = tg.pair_views(Slot::Hdr).expect("the HDR pair");
            let views = TaaViews {
                current,
                history: &self.history[old].view,
                depth: &tg.depth_view,
                velocity: &tg.velocity_view,
                id: &tg.id_view,
                prev_velocity: &self.velocity[old].view,
                exposure: exposure_state,
                water_motion,
                coverage,
                history_out: &self.history[new].view,
                velocity_out: &self.velocity[new].view,
                output,
            };
            self.record_views(ctx.gpu, enc, &views, &u);
            stats.draw(names::TAA, 2);
            stats.counter("taa_reset", if reset { 1.0 } else { 0.0 });
        });
        rec.targets.swap(Slot::Hdr);
        self.last = new;
        self.valid = true;
        self.last_camera = Some((ctx.input.camera, frame));
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_matches_wgsl() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("post.taa", WGSL).unwrap();
        let rust = rust_layout!(TaaUniform {
            params,
            params2,
            params3,
            reproject,
            params4
        });
        if let Err(e) = check_layout(&m, "Taa", rust) {
            panic!("{e}");
        }
    }

    /// The water's reactive weight: the setting at the normal pace and faster, half of it at
    /// half the pace, none with the water held.
    #[test]
    fn water_weight_follows_the_waters_pace() {
        let s = TaaSettings::default();
        assert_eq!(water_weight(&s, 1.0), s.water_reactive);
        assert_eq!(water_weight(&s, 4.0), s.water_reactive);
        assert_eq!(water_weight(&s, 0.5), 0.5 * s.water_reactive);
        assert_eq!(water_weight(&s, 0.0), 0.0);
        assert!(s.water_reactive > 0.0);
    }

    /// The jitter is sub-pixel, its mean over a cycle is the pixel centre, and its points are
    /// distinct (it covers the pixel).
    #[test]
    fn jitter_is_sub_pixel_and_centred() {
        for n in [8u32, 16] {
            let pts: Vec<Vec2> = (0..n as u64).map(|f| jitter_px(f, n)).collect();
            for p in &pts {
                assert!(p.x.abs() < 0.5 && p.y.abs() < 0.5, "{n}: {p}");
            }
            let mean = pts.iter().sum::<Vec2>() / n as f32;
            assert!(mean.length() < 1e-6, "{n}: mean {mean}");
            for (i, a) in pts.iter().enumerate() {
                for b in &pts[i + 1..] {
                    assert!((*a - *b).length() > 0.05, "{n}: {a} {b}");
                }
            }
            // the cycle repeats
            assert_eq!(jitter_px(3, n), jitter_px(3 + n as u64, n));
        }
        assert_eq!(halton(1, 2), 0.5);
        assert!((halton(5, 3) - 7.0 / 9.0).abs() < 1e-7);
    }

    #[test]
    fn cuts_are_jumps_of_the_previous_camera() {
        let a = CameraPose {
            position: glam::Vec3::new(1.0, 2.0, 3.0),
            target: glam::Vec3::ZERO,
            roll: 0.0,
        };
        assert!(!is_cut(&a, &a));
        let mut b = a;
        b.position.x += 5.0;
        assert!(is_cut(&a, &b));
        let mut c = a;
        c.target.y += 1.0;
        assert!(is_cut(&a, &c));
    }
}
