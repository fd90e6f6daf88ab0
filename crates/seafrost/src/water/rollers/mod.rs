//! Rolling waves (`water.rollers`): the curl of water that each breaking crest of the shore's
//! swell throws forward, drawn as an animated translucent mesh over the water.
//!
//! The seed's "Things for the future" slide says "Rolling waves didn't make it into the final
//! game" and names "special animated water decal geometry" beside them. Where Crysis would
//! have placed hand-made roller meshes, ours come from the swell itself (`water::shore`):
//!
//! * **Where** ([`cpu::Crests`], on the CPU each frame): the crests of the swell where it
//!   breaks, traced by marching squares on `Im(A e^{−iωt}) = 0` over the cells that break
//!   (found once). The segments move with the swell's phase, so the rollers travel toward
//!   the beach at the depth-limited phase speed, turn with the crests and die at the
//!   waterline.
//! * **Shape** (`profile.wgsl`, its CPU twin [`cpu::section`]): a curl laid along the
//!   swell's direction of travel, its radius proportional to the local amplitude, grown in as
//!   the wave starts to break and curling further (from a spilling lip to a plunging one) as
//!   it breaks harder; gone in water shallower than half a metre.
//! * **Drawing** (`rollers.wgsl`): one instance of `COLS × (ROWS − 1)` quads per segment. Its points
//!   sit on the water surface where `water.surface` draws it (the same displacement, swell
//!   and wave field: `seafrost::water::surface_point`), so neighbouring segments join and the
//!   roller rides the waves. Its face is thin water lit through from behind with the water's
//!   scattering colour and reflecting the sky; toward the lip it turns to foam under a
//!   pattern streaming over the curl. Blended (premultiplied) over the water, depth tested,
//!   not written.
//!
//! Not modelled: the splash where the lip lands (the spray particles of `water::spray` come
//! from the waterline), the air pocket's darker inside, and rollers anywhere but on the
//! shore field's swell (the FFT ocean's own whitecaps are foam only).

pub mod cpu;

use crate::frame::{FrameContext, Recorder, names};
use crate::gpu::Gpu;
use crate::gpu::util::{self, layout};

pub const WGSL: &str = include_str!("rollers.wgsl");

/// Sections across a roller (`ROWS` in rollers.wgsl).
pub const ROWS: u32 = 10;
/// Columns along each segment (`COLS` in rollers.wgsl): the strip follows the water between
/// the segment's ends.
pub const COLS: u32 = 4;
/// Triangles per segment.
const TRIANGLES: u32 = 2 * (ROWS - 1) * COLS;
/// Most segments drawn in a frame.
pub const MAX_SEGMENTS: usize = 16384;
/// Counter of `water.rollers`: crest segments drawn.
pub const COUNTER: &str = "water_rollers";

crate::settings_struct! {
    /// `[render.rollers]`: the rolling waves on the breaking crests of the shore's swell.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct RollerSettings in "rollers" {
        /// Draw rollers (with shore waves in the scene).
        pub enabled: bool = true => "enabled";
        /// Radius of the curl per metre of the swell's local amplitude.
        pub size: f32 = 1.0 => "size (× amplitude)", range(0.0, 3.0);
        /// How far forward the curl reaches, per radius.
        pub lean: f32 = 1.6 => "lean", range(0.5, 4.0);
        /// Foam on the lip, 0..=2.
        pub foam: f32 = 1.0 => "foam", range(0.0, 2.0);
        /// Opacity of the water in the curl, 0..=1.
        pub opacity: f32 = 0.9 => "opacity", range(0.0, 1.0);
        /// Rollers farther than this from the camera are not drawn, metres.
        pub distance: f32 = 400.0 => "distance (m)", range(10.0, 5000.0);
    }
}

/// What [`Rollers::prepare`] culls against: the view's frustum, the sea level, and how far the
/// water's other motion can carry a point of the surface from (x, sea level, z).
#[derive(Clone, Copy, Debug)]
pub struct Cull {
    pub frustum: crate::camera::Frustum,
    pub sea_level: f32,
    /// metres: the FFT ocean's displacement and height and the wave field's, with room
    pub water_reach: f32,
}

