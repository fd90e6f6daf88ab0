//! Object motion blur: the CPU plan (which objects move, how far, how many passes) and the GPU
//! passes (velocity, mask, dilation, gather). See the module docs of [`super`].

use super::{MAX_TAPS, ObjectBlurSettings, UniformPool};
use crate::gpu::Gpu;
use crate::gpu::formats::{DEPTH_FORMAT, HDR_FORMAT};
use crate::gpu::util::{self, layout};
use glam::Mat4;

/// The velocity, depth and instance id target (FP16, as the seed's).
pub const VELOCITY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// The 8× smaller velocity mask.
pub const MASK_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R16Float;
/// Downscale of the velocity mask.
pub const MASK_SCALE: u32 = 8;
/// Taps per side of each dilation pass; the second pair of passes uses a (2·taps+1)× longer
/// step, so 4 passes reach `taps · (2·taps + 2)` steps (40 with 4 taps) with no gaps.
pub const DILATE_TAPS: u32 = 4;

/// Keep in sync with `VelocityParams` in object_blur.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct VelocityParams {
    pub params: [f32; 4],
}

/// Keep in sync with `BlurPass` in object_blur.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct BlurPassUniform {
    pub a: [f32; 4],
    pub b: [f32; 4],
    pub viewport: [f32; 4],
}

/// An upper bound of how far (world units) any vertex of a rigid mesh moves between two
/// frames: `‖M − P‖_F · (|c| + r + 1)` for a vertex within the local sphere (c, r), since
/// `|(M − P)·(x, 1)| ≤ ‖M − P‖_F · |(x, 1)|`.
pub fn motion_bound(model: Mat4, prev: Mat4, center: glam::Vec3, radius: f32) -> f32 {
    frobenius_3x4(model - prev) * (center.length() + radius + 1.0)
}

/// The same bound for the bone motion of a skinned mesh: `skin_delta` (see [`skin_delta`])
/// over the local sphere (c, r), scaled to world units by `world_radius / r`.
pub fn skin_motion_bound(
    skin_delta: f32,
    center: glam::Vec3,
    radius: f32,
    world_radius: f32,
) -> f32 {
    skin_delta * (center.length() + radius + 1.0) * (world_radius / radius.max(1e-6))
}

/// Screen motion (pixels, shutter applied) that a moving object may show: its own motion
/// bound `motion` (world units) seen at the near side of its bounding sphere (view depth
/// `depth`, radius `radius`), plus `camera_px`, the camera's share at that depth (0 for
/// first-person objects). `f_px` is the focal length in pixels.
pub fn estimate_px(
    motion: f32,
    depth: f32,
    radius: f32,
    near: f32,
    f_px: f32,
    shutter: f32,
    camera_px: f32,
) -> f32 {
    let d = (depth - radius).max(near).max(1e-4);
    motion * f_px / d * shutter + camera_px
}

/// Frobenius norm of the top three rows of a matrix (the affine part).
pub fn frobenius_3x4(m: Mat4) -> f32 {
    let c = m.to_cols_array();
    let mut s = 0.0;
    for col in 0..4 {
        for row in 0..3 {
            s += c[col * 4 + row] * c[col * 4 + row];
        }
    }
    s.sqrt()
}

/// Largest joint-matrix change of a skin between two frames (see [`motion_bound`]); 0 when no
/// bone moved, which lets the velocity pass skip the object.
pub fn skin_delta(current: &[Mat4], previous: &[Mat4]) -> f32 {
    current
        .iter()
        .zip(previous)
        .map(|(a, b)| frobenius_3x4(*a - *b))
        .fold(0.0, f32::max)
}

/// What object blur does this frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectPlan {
    /// Estimated longest blur of a moving object, pixels (clamped to the maximum length).
    pub estimate_px: f32,
    pub passes: u32,
    pub taps: u32,
    pub virtual_taps: u32,
    /// Step of the first two dilation passes, pixels.
    pub dilate_step: u32,
    /// Radius of the mask's Gaussian, mask texels.
    pub mask_radius: u32,
}

