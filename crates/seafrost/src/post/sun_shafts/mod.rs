//! Screen-space sun shafts, as in the seed ("Sun Shafts", Crysis, GDC 2008), after Mitchell,
//! "Volumetric Light Scattering as a Post-Process" (GPU Gems 3 ch. 13).
//!
//! 1. **Depth mask** (reduced resolution, `downsample`): A = 1 − normalised scene depth with
//!    the sky = 1, where the normalised depth is 1 at the camera and 0 from `mask_distance`
//!    on: occluders are dark, far terrain and the sky light. (With our reversed depth buffer
//!    that is `saturate(view distance / mask_distance)`.) RGB = the scene colour × mask × a
//!    forward-scattering lobe `max(v·l, 0)^sharpness` (so a bright sky far from the sun does
//!    not streak), luminance-clamped.
//! 2. **Radial blur toward the sun's screen position**, iteratively: pass k takes `samples`
//!    taps of pass k−1's result from the pixel toward the sun: 3 passes × 8 taps = 512
//!    virtual taps. Tap s ∈ [0, 1) reads the image scaled about the sun by
//!    `(1 − density)^s`, so the farthest tap is `density` of the way to the sun, as in
//!    Mitchell. Mitchell steps linearly; we step geometrically because scalings about one
//!    point multiply: pass k covers s ∈ [0, 1/samples^k) and the passes compose *exactly*
//!    into evenly spaced taps. (With linear steps, a later pass at a tap near the sun covers
//!    a shorter distance than at the pixel, the taps bunch up, and the iteration is far from
//!    the 512-tap result. `tests/post/post_shafts_accumulation.rs` checks the GPU passes against the
//!    CPU reference, and that the geometric 3 × 8 iteration is far closer to the continuous
//!    radial integral than one pass of 8.) Weights are `decay^s`
//!    (Mitchell's per-sample decay, made independent of the tap count), normalised.
//! 3. **Compose** in HDR, before bloom and tonemapping: the shafts (RGB) are added ×
//!    `intensity`; the blurred mask (A) approximates volumetric fog shadow — where the way to
//!    the sun is occluded the scene is scaled toward `1 − fog_shadow` ("soft blend": a
//!    multiply that can never go below `1 − fog_shadow`), weighted by the same lobe.
//! 4. **Fading**: the sun's screen position comes from the view-projection of its direction
//!    (a point at infinity). The shafts fade out smoothly as the sun leaves the screen (over
//!    `fade_margin` in NDC beyond the edge) and as it turns away from the view direction,
//!    and are skipped entirely (nothing recorded) when the fade is 0 — behind the camera, or
//!    below the horizon.
//!
//! [`cpu`] holds the CPU reference of the radial accumulation; `docs/POST.md` discusses what
//! changed from the seed.
//!
//! **Formats** ([`SunShafts::record`]): the HDR colour `Rgba16Float` only (it is read, then
//! blended into), with `TEXTURE_BINDING | RENDER_ATTACHMENT`; the depth `Depth32Float` only,
//! with `TEXTURE_BINDING`, holding seafrost's reversed depth with an infinite far plane
//! ([`crate::camera::projection`]: 0 is the sky, `near / distance` elsewhere); both of the size
//! given to [`SunShafts::new`]. Others are a [`TextureError`].

pub mod cpu;
mod effect;

use crate::gpu::Gpu;
use crate::gpu::formats::{Accepts, Check, DEPTH_FORMAT, HDR_FORMAT, TextureError};
use crate::gpu::util::{self, layout};
use glam::{Mat4, Vec2, Vec3, Vec4};

pub const WGSL: &str = include_str!("sun_shafts.wgsl");
/// Format of the reduced-resolution mask and blur targets.
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