impl Cull {
    /// Whether segment `[x0, z0, x1, z1]` with everything drawn for it within `margin` m of
    /// it can be in view: a sphere about its middle, at the sea level, against the frustum.
    pub fn keeps(&self, g: &[f32; 4], margin: f32) -> bool {
        let mid = glam::Vec3::new(0.5 * (g[0] + g[2]), self.sea_level, 0.5 * (g[1] + g[3]));
        let half = 0.5 * (g[2] - g[0]).hypot(g[3] - g[1]);
        self.frustum.intersects_sphere(mid, half + margin)
    }
}

impl crate::schema::Panel for RollerSettings {
    const TITLE: &'static str = "Rolling waves";
    const ROWS: &'static [crate::schema::Row] = &[
        crate::schema::Row::Keys(&["enabled", "size", "lean"]),
        crate::schema::Row::Keys(&["foam", "opacity", "distance"]),
    ];
}

/// Keep in sync with `RollerParams` in rollers.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct RollerParams {
    /// size, lean, foam, opacity
    pub shape: [f32; 4],
}

/// The rollers' pipeline, this frame's segments and the crests they come from.
pub struct Rollers {
    pipeline: wgpu::RenderPipeline,
    segment_buf: wgpu::Buffer,
    params_buf: wgpu::Buffer,
    bind: wgpu::BindGroup,
    crests: Option<cpu::Crests>,
    segments: Vec<[f32; 4]>,
}

impl Rollers {
    /// The pipeline over the lit passes' group 0 (`frame`) and the water's group 1
    /// (`water`); `crests` from the shore field, if any.
    pub fn new(
        gpu: &Gpu,
        (frame, water, hdr, depth): (
            &wgpu::BindGroupLayout,
            &wgpu::BindGroupLayout,
            wgpu::TextureFormat,
            wgpu::TextureFormat,
        ),
        sines: bool,
        crests: Option<cpu::Crests>,
    ) -> Rollers {
        let d = &gpu.device;
        let segment_buf = util::storage_buffer(gpu, "water.rollers.segments", MAX_SEGMENTS * 16);
        let params_buf = util::storage_buffer(gpu, "water.rollers.params", 16);
        let vf = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let bl = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("water.rollers"),
            entries: &[layout::storage(0, vf, true), layout::storage(1, vf, true)],
        });
        let bind = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("water.rollers"),
            layout: &bl,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: segment_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: params_buf.as_entire_binding(),
                },
            ],
        });
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("water.rollers"),
            bind_group_layouts: &[Some(frame), Some(water), Some(&bl)],
            immediate_size: 0,
        });
        let module = gpu.shader("water.rollers", WGSL);
        let constants = [("SINES", if sines { 1.0 } else { 0.0 })];
        let premultiplied = wgpu::BlendComponent {
            src_factor: wgpu::BlendFactor::One,
            dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
            operation: wgpu::BlendOperation::Add,
        };
        let pipeline = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("water.rollers"),
            layout: Some(&pl),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_roller"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &constants,
                    ..Default::default()
                },
                buffers: &[],
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_roller"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: hdr,
                    blend: Some(wgpu::BlendState {
                        color: premultiplied,
                        alpha: wgpu::BlendComponent {
                            src_factor: wgpu::BlendFactor::Zero,
                            dst_factor: wgpu::BlendFactor::One,
                            operation: wgpu::BlendOperation::Add,
                        },
                    }),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: depth,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::Greater),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            multiview_mask: None,
            cache: None,
        });
        Rollers {
            pipeline,
            segment_buf,
            params_buf,
            bind,
            crests,
            segments: Vec::new(),
        }
    }

    /// This frame's segments: the breaking crests at the swell's phase `(cos ωt, sin ωt)`
    /// (`Water::shore[1].xy`, the same f32 values the shader has) within `s.distance` of
    /// `camera` (x, z), less those whose roller cannot reach into the view (`cull`); none
    /// when switched off or without a shore field.
    pub fn prepare(
        &mut self,
        gpu: &Gpu,
        s: &RollerSettings,
        phase: (f32, f32),
        camera: [f32; 2],
        cull: &Cull,
    ) {
        self.segments.clear();
        let Some(c) = self.crests.as_ref().filter(|_| s.enabled && s.size > 0.0) else {
            return;
        };
        c.segments(phase, camera, s.distance, MAX_SEGMENTS, &mut self.segments);
        // The vertex shader's `vary` widens the curl by up to 1.25; the swell's own
        // displacement is at most its amplitude up and (choppiness ≤ 1) along.
        let a = c.max_amplitude();
        let margin = cpu::curl_reach(a, 1.25 * s.size, s.lean) + 2.0 * a + cull.water_reach;
        self.segments.retain(|g| cull.keeps(g, margin));
        if self.segments.is_empty() {
            return;
        }
        let p = RollerParams {
            shape: [s.size, s.lean, s.foam, s.opacity],
        };
        gpu.queue
            .write_buffer(&self.params_buf, 0, bytemuck::bytes_of(&p));
        gpu.queue
            .write_buffer(&self.segment_buf, 0, bytemuck::cast_slice(&self.segments));
    }

    /// `water.rollers`: draw this frame's rollers over the water, with the water's group 1
    /// `water_bind`. False (nothing recorded) without any.
    pub fn record(
        &self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        water_bind: &wgpu::BindGroup,
    ) -> bool {
        if self.segments.is_empty() {
            return false;
        }
        let n = self.segments.len() as u32;
        let frame_bind = ctx.gpu_scene.frame_bind();
        rec.scope(names::WATER_ROLLERS, |enc, stats, tg| {
            let mut pass = util::color_depth_pass(
                enc,
                names::WATER_ROLLERS,
                tg.hdr_current(),
                wgpu::LoadOp::Load,
                &tg.depth_view,
                None,
            );
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, frame_bind, &[]);
            pass.set_bind_group(1, water_bind, &[]);
            pass.set_bind_group(2, &self.bind, &[]);
            pass.draw(0..TRIANGLES * 3, 0..n);
            drop(pass);
            stats.draw(names::WATER_ROLLERS, TRIANGLES as u64 * n as u64);
            stats.ran(names::WATER_ROLLERS);
            stats.counter(COUNTER, n as f64);
        });
        true
    }
}

