//! The scene's own passes: `scene.prepass` (depth, normal + roughness, object id, velocity)
//! and `scene.opaque` (forward lighting against the prepass depth: the base pass adds
//! emissive, sky ambient, the sun with cascaded shadows and the first 7 point lights; each
//! further group of 7 lights is one additive pass over the objects those lights reach). The
//! seed: "Up to 4 point light sources per-pass", "Deferred mix with multi-pass rendering";
//! why 7 here, not 4: [`crate::frame::uniforms::LIGHTS_PER_PASS`].
//!
//! Frozen objects use pipelines that compile the frost layer in (`FROST_LAYER` override): CPU
//! rasterisers execute a skipped branch's body anyway (masked SIMD), so unfrozen objects get
//! pipelines without it. [`lighting`] holds the CPU twins of the shading models.

pub mod lighting;
pub mod transparent;

use crate::frame::draw::{FrameLayouts, vertex_layouts};
use crate::frame::gpu_scene::UniformArray;
use crate::frame::uniforms::LIGHTS_PER_PASS;
use crate::frame::{FrameContext, Recorder, names};
use crate::gpu::Gpu;
use crate::gpu::formats::*;
use crate::gpu::util;

pub const WGSL: &str = include_str!("scene.wgsl");

/// The WGSL of the scene passes; it imports what it needs (see [`crate::shaders`]).
pub fn scene_wgsl() -> &'static str {
    WGSL
}

/// A pipeline variant of the scene shader.
pub struct Variant<'a> {
    pub label: &'a str,
    pub fragment: &'a str,
    pub targets: &'a [Option<wgpu::ColorTargetState>],
    pub depth_write: bool,
    pub depth_compare: wgpu::CompareFunction,
    /// Compile the frost layer in (`FROST_LAYER`).
    pub frost: bool,
    /// Front faces clockwise: the planar reflection's mirror flips the winding.
    pub mirrored: bool,
    /// Cut fragments whose alpha is below the material's cutoff (`ALPHA_MASK`).
    pub mask: bool,
    /// The transparent pass's side of the water (`CLIP_SIDE`: 0 all, 1 far, 2 near).
    pub clip_side: u32,
    /// The blend of the colour targets (None: replace).
    pub blend: Option<wgpu::BlendState>,
}

impl Variant<'_> {
    /// An opaque variant: no mask, no clip, no blend.
    pub fn opaque<'a>(
        label: &'a str,
        fragment: &'a str,
        targets: &'a [Option<wgpu::ColorTargetState>],
        depth: (bool, wgpu::CompareFunction),
        frost: bool,
        mirrored: bool,
    ) -> Variant<'a> {
        Variant {
            label,
            fragment,
            targets,
            depth_write: depth.0,
            depth_compare: depth.1,
            frost,
            mirrored,
            mask: false,
            clip_side: 0,
            blend: None,
        }
    }
}

/// The scene shader's module and pipeline layouts, for this pass and for the others that draw
/// the scene with it (the planar reflection).
pub struct SceneShader {
    module: wgpu::ShaderModule,
    prepass_layout: wgpu::PipelineLayout,
    lit_layout: wgpu::PipelineLayout,
}