crate::settings_struct! {
    /// Sun shaft settings (`[render.sun_shafts]`).
    #[derive(Clone, Debug, PartialEq)]
    pub struct SunShaftsSettings in "sun_shafts" {
        pub enabled: bool = true => "enabled";
        /// Multiplier of the added shafts, [0, 10].
        pub intensity: f32 = 0.5 => "intensity", range(0.0, 10.0);
        /// How far toward the sun the blur reaches, as a fraction of the way, [0.001, 0.99].
        pub density: f32 = 0.9 => "reach toward the sun", range(0.001, 0.99);
        /// Weight of the farthest tap relative to the nearest, [0.001, 1] (1 = no decay).
        pub decay: f32 = 0.2 => "decay (far / near weight)", range(0.001, 1.0);
        /// View depth (m) from which geometry no longer occludes (mask 1, like the sky); nearer
        /// geometry occludes in proportion, [1, 100000].
        pub mask_distance: f32 = 1000.0 => "mask distance (m)", range(1.0, 100000.0), log(1e-6);
        /// Exponent of the forward-scattering lobe that weights the shafts and fog shadows,
        /// [0, 256] (0 = everywhere alike).
        pub lobe_sharpness: f32 = 8.0 => "scattering lobe exponent", range(0.0, 256.0);
        /// Luminance clamp of the shaft source (linear HDR, before exposure), [0, 1e6]: keeps the
        /// sun's disk from dominating.
        pub max_luminance: f32 = 40.0 => "source luminance clamp", range(0.0, 1e6), log(1e-6);
        /// Strength of the fog-shadow darkening, [0, 1].
        pub fog_shadow: f32 = 0.25 => "fog shadow", range(0.0, 1.0);
        /// Resolution divisor of the shaft targets, 1..=8.
        pub downsample: u32 = 4 => "resolution divisor", range(1, 8);
        /// Taps per pass, 2..=16 (the seed: 8).
        pub samples: u32 = 8 => "taps per pass", range(2, 16);
        /// Passes, 1..=3 (the seed: 3 → 512 virtual taps).
        pub passes: u32 = 3 => "passes", range(1, 3);
        /// Iterative passes, or one pass with samples^passes taps (comparison baseline).
        pub iterative: bool = true => "iterative (off: one pass, same virtual taps)";
        /// NDC distance beyond the screen edge over which the shafts fade out, [0.01, 4].
        pub fade_margin: f32 = 0.6 => "fade margin (NDC)", range(0.01, 4.0);
    }
}

/// The viewer's section (`seafrost view`), drawn from the schema.
impl crate::schema::Panel for SunShaftsSettings {
    const TITLE: &'static str = "Sun shafts";
    const ROWS: &'static [crate::schema::Row] = &[
        crate::schema::Row::Keys(&["enabled"]),
        crate::schema::Row::When {
            key: "enabled",
            on: true,
            rows: &[crate::schema::Row::Keys(&[
                "intensity",
                "density",
                "decay",
                "mask_distance",
                "lobe_sharpness",
                "max_luminance",
                "fog_shadow",
                "downsample",
                "samples",
                "passes",
                "iterative",
                "fade_margin",
            ])],
        },
    ];
}

impl SunShaftsSettings {
    /// Check every range; the message names the setting.
    pub fn validate(&self) -> Result<(), String> {
        crate::schema::check(self)
    }
}

/// `[render.sun_shafts]` of a scene file, see [`SunShaftsSettings`].
pub type SunShaftsDesc = crate::schema::Overrides<SunShaftsSettings>;

/// Keep in sync with `ShaftsUniform` in sun_shafts.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ShaftsUniform {
    pub inv_view_proj: [[f32; 4]; 4],
    pub sun: [f32; 4],
    pub sun_dir: [f32; 4],
    pub blur: [f32; 4],
    pub mask: [f32; 4],
    pub compose: [f32; 4],
    pub viewport: [f32; 4],
}

/// The sun on screen: its uv position and the fade in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunOnScreen {
    pub uv: Vec2,
    pub fade: f32,
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Where the sun (direction `sun_dir`, a point at infinity) lands on screen and how much of
/// the effect remains: 1 on screen, falling smoothly to 0 over `margin` NDC units beyond the
/// edge, and to 0 as the sun turns 90° away from `forward` (behind the camera: 0).
pub fn sun_on_screen(view_proj: Mat4, forward: Vec3, sun_dir: Vec3, margin: f32) -> SunOnScreen {
    let c = view_proj * Vec4::new(sun_dir.x, sun_dir.y, sun_dir.z, 0.0);
    let facing = forward.normalize_or_zero().dot(sun_dir.normalize_or_zero());
    if c.w <= 1e-6 || facing <= 0.0 {
        return SunOnScreen {
            uv: Vec2::new(0.5, 0.5),
            fade: 0.0,
        };
    }
    let ndc = Vec2::new(c.x / c.w, c.y / c.w);
    let edge = ndc.x.abs().max(ndc.y.abs());
    let on_screen = 1.0 - smoothstep(1.0, 1.0 + margin, edge);
    let toward = smoothstep(0.0, 0.25, facing);
    SunOnScreen {
        uv: Vec2::new(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5),
        fade: on_screen * toward,
    }
}

/// What the effect does this frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShaftsPlan {
    pub sun: SunOnScreen,
    pub sun_dir: Vec3,
    pub inv_view_proj: Mat4,
    pub near: f32,
    /// Radial passes and taps per pass.
    pub passes: u32,
    pub taps: u32,
}