/// The plan for `estimate_px`, the largest screen motion (pixels, shutter applied) that any
/// moving, visible object may have.
pub fn plan(s: &ObjectBlurSettings, estimate_px: f32, height: u32) -> ObjectPlan {
    let max_px = s.max_length * height as f32;
    let est = if estimate_px.is_finite() {
        estimate_px.min(max_px)
    } else {
        max_px
    };
    let passes = if est > s.samples as f32 {
        s.max_passes
    } else {
        1
    };
    let virtual_taps = s.samples.pow(passes).min(MAX_TAPS);
    let (passes, taps) = if s.iterative {
        (passes, s.samples)
    } else {
        (1, virtual_taps)
    };
    // Dilation reaches the half-length of the longest smear.
    let reach = (0.5 * est).ceil() as u32 + 1;
    let span = DILATE_TAPS * (2 * DILATE_TAPS + 2);
    let dilate_step = reach.div_ceil(span).max(1);
    let mask_radius = reach.div_ceil(MASK_SCALE) + 1;
    ObjectPlan {
        estimate_px: est,
        passes,
        taps,
        virtual_taps,
        dilate_step,
        mask_radius,
    }
}

/// GPU state of object blur.
pub struct ObjectBlur {
    velocity_pipeline: wgpu::RenderPipeline,
    velocity_params: wgpu::Buffer,
    velocity_bind: wgpu::BindGroup,
    mask_down: wgpu::RenderPipeline,
    mask_blur: wgpu::RenderPipeline,
    dilate: wgpu::RenderPipeline,
    gather: wgpu::RenderPipeline,
    refine: wgpu::RenderPipeline,
    composite: wgpu::RenderPipeline,
    layouts: Layouts,
    uniforms: UniformPool,
    size: (u32, u32),
    velocity: [wgpu::Texture; 2],
    velocity_views: [wgpu::TextureView; 2],
    mask: [wgpu::Texture; 2],
    mask_views: [wgpu::TextureView; 2],
}

struct Layouts {
    mask_down: wgpu::BindGroupLayout,
    mask_blur: wgpu::BindGroupLayout,
    dilate: wgpu::BindGroupLayout,
    gather: wgpu::BindGroupLayout,
    refine: wgpu::BindGroupLayout,
    composite: wgpu::BindGroupLayout,
}

/// Per-frame inputs of the full-screen passes.
pub struct ObjectInputs<'a> {
    pub depth: &'a wgpu::TextureView,
    pub id: &'a wgpu::TextureView,
    pub near: f32,
}

fn mask_size((w, h): (u32, u32)) -> (u32, u32) {
    (w.div_ceil(MASK_SCALE).max(1), h.div_ceil(MASK_SCALE).max(1))
}