impl SceneShader {
    pub fn new(gpu: &Gpu, l: &FrameLayouts) -> SceneShader {
        let d = &gpu.device;
        let pl = |label, layouts: &[Option<&wgpu::BindGroupLayout>]| {
            d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: layouts,
                immediate_size: 0,
            })
        };
        SceneShader {
            module: gpu.shader("scene", scene_wgsl()),
            prepass_layout: pl(
                "prepass",
                &[Some(&l.frame), Some(&l.object), Some(&l.material)],
            ),
            lit_layout: pl(
                "lit",
                &[
                    Some(&l.frame),
                    Some(&l.object),
                    Some(&l.material),
                    Some(&l.batch),
                ],
            ),
        }
    }

    /// `[back-face culled, double-sided]` pipelines of one variant (lit: groups 0–3; the
    /// prepass fragment: groups 0–2).
    pub fn pipelines(&self, gpu: &Gpu, v: &Variant) -> [wgpu::RenderPipeline; 2] {
        self.pipelines_culled(gpu, v, [Some(wgpu::Face::Back), None])
    }

    /// The pipelines of one variant for each of `culls`.
    pub fn pipelines_culled(
        &self,
        gpu: &Gpu,
        v: &Variant,
        culls: [Option<wgpu::Face>; 2],
    ) -> [wgpu::RenderPipeline; 2] {
        let layout = if v.fragment == "fs_prepass" {
            &self.prepass_layout
        } else {
            &self.lit_layout
        };
        let buffers = vertex_layouts();
        let bufs = [Some(buffers[0].clone()), Some(buffers[1].clone())];
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        let constants = [
            ("FROST_LAYER", flag(v.frost)),
            ("ALPHA_MASK", flag(v.mask)),
            ("CLIP_SIDE", f64::from(v.clip_side)),
        ];
        culls.map(|cull| {
            gpu.device
                .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(v.label),
                    layout: Some(layout),
                    vertex: wgpu::VertexState {
                        module: &self.module,
                        entry_point: Some("vs_main"),
                        compilation_options: Default::default(),
                        buffers: &bufs,
                    },
                    primitive: wgpu::PrimitiveState {
                        cull_mode: cull,
                        front_face: if v.mirrored {
                            wgpu::FrontFace::Cw
                        } else {
                            wgpu::FrontFace::Ccw
                        },
                        ..Default::default()
                    },
                    depth_stencil: Some(wgpu::DepthStencilState {
                        format: DEPTH_FORMAT,
                        depth_write_enabled: Some(v.depth_write),
                        depth_compare: Some(v.depth_compare),
                        stencil: Default::default(),
                        bias: Default::default(),
                    }),
                    multisample: Default::default(),
                    fragment: Some(wgpu::FragmentState {
                        module: &self.module,
                        entry_point: Some(v.fragment),
                        compilation_options: wgpu::PipelineCompilationOptions {
                            constants: &constants,
                            ..Default::default()
                        },
                        targets: v.targets,
                    }),
                    multiview_mask: None,
                    cache: None,
                })
        })
    }
}

fn target(
    format: wgpu::TextureFormat,
    blend: Option<wgpu::BlendState>,
) -> Option<wgpu::ColorTargetState> {
    Some(wgpu::ColorTargetState {
        format,
        blend,
        write_mask: wgpu::ColorWrites::ALL,
    })
}

/// One HDR colour target without blending (the reflection's lit pass).
pub fn hdr_target() -> [Option<wgpu::ColorTargetState>; 1] {
    [target(HDR_FORMAT, None)]
}

/// What the scene's materials need beyond the opaque pipelines.
#[derive(Clone, Copy, Debug, Default)]
pub struct Needs {
    /// Some material is `blend = "mask"`.
    pub mask: bool,
    /// Some material is blended (alpha or additive).
    pub blended: bool,
}

impl Needs {
    pub fn of(scene: &crate::scene::Scene) -> Needs {
        use crate::scene::Blend;
        Needs {
            mask: scene.materials.iter().any(|m| m.blend == Blend::Mask),
            blended: scene.materials.iter().any(|m| m.blend.is_blended()),
        }
    }
}

pub struct ScenePass {
    prepass: [wgpu::RenderPipeline; 2],
    prepass_mask: Option<[wgpu::RenderPipeline; 2]>,
    base: [wgpu::RenderPipeline; 2],
    add: [wgpu::RenderPipeline; 2],
    base_frost: [wgpu::RenderPipeline; 2],
    add_frost: [wgpu::RenderPipeline; 2],
}