/// The plan for this frame, or `None` (record nothing) when disabled, the sun is down, or the
/// fade is 0.
pub fn plan(
    s: &SunShaftsSettings,
    view_proj: Mat4,
    forward: Vec3,
    sun_dir: Vec3,
    sun_up: bool,
    near: f32,
) -> Option<ShaftsPlan> {
    if !s.enabled || !sun_up || (s.intensity <= 0.0 && s.fog_shadow <= 0.0) {
        return None;
    }
    let sun = sun_on_screen(view_proj, forward, sun_dir, s.fade_margin);
    if sun.fade <= 1e-3 {
        return None;
    }
    let (passes, taps) = if s.iterative {
        (s.passes, s.samples)
    } else {
        (1, s.samples.pow(s.passes))
    };
    Some(ShaftsPlan {
        sun,
        sun_dir,
        inv_view_proj: view_proj.inverse(),
        near,
        passes,
        taps,
    })
}

/// GPU state of the sun shafts.
pub struct SunShafts {
    mask: wgpu::RenderPipeline,
    radial: wgpu::RenderPipeline,
    compose: wgpu::RenderPipeline,
    mask_layout: wgpu::BindGroupLayout,
    src_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    uniforms: Vec<wgpu::Buffer>,
    size: (u32, u32),
    low: (u32, u32),
    targets: Vec<wgpu::Texture>,
    views: Vec<wgpu::TextureView>,
}

/// Reduced resolution for a full-resolution `size`.
pub fn low_size(size: (u32, u32), downsample: u32) -> (u32, u32) {
    (
        size.0.div_ceil(downsample).max(1),
        size.1.div_ceil(downsample).max(1),
    )
}

impl SunShafts {
    /// The effect for a full-resolution image of `size`, its targets `downsample` times
    /// smaller.
    pub fn new(gpu: &Gpu, size: (u32, u32), downsample: u32) -> SunShafts {
        gpu.scoped(|| Self::build(gpu, size, downsample))
    }