impl ObjectBlur {
    /// `frame_layout` and `object_layout` are the renderer's group 0 (frame uniform at binding
    /// 0) and group 1 (per-object dynamic uniform) layouts, shared with the prepass.
    pub fn new(
        gpu: &Gpu,
        size: (u32, u32),
        frame_layout: &wgpu::BindGroupLayout,
        object_layout: &wgpu::BindGroupLayout,
    ) -> ObjectBlur {
        let d = &gpu.device;
        let module = gpu.shader("post.object_blur", super::OBJECT_WGSL);
        let fs = wgpu::ShaderStages::FRAGMENT;
        let d2 = wgpu::TextureViewDimension::D2;
        let params_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("post.object_blur.velocity"),
            entries: &[layout::uniform(0, fs, false)],
        });
        let velocity_params = util::uniform_buffer(
            gpu,
            "post.object_blur.velocity",
            std::mem::size_of::<VelocityParams>(),
        );
        let velocity_bind = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post.object_blur.velocity"),
            layout: &params_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: velocity_params.as_entire_binding(),
            }],
        });
        let vel_pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("post.object_blur.velocity"),
            bind_group_layouts: &[
                Some(frame_layout),
                Some(object_layout),
                Some(&params_layout),
            ],
            immediate_size: 0,
        });
        let stride = crate::frame::gpu_scene::VERTEX_STRIDE;
        const POS: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![0 => Float32x3];
        const PREV: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![4 => Float32x3];
        let velocity_pipeline = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("post.object_blur.velocity"),
            layout: Some(&vel_pl),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_velocity"),
                compilation_options: Default::default(),
                buffers: &[
                    Some(wgpu::VertexBufferLayout {
                        array_stride: stride,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &POS,
                    }),
                    Some(wgpu::VertexBufferLayout {
                        array_stride: stride,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &PREV,
                    }),
                ],
            },
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            // Reversed z: the visible surface has the greatest depth; the prepass wrote it.
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::GreaterEqual),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_velocity"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: VELOCITY_FORMAT,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        let bgl = |label, entries: &[wgpu::BindGroupLayoutEntry]| {
            d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries,
            })
        };
        let u = layout::uniform(1, fs, false);
        let vel = layout::texture(2, fs, d2, false);
        let mask = layout::texture(3, fs, d2, false);
        let depth = layout::texture(4, fs, d2, false);
        let id = layout::utexture(5, fs);
        let colour = layout::texture(6, fs, d2, false);
        let background = layout::texture(7, fs, d2, false);
        let layer = layout::texture(8, fs, d2, false);
        let layouts = Layouts {
            mask_down: bgl("post.object_blur.mask_down", &[u, vel]),
            mask_blur: bgl("post.object_blur.mask_blur", &[u, mask]),
            dilate: bgl("post.object_blur.dilate", &[u, vel, mask, depth]),
            gather: bgl(
                "post.object_blur.gather",
                &[u, vel, mask, depth, id, colour],
            ),
            refine: bgl(
                "post.object_blur.refine",
                &[u, vel, mask, depth, id, background, layer],
            ),
            composite: bgl("post.object_blur.composite", &[layer]),
        };
        let pl = |l: &wgpu::BindGroupLayout| {
            d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("post.object_blur"),
                bind_group_layouts: &[Some(l)],
                immediate_size: 0,
            })
        };
        let fp = |label, l: &wgpu::BindGroupLayout, entry, format, blend| {
            util::fullscreen_pipeline(gpu, label, &pl(l), &module, entry, format, blend)
        };
        let over = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::Zero,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
        };
        let mask_down = fp(
            "post.object_blur.mask",
            &layouts.mask_down,
            "fs_mask_down",
            MASK_FORMAT,
            None,
        );
        let mask_blur = fp(
            "post.object_blur.mask",
            &layouts.mask_blur,
            "fs_mask_blur",
            MASK_FORMAT,
            None,
        );
        let dilate = fp(
            "post.object_blur.dilate",
            &layouts.dilate,
            "fs_dilate",
            VELOCITY_FORMAT,
            None,
        );
        let gather = fp(
            "post.object_blur.gather",
            &layouts.gather,
            "fs_gather",
            HDR_FORMAT,
            None,
        );
        let refine = fp(
            "post.object_blur.gather",
            &layouts.refine,
            "fs_refine",
            HDR_FORMAT,
            None,
        );
        let composite = fp(
            "post.object_blur.composite",
            &layouts.composite,
            "fs_composite",
            HDR_FORMAT,
            Some(over),
        );
        let uniforms = UniformPool::new(
            gpu,
            "post.object_blur",
            3 + 4 + 2,
            std::mem::size_of::<BlurPassUniform>(),
        );
        let (velocity, velocity_views, mask, mask_views) = Self::targets(gpu, size);
        ObjectBlur {
            velocity_pipeline,
            velocity_params,
            velocity_bind,
            mask_down,
            mask_blur,
            dilate,
            gather,
            refine,
            composite,
            layouts,
            uniforms,
            size,
            velocity,
            velocity_views,
            mask,
            mask_views,
        }
    }

    #[allow(clippy::type_complexity)]
    fn targets(
        gpu: &Gpu,
        size: (u32, u32),
    ) -> (
        [wgpu::Texture; 2],
        [wgpu::TextureView; 2],
        [wgpu::Texture; 2],
        [wgpu::TextureView; 2],
    ) {
        let src = wgpu::TextureUsages::COPY_SRC;
        let velocity = [
            util::render_target(gpu, "post.object_blur.velocity", size, VELOCITY_FORMAT, src),
            util::render_target(gpu, "post.object_blur.dilated", size, VELOCITY_FORMAT, src),
        ];
        let ms = mask_size(size);
        let mask = [
            util::render_target(gpu, "post.object_blur.mask", ms, MASK_FORMAT, src),
            util::render_target(gpu, "post.object_blur.mask_tmp", ms, MASK_FORMAT, src),
        ];
        let velocity_views = [0, 1].map(|i| velocity[i].create_view(&Default::default()));
        let mask_views = [0, 1].map(|i| mask[i].create_view(&Default::default()));
        (velocity, velocity_views, mask, mask_views)
    }

    pub fn resize(&mut self, gpu: &Gpu, size: (u32, u32)) {
        let (velocity, velocity_views, mask, mask_views) = Self::targets(gpu, size);
        self.velocity = velocity;
        self.velocity_views = velocity_views;
        self.mask = mask;
        self.mask_views = mask_views;
        self.size = size;
    }

    /// The velocity target: after [`ObjectBlur::record_dilate`], the dilated velocities
    /// (xy blur vector in uv, z view depth of the moving surface, w instance id).
    pub fn velocity_texture(&self) -> &wgpu::Texture {
        &self.velocity[0]
    }
    pub fn velocity_view(&self) -> &wgpu::TextureView {
        &self.velocity_views[0]
    }
    /// The velocity mask (8× smaller).
    pub fn mask_texture(&self) -> &wgpu::Texture {
        &self.mask[0]
    }

    /// Begin the velocity pass: clears the velocity target, binds the pipeline and group 2.
    /// The caller binds group 0 (frame) and draws each moving object with its group 1 offset
    /// and vertex buffers 0 (current positions) and 1 (previous positions).
    pub fn begin_velocity_pass<'e>(
        &self,
        gpu: &Gpu,
        encoder: &'e mut wgpu::CommandEncoder,
        depth: &wgpu::TextureView,
        shutter: f32,
        s: &ObjectBlurSettings,
    ) -> wgpu::RenderPass<'e> {
        let (w, h) = self.size;
        let p = VelocityParams {
            params: [shutter, s.threshold_px, w as f32, h as f32],
        };
        gpu.queue
            .write_buffer(&self.velocity_params, 0, bytemuck::bytes_of(&p));
        let mut pass = crate::gpu::util::color_depth_pass(
            encoder,
            "post.object_blur.velocity",
            &self.velocity_views[0],
            wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
            depth,
            None,
        );
        pass.set_pipeline(&self.velocity_pipeline);
        pass.set_bind_group(2, &self.velocity_bind, &[]);
        pass
    }

    fn pass_uniform(
        &self,
        a: [f32; 4],
        near: f32,
        max_px: f32,
        composite: bool,
    ) -> BlurPassUniform {
        let (w, h) = self.size;
        BlurPassUniform {
            a,
            b: [near, max_px, if composite { 1.0 } else { 0.0 }, 0.0],
            viewport: [w as f32, h as f32, 1.0 / w as f32, 1.0 / h as f32],
        }
    }

    fn bind(
        &self,
        gpu: &Gpu,
        layout: &wgpu::BindGroupLayout,
        buf: &wgpu::Buffer,
        views: &[(u32, &wgpu::TextureView)],
    ) -> wgpu::BindGroup {
        let mut entries = vec![wgpu::BindGroupEntry {
            binding: 1,
            resource: buf.as_entire_binding(),
        }];
        entries.extend(views.iter().map(|(b, v)| wgpu::BindGroupEntry {
            binding: *b,
            resource: wgpu::BindingResource::TextureView(v),
        }));
        gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post.object_blur"),
            layout,
            entries: &entries,
        })
    }

    /// The velocity mask: 8×8 block maximum of the velocity length, then a separable Gaussian
    /// of `plan.mask_radius` texels. Returns the number of passes recorded.
    pub fn record_mask(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        s: &ObjectBlurSettings,
        plan: &ObjectPlan,
        near: f32,
    ) -> u32 {
        let max_px = s.max_length * self.size.1 as f32;
        let buf = self
            .uniforms
            .write(gpu, 0, &self.pass_uniform([0.0; 4], near, max_px, false));
        let bg = self.bind(
            gpu,
            &self.layouts.mask_down,
            buf,
            &[(2, &self.velocity_views[0])],
        );
        util::fullscreen_pass(
            encoder,
            "post.object_blur.mask",
            &self.mask_views[0],
            &self.mask_down,
            &bg,
        );
        let r = plan.mask_radius as f32;
        for (k, (dir, src, dst)) in [([1.0, 0.0], 0, 1), ([0.0, 1.0], 1, 0)]
            .into_iter()
            .enumerate()
        {
            let buf = self.uniforms.write(
                gpu,
                1 + k,
                &self.pass_uniform([dir[0], dir[1], r, (r * 0.5).max(0.5)], near, max_px, false),
            );
            let bg = self.bind(
                gpu,
                &self.layouts.mask_blur,
                buf,
                &[(3, &self.mask_views[src])],
            );
            util::fullscreen_pass(
                encoder,
                "post.object_blur.mask",
                &self.mask_views[dst],
                &self.mask_blur,
                &bg,
            );
        }
        3
    }

    /// The 4 dilation passes (h, v with the short step, h, v with the long one), ending in
    /// velocity target 0. Returns the number of passes recorded.
    pub fn record_dilate(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        s: &ObjectBlurSettings,
        plan: &ObjectPlan,
        inputs: &ObjectInputs,
    ) -> u32 {
        let max_px = s.max_length * self.size.1 as f32;
        let short = plan.dilate_step as f32;
        let long = short * (2 * DILATE_TAPS + 1) as f32;
        let n = DILATE_TAPS as f32;
        let steps = [
            ([1.0, 0.0], short),
            ([0.0, 1.0], short),
            ([1.0, 0.0], long),
            ([0.0, 1.0], long),
        ];
        for (k, (dir, step)) in steps.into_iter().enumerate() {
            let (src, dst) = if k % 2 == 0 { (0, 1) } else { (1, 0) };
            let buf = self.uniforms.write(
                gpu,
                3 + k,
                &self.pass_uniform([dir[0], dir[1], step, n], inputs.near, max_px, false),
            );
            let bg = self.bind(
                gpu,
                &self.layouts.dilate,
                buf,
                &[
                    (2, &self.velocity_views[src]),
                    (3, &self.mask_views[0]),
                    (4, inputs.depth),
                ],
            );
            util::fullscreen_pass(
                encoder,
                "post.object_blur.dilate",
                &self.velocity_views[dst],
                &self.dilate,
                &bg,
            );
        }
        4
    }

    /// Gather pass `pass` (0 = first, 1 = refine). `colour` is the scene (pass 0) and
    /// `layer` the first pass's layer (pass 1); `background` the scene for pass 1.
    /// With `composite`, the pass writes the smear over the scene; else the premultiplied
    /// layer and its coverage.
    #[allow(clippy::too_many_arguments)]
    pub fn record_gather(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        s: &ObjectBlurSettings,
        plan: &ObjectPlan,
        inputs: &ObjectInputs,
        pass: u32,
        scene: &wgpu::TextureView,
        layer: Option<&wgpu::TextureView>,
        composite: bool,
        dst: &wgpu::TextureView,
    ) {
        let max_px = s.max_length * self.size.1 as f32;
        let u = self.pass_uniform(
            [plan.taps as f32, 0.0, s.jitter, pass as f32],
            inputs.near,
            max_px,
            composite,
        );
        let buf = self.uniforms.write(gpu, 7 + pass as usize, &u);
        let common = [
            (2, &self.velocity_views[0]),
            (3, &self.mask_views[0]),
            (4, inputs.depth),
            (5, inputs.id),
        ];
        let (bg, pipeline) = if pass == 0 {
            let mut v = common.to_vec();
            v.push((6, scene));
            (self.bind(gpu, &self.layouts.gather, buf, &v), &self.gather)
        } else {
            let mut v = common.to_vec();
            v.push((7, scene));
            v.push((
                8,
                layer.expect("the refining pass reads the first pass's layer"),
            ));
            (self.bind(gpu, &self.layouts.refine, buf, &v), &self.refine)
        };
        util::fullscreen_pass(encoder, "post.object_blur.gather", dst, pipeline, &bg);
    }

    /// Blend a premultiplied layer over `dst` (which holds the scene).
    pub fn record_composite(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        layer: &wgpu::TextureView,
        dst: &wgpu::TextureView,
    ) {
        let bg = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post.object_blur.composite"),
            layout: &self.layouts.composite,
            entries: &[wgpu::BindGroupEntry {
                binding: 8,
                resource: wgpu::BindingResource::TextureView(layer),
            }],
        });
        util::fullscreen_pass_load(
            encoder,
            "post.object_blur.composite",
            dst,
            &self.composite,
            &bg,
            wgpu::LoadOp::Load,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Quat, Vec3};

    #[test]
    fn uniform_sizes_match_wgsl() {
        use crate::frame::uniforms::ObjectUniform;
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("post.object_blur", super::super::OBJECT_WGSL).unwrap();
        let checks = [
            ("VelocityParams", rust_layout!(VelocityParams { params })),
            ("BlurPass", rust_layout!(BlurPassUniform { a, b, viewport })),
            (
                "BlurObject",
                rust_layout!(ObjectUniform {
                    model,
                    prev_model,
                    normal_matrix,
                    params
                }),
            ),
        ];
        for (wgsl, rust) in checks {
            if let Err(e) = check_layout(&m, wgsl, rust) {
                panic!("{e}");
            }
        }
    }

    #[test]
    fn motion_bound_bounds_every_vertex() {
        let m =
            Mat4::from_rotation_translation(Quat::from_rotation_y(0.3), Vec3::new(1.0, 2.0, 3.0));
        let p =
            Mat4::from_rotation_translation(Quat::from_rotation_y(0.1), Vec3::new(0.5, 2.0, 3.2));
        let c = Vec3::new(0.5, 0.0, 0.0);
        let r = 2.0;
        let bound = motion_bound(m, p, c, r);
        for i in 0..200 {
            let a = i as f32 * 0.7;
            let x = c + Vec3::new(a.sin() * a.cos(), a.cos(), (a * 1.3).sin()).normalize() * r;
            let d = (m.transform_point3(x) - p.transform_point3(x)).length();
            assert!(d <= bound + 1e-4, "{d} > {bound}");
        }
        assert_eq!(motion_bound(m, m, c, r), 0.0);
        assert_eq!(skin_delta(&[m, p], &[m, p]), 0.0);
        assert!(skin_delta(&[m, p], &[m, m]) > 0.0);
    }

    #[test]
    fn plan_refines_only_long_blurs_and_dilation_reaches_the_half_length() {
        let s = ObjectBlurSettings::default();
        let short = plan(&s, 5.0, 720);
        assert_eq!(short.passes, 1);
        let long = plan(&s, 60.0, 720);
        assert_eq!((long.passes, long.taps, long.virtual_taps), (2, 8, 64));
        let reach = long.dilate_step * DILATE_TAPS * (2 * DILATE_TAPS + 2);
        assert!(reach as f32 >= 0.5 * long.estimate_px);
        let clamped = plan(&s, 1e6, 720);
        assert!((clamped.estimate_px - s.max_length * 720.0).abs() < 1e-3);
        let single = plan(
            &ObjectBlurSettings {
                iterative: false,
                ..s
            },
            60.0,
            720,
        );
        assert_eq!((single.passes, single.taps), (1, 64));
    }
}