impl ScenePass {
    pub fn new(gpu: &Gpu, shader: &SceneShader, needs: Needs) -> ScenePass {
        let prepass_targets = [
            target(NORMAL_FORMAT, None),
            target(ID_FORMAT, None),
            target(VELOCITY_FORMAT, None),
        ];
        let add_blend = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent::REPLACE,
        };
        let prepass_variant = Variant::opaque(
            names::PREPASS,
            "fs_prepass",
            &prepass_targets,
            (true, wgpu::CompareFunction::Greater),
            false,
            false,
        );
        let prepass = shader.pipelines(gpu, &prepass_variant);
        // Cut-out materials get prepass pipelines of their own: on CPU rasterisers the alpha
        // test would cost every other pixel its texture read too.
        let prepass_mask = needs.mask.then(|| {
            shader.pipelines(
                gpu,
                &Variant {
                    label: "scene.prepass.mask",
                    mask: true,
                    ..prepass_variant
                },
            )
        });
        let lit = |label, fragment, blend, frost| {
            shader.pipelines(
                gpu,
                &Variant::opaque(
                    label,
                    fragment,
                    &[target(HDR_FORMAT, blend)],
                    (false, wgpu::CompareFunction::Equal),
                    frost,
                    false,
                ),
            )
        };
        ScenePass {
            prepass,
            prepass_mask,
            base: lit("scene.opaque", "fs_base", None, false),
            add: lit("scene.opaque.add", "fs_add", Some(add_blend), false),
            base_frost: lit("scene.opaque.frozen", "fs_base", None, true),
            add_frost: lit("scene.opaque.add.frozen", "fs_add", Some(add_blend), true),
        }
    }

    /// `scene.prepass`: the visible drawables into depth, normal, id and velocity.
    pub fn record_prepass(&self, ctx: &FrameContext, rec: &mut Recorder) -> bool {
        let g = ctx.gpu_scene;
        rec.scope(names::PREPASS, |enc, stats, tg| {
            let clear = |v| {
                Some(wgpu::RenderPassColorAttachment {
                    view: v,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })
            };
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some(names::PREPASS),
                color_attachments: &[
                    clear(&tg.normal_view),
                    clear(&tg.id_view),
                    clear(&tg.velocity_view),
                ],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &tg.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(0.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, g.frame_bind(), &[]);
            for di in ctx.visible() {
                let m = &g.materials[g.drawables[di].material];
                let pipes = match (&self.prepass_mask, m.blend) {
                    (Some(masked), crate::scene::Blend::Mask) => masked,
                    _ => &self.prepass,
                };
                pass.set_pipeline(&pipes[m.double_sided as usize]);
                pass.set_bind_group(2, &m.bind_group, &[]);
                g.draw(&mut pass, di, stats, names::PREPASS);
            }
            stats.ran(names::PREPASS);
        });
        true
    }

    /// `scene.opaque`: the base pass over every visible drawable, then one additive pass per
    /// further batch of lights over the drawables those lights reach.
    pub fn record_opaque(&self, ctx: &FrameContext, rec: &mut Recorder) -> bool {
        let g = ctx.gpu_scene;
        let lights = ctx.light_spheres();
        let visible: Vec<usize> = ctx.visible().collect();
        rec.scope(names::OPAQUE, |enc, stats, tg| {
            let mut pass = util::color_depth_pass(
                enc,
                names::OPAQUE,
                tg.hdr_current(),
                wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                &tg.depth_view,
                None,
            );
            pass.set_bind_group(0, g.frame_bind(), &[]);
            for b in 0..ctx.light_batches {
                pass.set_bind_group(3, &g.batch_bind, &[UniformArray::offset(b)]);
                let lo = (b * LIGHTS_PER_PASS).min(lights.len());
                let hi = ((b + 1) * LIGHTS_PER_PASS).min(lights.len());
                let batch_lights = &lights[lo..hi];
                for &di in &visible {
                    let st = &ctx.draws[di];
                    // Additive passes draw only what their lights can reach.
                    if b > 0
                        && !batch_lights
                            .iter()
                            .any(|(p, r)| p.distance(st.center) < r + st.radius)
                    {
                        continue;
                    }
                    let m = &g.materials[g.drawables[di].material];
                    let pipes = match (b == 0, st.frozen) {
                        (true, false) => &self.base,
                        (false, false) => &self.add,
                        (true, true) => &self.base_frost,
                        (false, true) => &self.add_frost,
                    };
                    pass.set_pipeline(&pipes[m.double_sided as usize]);
                    pass.set_bind_group(2, &m.bind_group, &[]);
                    g.draw(&mut pass, di, stats, names::OPAQUE);
                }
            }
            stats.ran(names::OPAQUE);
        });
        true
    }
}