    fn build(gpu: &Gpu, size: (u32, u32), downsample: u32) -> SunShafts {
        let d = &gpu.device;
        let module = gpu.shader("post.sun_shafts", WGSL);
        let fs = wgpu::ShaderStages::FRAGMENT;
        let d2 = wgpu::TextureViewDimension::D2;
        let mask_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("post.sun_shafts.mask"),
            entries: &[
                layout::uniform(0, fs, false),
                layout::texture(1, fs, d2, true),
                layout::texture(2, fs, d2, false),
                layout::sampler(4, fs, wgpu::SamplerBindingType::Filtering),
            ],
        });
        let src_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("post.sun_shafts.blur"),
            entries: &[
                layout::uniform(0, fs, false),
                layout::texture(3, fs, d2, true),
                layout::sampler(4, fs, wgpu::SamplerBindingType::Filtering),
            ],
        });
        let pl = |l: &wgpu::BindGroupLayout| {
            d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("post.sun_shafts"),
                bind_group_layouts: &[Some(l)],
                immediate_size: 0,
            })
        };
        let mask = util::fullscreen_pipeline(
            gpu,
            "post.sun_shafts.mask",
            &pl(&mask_layout),
            &module,
            "fs_mask",
            FORMAT,
            None,
        );
        let radial = util::fullscreen_pipeline(
            gpu,
            "post.sun_shafts.radial",
            &pl(&src_layout),
            &module,
            "fs_radial",
            FORMAT,
            None,
        );
        let blend = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::SrcAlpha,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::Zero,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
        };
        let compose = util::fullscreen_pipeline(
            gpu,
            "post.sun_shafts.compose",
            &pl(&src_layout),
            &module,
            "fs_compose",
            HDR_FORMAT,
            Some(blend),
        );
        let sampler = d.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("post.sun_shafts"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            ..Default::default()
        });
        let uniforms = (0..5)
            .map(|_| {
                util::uniform_buffer(gpu, "post.sun_shafts", std::mem::size_of::<ShaftsUniform>())
            })
            .collect();
        let mut s = SunShafts {
            mask,
            radial,
            compose,
            mask_layout,
            src_layout,
            sampler,
            uniforms,
            size,
            low: (0, 0),
            targets: Vec::new(),
            views: Vec::new(),
        };
        s.resize(gpu, size, downsample);
        s
    }

    /// Re-create the reduced-resolution targets for a new size or divisor (no-op if equal).
    pub fn resize(&mut self, gpu: &Gpu, size: (u32, u32), downsample: u32) {
        let low = low_size(size, downsample);
        if low == self.low && size == self.size && !self.targets.is_empty() {
            return;
        }
        self.size = size;
        self.low = low;
        gpu.scoped(|| {
            self.targets = Self::make_targets(gpu, low);
            self.views = self
                .targets
                .iter()
                .map(|t| t.create_view(&Default::default()))
                .collect();
        });
    }

    fn make_targets(gpu: &Gpu, low: (u32, u32)) -> Vec<wgpu::Texture> {
        (0..2)
            .map(|_| {
                util::render_target(
                    gpu,
                    "post.sun_shafts",
                    low,
                    FORMAT,
                    wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::COPY_DST,
                )
            })
            .collect()
    }

    /// The reduced resolution of the shaft targets.
    pub fn low_size(&self) -> (u32, u32) {
        self.low
    }

    /// Shaft target `i` (0 or 1): after [`SunShafts::record`], the final blur is in
    /// `result_index(plan)`.
    pub fn target(&self, i: usize) -> &wgpu::Texture {
        &self.targets[i]
    }

    /// Index of the target holding the blurred shafts after `plan.passes` radial passes that
    /// started from target 0.
    pub fn result_index(plan: &ShaftsPlan) -> usize {
        (plan.passes % 2) as usize
    }

    fn uniform(&self, s: &SunShaftsSettings, plan: &ShaftsPlan, span: f32) -> ShaftsUniform {
        let (w, h) = self.size;
        let f = plan.sun.fade;
        ShaftsUniform {
            inv_view_proj: plan.inv_view_proj.to_cols_array_2d(),
            sun: [plan.sun.uv.x, plan.sun.uv.y, f, 0.0],
            sun_dir: [plan.sun_dir.x, plan.sun_dir.y, plan.sun_dir.z, 0.0],
            blur: [(1.0 - s.density).ln(), s.decay.ln(), span, plan.taps as f32],
            mask: [
                s.mask_distance,
                s.lobe_sharpness,
                plan.near,
                s.max_luminance,
            ],
            compose: [s.intensity * f, s.fog_shadow * f, 0.0, 0.0],
            viewport: [w as f32, h as f32, 1.0 / w as f32, 1.0 / h as f32],
        }
    }

    fn src_bind(&self, gpu: &Gpu, buf: &wgpu::Buffer, src: &wgpu::TextureView) -> wgpu::BindGroup {
        gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post.sun_shafts"),
            layout: &self.src_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(src),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        })
    }

    /// The radial passes alone, from target 0 (which the mask pass, or a test, filled).
    /// Returns the number of passes recorded; the result is in `result_index(plan)`.
    pub fn record_radial(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        s: &SunShaftsSettings,
        plan: &ShaftsPlan,
    ) -> u32 {
        for k in 0..plan.passes {
            let span = 1.0 / (plan.taps as f32).powi(k as i32);
            let buf = &self.uniforms[1 + k as usize];
            gpu.queue
                .write_buffer(buf, 0, bytemuck::bytes_of(&self.uniform(s, plan, span)));
            let (src, dst) = ((k % 2) as usize, ((k + 1) % 2) as usize);
            let bg = self.src_bind(gpu, buf, &self.views[src]);
            util::fullscreen_pass(
                encoder,
                "post.sun_shafts.radial",
                &self.views[dst],
                &self.radial,
                &bg,
            );
        }
        plan.passes
    }

    /// The whole effect: the mask (reads `hdr` and `depth`), the radial passes, and the
    /// compose (blends into `hdr`). Returns the number of passes recorded, or
    /// [`TextureError`] (recording nothing) for textures it cannot use (see the module's
    /// formats).
    pub fn record(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        s: &SunShaftsSettings,
        plan: &ShaftsPlan,
        hdr: &wgpu::TextureView,
        depth: &wgpu::TextureView,
    ) -> Result<u32, TextureError> {
        let check = Check::new(gpu, crate::frame::names::SUN_SHAFTS);
        check.input("HDR colour", hdr, Accepts::Exactly(HDR_FORMAT))?;
        check.target("HDR colour", hdr, HDR_FORMAT)?;
        check.size("HDR colour", hdr, self.size)?;
        check.input("depth", depth, Accepts::Exactly(DEPTH_FORMAT))?;
        check.size("depth", depth, self.size)?;
        Ok(gpu.scoped(|| self.encode(gpu, encoder, s, plan, hdr, depth)))
    }

    /// [`SunShafts::record`] without the checks, for the renderer's own targets.
    pub(crate) fn encode(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        s: &SunShaftsSettings,
        plan: &ShaftsPlan,
        hdr: &wgpu::TextureView,
        depth: &wgpu::TextureView,
    ) -> u32 {
        let buf = &self.uniforms[0];
        gpu.queue
            .write_buffer(buf, 0, bytemuck::bytes_of(&self.uniform(s, plan, 1.0)));
        let bg = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post.sun_shafts.mask"),
            layout: &self.mask_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(hdr),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(depth),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        });
        util::fullscreen_pass(
            encoder,
            "post.sun_shafts.mask",
            &self.views[0],
            &self.mask,
            &bg,
        );
        let n = self.record_radial(gpu, encoder, s, plan);
        let buf = &self.uniforms[4];
        gpu.queue
            .write_buffer(buf, 0, bytemuck::bytes_of(&self.uniform(s, plan, 1.0)));
        let bg = self.src_bind(gpu, buf, &self.views[Self::result_index(plan)]);
        util::fullscreen_pass_load(
            encoder,
            "post.sun_shafts.compose",
            hdr,
            &self.compose,
            &bg,
            wgpu::LoadOp::Load,
        );
        n + 2
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::projection;
    use crate::scene::CameraPose;

    #[test]
    fn uniform_size_matches_wgsl() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("post.sun_shafts", WGSL).unwrap();
        let rust = rust_layout!(ShaftsUniform {
            inv_view_proj,
            sun,
            sun_dir,
            blur,
            mask,
            compose,
            viewport,
        });
        if let Err(e) = check_layout(&m, "ShaftsUniform", rust) {
            panic!("{e}");
        }
    }

    /// Every field is in the scene-file table (see the twin test in `motion_blur`).
    #[test]
    fn scene_file_table_carries_every_field() {
        let x = SunShaftsSettings {
            enabled: false,
            intensity: 0.7,
            density: 0.5,
            decay: 0.4,
            mask_distance: 500.0,
            lobe_sharpness: 4.0,
            max_luminance: 10.0,
            fog_shadow: 0.1,
            downsample: 2,
            samples: 6,
            passes: 2,
            iterative: false,
            fade_margin: 0.3,
        };
        let mut back = SunShaftsSettings::default();
        SunShaftsDesc::from_settings(&x).apply(&mut back);
        assert_eq!(back, x);
    }

    #[test]
    fn defaults_validate() {
        SunShaftsSettings::default().validate().unwrap();
        let bad = SunShaftsSettings {
            downsample: 0,
            ..Default::default()
        };
        assert!(
            bad.validate()
                .unwrap_err()
                .contains("sun_shafts.downsample")
        );
        let bad = SunShaftsSettings {
            decay: 0.0,
            ..Default::default()
        };
        assert!(bad.validate().is_err());
    }

    #[test]
    fn the_sun_fades_smoothly_off_screen_and_behind_the_camera() {
        let proj = projection(60.0, 16.0 / 9.0, 0.1);
        let pose = CameraPose {
            position: Vec3::ZERO,
            target: Vec3::new(0.0, 0.0, -1.0),
            roll: 0.0,
        };
        let vp = proj * pose.view();
        let fwd = Vec3::NEG_Z;
        // Straight ahead: centre, full.
        let s = sun_on_screen(vp, fwd, Vec3::new(0.0, 0.0, -1.0), 0.6);
        assert!(
            (s.uv - Vec2::splat(0.5)).length() < 1e-5 && (s.fade - 1.0).abs() < 1e-5,
            "{s:?}"
        );
        // Sweep the sun from ahead to behind: fade never rises and changes smoothly.
        let mut prev = 1.0;
        for i in 0..=360 {
            let a = (i as f32 * 0.5).to_radians();
            let dir = Vec3::new(a.sin(), 0.0, -a.cos());
            let f = sun_on_screen(vp, fwd, dir, 0.6).fade;
            assert!(f <= prev + 1e-6, "rises at step {i}: {f} > {prev}");
            assert!(prev - f < 0.1, "jumps at step {i}: {prev} -> {f}");
            if i >= 180 {
                assert_eq!(f, 0.0, "behind the camera at {}°", i as f32 * 0.5);
            }
            prev = f;
        }
        // Behind: no plan at all.
        let st = SunShaftsSettings::default();
        assert!(
            plan(
                &st,
                vp,
                fwd,
                Vec3::new(0.0, 0.3, 1.0).normalize(),
                true,
                0.1
            )
            .is_none()
        );
        assert!(
            plan(
                &st,
                vp,
                fwd,
                Vec3::new(0.0, 0.3, -1.0).normalize(),
                false,
                0.1
            )
            .is_none()
        );
        assert!(
            plan(
                &st,
                vp,
                fwd,
                Vec3::new(0.0, 0.3, -1.0).normalize(),
                true,
                0.1
            )
            .is_some()
        );
    }
}