#[cfg(test)]
mod tests {
    /// Segments behind the camera or far to its side go; those in view, or beside its edge
    /// by less than the margin, stay.
    #[test]
    fn cull_keeps_what_can_reach_the_view() {
        use glam::{Mat4, Vec3};
        let view = Mat4::look_at_rh(
            Vec3::new(0.0, 2.0, 0.0),
            Vec3::new(0.0, 0.0, -20.0),
            Vec3::Y,
        );
        let proj = crate::camera::projection(60.0, 16.0 / 9.0, 0.2);
        let cull = super::Cull {
            frustum: crate::camera::Frustum::from_matrix(proj * view),
            sea_level: 0.0,
            water_reach: 0.0,
        };
        let seg = |x: f32, z: f32| [x - 0.5, z, x + 0.5, z];
        assert!(cull.keeps(&seg(0.0, -20.0), 0.0), "straight ahead");
        assert!(!cull.keeps(&seg(0.0, 20.0), 1.0), "behind");
        assert!(!cull.keeps(&seg(200.0, -20.0), 5.0), "far to the right");
        // 20 m ahead the view's half width is 20·tan(30°)·16/9 = 20.5 m
        assert!(!cull.keeps(&seg(24.0, -20.0), 0.5));
        assert!(
            cull.keeps(&seg(24.0, -20.0), 4.0),
            "within the margin of the edge"
        );
    }

    #[test]
    fn layouts_match_wgsl() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("water.rollers", super::WGSL).unwrap();
        check_layout(
            &m,
            "RollerParams",
            rust_layout!(super::RollerParams { shape }),
        )
        .unwrap();
        let rows = super::WGSL.contains(&format!("const ROWS: u32 = {}u;", super::ROWS));
        assert!(rows, "ROWS differs between mod.rs and rollers.wgsl");
        let cols = super::WGSL.contains(&format!("const COLS: u32 = {}u;", super::COLS));
        assert!(cols, "COLS differs between mod.rs and rollers.wgsl");
    }
}
