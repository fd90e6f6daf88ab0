//! Camera motion blur: the effective previous camera, the CPU plan (skip, pass and tap
//! counts), and the GPU passes (velocity + mask, iterative gather). See the module docs of
//! [`super`] for the technique.

use super::{CameraBlurSettings, MAX_TAPS, UniformPool};
use crate::gpu::Gpu;
use crate::gpu::util::{self, layout};
use glam::{Mat4, Quat, Vec3};

/// Format of the per-pixel blur vector + mask target.
pub const VELOCITY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// Keep in sync with `CameraBlurUniform` in camera_blur.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct CameraBlurUniform {
    pub reproj: [[f32; 4]; 4],
    pub mask: [f32; 4],
    pub view: [f32; 4],
    pub pass_: [f32; 4],
    pub viewport: [f32; 4],
}

/// The camera's world transform as (rotation, position), from a view matrix.
fn camera_frame(view: Mat4) -> (Quat, Vec3) {
    let (_, r, t) = view.inverse().to_scale_rotation_translation();
    (r, t)
}

/// The seed's "lerp between previous/current transformation by a shutter speed ratio": the
/// camera `shutter` of the way from the current pose back to the previous one (rotation
/// slerped, position lerped). Returns the effective previous view matrix.
pub fn effective_previous_view(view: Mat4, prev_view: Mat4, shutter: f32) -> Mat4 {
    if shutter <= 0.0 {
        return view;
    }
    let (r, t) = camera_frame(view);
    let (pr, pt) = camera_frame(prev_view);
    // Slerp along the short arc.
    let pr = if r.dot(pr) < 0.0 { -pr } else { pr };
    let q = r.slerp(pr, shutter).normalize();
    let p = t.lerp(pt, shutter);
    Mat4::from_rotation_translation(q, p).inverse()
}

/// Upper estimate of the screen motion (pixels) between views `view` and `other` of a static
/// point at view depth `depth` or farther: the rotation angle times the focal length (grown
/// toward the image corner, where a turn moves pixels most) plus the translation over
/// `depth`. `proj` is the projection, `height` the image height in pixels.
pub fn motion_px(view: Mat4, other: Mat4, proj: Mat4, height: f32, depth: f32) -> f32 {
    // Focal length in pixels and the widest field angle (image corner).
    let f_px = proj.y_axis.y * height * 0.5;
    let tan2 = (1.0 / proj.x_axis.x).powi(2) + (1.0 / proj.y_axis.y).powi(2);
    let (r, t) = camera_frame(view);
    let (pr, pt) = camera_frame(other);
    let est_rot = r.angle_between(pr) * f_px * (1.0 + tan2);
    let est_trans = (t - pt).length() * f_px * (1.0 + tan2.sqrt()) / depth.max(1e-4);
    est_rot + est_trans
}

/// What camera blur does this frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraPlan {
    /// Previous-camera clip from current (ndc, depth): effective previous VP × inverse VP.
    pub reproj: Mat4,
    /// Estimated longest blur, pixels (clamped to the maximum length).
    pub estimate_px: f32,
    /// Gather passes and taps per pass.
    pub passes: u32,
    pub taps: u32,
    /// Virtual taps: taps^passes (iterative) or taps (single pass).
    pub virtual_taps: u32,
}

/// Passes needed for a blur of `len_px` at one virtual tap per pixel with `taps` per pass.
pub fn passes_for(len_px: f32, taps: u32, max_passes: u32) -> u32 {
    let mut p = 1;
    let mut covered = taps as f32;
    while covered < len_px && p < max_passes {
        p += 1;
        covered *= taps as f32;
    }
    p
}

/// Decide whether camera blur runs and how: `None` when the camera did not move (the
/// effective previous view equals the current one) or its estimated blur is under
/// `skip_below_px`. When it runs, the plan's passes also cover the water's own motion,
/// `water_px` (the longest blur it can make, [`super::effect::water_px`]; 0 without water).
/// The water alone never starts it: with a still camera the water's motion blur moved frames
/// away from `--motion-reference` (docs/QUALITY.md, "The water's own motion"). `proj` is the
/// current projection, `near` the camera near plane.
pub fn plan(
    s: &CameraBlurSettings,
    view: Mat4,
    prev_view: Mat4,
    proj: Mat4,
    near: f32,
    size: (u32, u32),
    water_px: f32,
) -> Option<CameraPlan> {
    if !s.enabled || s.shutter <= 0.0 {
        return None;
    }
    let eff = effective_previous_view(view, prev_view, s.shutter);
    let h = size.1 as f32;
    let max_px = s.max_length * h;
    if eff == view {
        return None;
    }
    // Translation at the nearest depth that gets (half) blur.
    let d_min = (s.near_mask + 0.5 * s.mask_ramp).max(near * 2.0).max(1e-3);
    let camera_px = motion_px(view, eff, proj, h, d_min).min(max_px);
    if !camera_px.is_finite() || camera_px < s.skip_below_px {
        return None;
    }
    let estimate_px = camera_px.max(water_px.max(0.0)).min(max_px);
    let vp = proj * view;
    let reproj = proj * eff * vp.inverse();
    let passes = passes_for(estimate_px, s.samples, s.max_passes);
    let virtual_taps = s.samples.pow(passes).min(MAX_TAPS);
    let (passes, taps) = if s.iterative {
        (passes, s.samples)
    } else {
        (1, virtual_taps)
    };
    Some(CameraPlan {
        reproj,
        estimate_px,
        passes,
        taps,
        virtual_taps,
    })
}

/// GPU state of camera blur.
pub struct CameraBlur {
    velocity_pipeline: wgpu::RenderPipeline,
    gather_pipeline: wgpu::RenderPipeline,
    velocity_layout: wgpu::BindGroupLayout,
    gather_layout: wgpu::BindGroupLayout,
    uniforms: UniformPool,
    /// Stand-in for the object velocity target when object blur does not run.
    no_objects: wgpu::TextureView,
    velocity: wgpu::Texture,
    velocity_view: wgpu::TextureView,
    size: (u32, u32),
}

impl CameraBlur {
    pub fn new(gpu: &Gpu, size: (u32, u32)) -> CameraBlur {
        let d = &gpu.device;
        let module = gpu.shader("post.camera_blur", super::CAMERA_WGSL);
        let fs = wgpu::ShaderStages::FRAGMENT;
        let d2 = wgpu::TextureViewDimension::D2;
        let velocity_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("post.camera_blur.velocity"),
            entries: &[
                layout::storage(0, fs, true),
                layout::texture(1, fs, d2, false),
                layout::texture(2, fs, d2, false),
                layout::texture(5, fs, d2, false),
            ],
        });
        let gather_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("post.camera_blur.gather"),
            entries: &[
                layout::storage(0, fs, true),
                layout::texture(3, fs, d2, false),
                layout::texture(4, fs, d2, false),
            ],
        });
        let pl = |l: &wgpu::BindGroupLayout| {
            d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("post.camera_blur"),
                bind_group_layouts: &[Some(l)],
                immediate_size: 0,
            })
        };
        let velocity_pipeline = util::fullscreen_pipeline(
            gpu,
            "post.camera_blur.velocity",
            &pl(&velocity_layout),
            &module,
            "fs_velocity",
            VELOCITY_FORMAT,
            None,
        );
        let gather_pipeline = util::fullscreen_pipeline(
            gpu,
            "post.camera_blur.gather",
            &pl(&gather_layout),
            &module,
            "fs_gather",
            crate::gpu::formats::HDR_FORMAT,
            None,
        );
        let uniforms = UniformPool::storage(
            gpu,
            "post.camera_blur",
            4,
            std::mem::size_of::<CameraBlurUniform>(),
        );
        let no_objects = util::solid_texture(
            gpu,
            "post.camera_blur.no_objects",
            [0; 4],
            wgpu::TextureFormat::Rgba16Float,
        );
        let velocity = util::render_target(
            gpu,
            "post.camera_blur.velocity",
            size,
            VELOCITY_FORMAT,
            wgpu::TextureUsages::COPY_SRC,
        );
        let velocity_view = velocity.create_view(&Default::default());
        CameraBlur {
            velocity_pipeline,
            gather_pipeline,
            velocity_layout,
            gather_layout,
            uniforms,
            no_objects,
            velocity,
            velocity_view,
            size,
        }
    }

    pub fn resize(&mut self, gpu: &Gpu, size: (u32, u32)) {
        self.velocity = util::render_target(
            gpu,
            "post.camera_blur.velocity",
            size,
            VELOCITY_FORMAT,
            wgpu::TextureUsages::COPY_SRC,
        );
        self.velocity_view = self.velocity.create_view(&Default::default());
        self.size = size;
    }

    /// The per-pixel blur vector (xy, uv units), pull mask (z) and view depth (w) of the last
    /// frame that ran camera blur (for tests and debugging).
    pub fn velocity_texture(&self) -> &wgpu::Texture {
        &self.velocity
    }

    fn uniform(
        &self,
        s: &CameraBlurSettings,
        plan: &CameraPlan,
        near: f32,
        objects: bool,
        pass: u32,
    ) -> CameraBlurUniform {
        let (w, h) = self.size;
        let span = if plan.passes > 1 {
            1.0 / (plan.taps as f32).powi(pass as i32)
        } else {
            1.0
        };
        CameraBlurUniform {
            reproj: plan.reproj.to_cols_array_2d(),
            mask: [
                s.near_mask,
                s.mask_ramp,
                s.rotation_override,
                s.max_length * h as f32,
            ],
            view: [near, if objects { 1.0 } else { 0.0 }, s.jitter, 0.0],
            pass_: [span, plan.taps as f32, pass as f32, 0.0],
            viewport: [w as f32, h as f32, 1.0 / w as f32, 1.0 / h as f32],
        }
    }

    /// Record the velocity + mask pass. `object_velocity` is object blur's velocity target
    /// when object blur runs this frame (its `w` marks moving objects).
    #[allow(clippy::too_many_arguments)]
    pub fn record_velocity(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        s: &CameraBlurSettings,
        plan: &CameraPlan,
        near: f32,
        depth: &wgpu::TextureView,
        object_velocity: Option<&wgpu::TextureView>,
        water_motion: Option<&wgpu::TextureView>,
    ) {
        let mut u = self.uniform(s, plan, near, object_velocity.is_some(), 0);
        u.view[3] = if water_motion.is_some() {
            s.shutter
        } else {
            0.0
        };
        let buf = self.uniforms.write(gpu, 0, &u);
        let bg = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post.camera_blur.velocity"),
            layout: &self.velocity_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(depth),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(
                        object_velocity.unwrap_or(&self.no_objects),
                    ),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: wgpu::BindingResource::TextureView(
                        water_motion.unwrap_or(&self.no_objects),
                    ),
                },
            ],
        });
        util::fullscreen_pass(
            encoder,
            "post.camera_blur.velocity",
            &self.velocity_view,
            &self.velocity_pipeline,
            &bg,
        );
    }

    /// Record gather pass `pass` (0-based) from `src` into `dst`.
    #[allow(clippy::too_many_arguments)]
    pub fn record_gather(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        s: &CameraBlurSettings,
        plan: &CameraPlan,
        near: f32,
        pass: u32,
        src: &wgpu::TextureView,
        dst: &wgpu::TextureView,
    ) {
        let v = &self.velocity_view;
        self.record_gather_with(gpu, encoder, s, plan, near, pass, v, src, dst);
    }

    /// [`CameraBlur::record_gather`] with `velocity` (blur vector in uv in xy, pull mask in
    /// z, as the velocity pass writes) in place of the velocity pass's target: for tests,
    /// which compare the gather with its CPU twin on chosen vectors
    /// ([`super::cpu::camera_gather_pass`]). The renderer size must match `src`'s.
    #[allow(clippy::too_many_arguments)]
    pub fn record_gather_with(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        s: &CameraBlurSettings,
        plan: &CameraPlan,
        near: f32,
        pass: u32,
        velocity: &wgpu::TextureView,
        src: &wgpu::TextureView,
        dst: &wgpu::TextureView,
    ) {
        let u = self.uniform(s, plan, near, false, pass);
        let buf = self.uniforms.write(gpu, 1 + pass as usize, &u);
        let bg = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post.camera_blur.gather"),
            layout: &self.gather_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(velocity),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::TextureView(src),
                },
            ],
        });
        util::fullscreen_pass(
            encoder,
            "post.camera_blur.gather",
            dst,
            &self.gather_pipeline,
            &bg,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::projection;

    fn pose(pos: Vec3, target: Vec3) -> Mat4 {
        crate::scene::CameraPose {
            position: pos,
            target,
            roll: 0.0,
        }
        .view()
    }

    #[test]
    fn uniform_size_matches_wgsl() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("post.camera_blur", super::super::CAMERA_WGSL).unwrap();
        let rust = rust_layout!(CameraBlurUniform {
            reproj,
            mask,
            view,
            pass_,
            viewport
        });
        if let Err(e) = check_layout(&m, "CameraBlurUniform", rust) {
            panic!("{e}");
        }
    }

    #[test]
    fn effective_previous_interpolates() {
        let a = pose(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 1.0, -10.0));
        let b = pose(Vec3::new(2.0, 1.0, 0.0), Vec3::new(2.0, 1.0, -10.0));
        let e = effective_previous_view(a, b, 0.5);
        let p = e.inverse().w_axis.truncate();
        assert!((p - Vec3::new(1.0, 1.0, 0.0)).length() < 1e-4, "{p}");
        assert_eq!(effective_previous_view(a, b, 0.0), a);
        let full = effective_previous_view(a, b, 1.0);
        assert!((full.inverse().w_axis.truncate() - Vec3::new(2.0, 1.0, 0.0)).length() < 1e-4);
    }

    #[test]
    fn plan_skips_a_still_camera_and_scales_passes_with_speed() {
        let s = CameraBlurSettings::default();
        let proj = projection(60.0, 16.0 / 9.0, 0.1);
        let v = pose(Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.0, 2.0, -10.0));
        assert!(plan(&s, v, v, proj, 0.1, (1280, 720), 0.0).is_none());
        // Yaw by a small, a medium and a large angle.
        let yaw = |deg: f32| {
            let d = Vec3::new(deg.to_radians().sin(), 0.0, -deg.to_radians().cos());
            pose(
                Vec3::new(0.0, 2.0, 0.0),
                Vec3::new(0.0, 2.0, 0.0) + d * 10.0,
            )
        };
        let tiny = plan(&s, v, yaw(0.001), proj, 0.1, (1280, 720), 0.0);
        assert!(tiny.is_none(), "{tiny:?}");
        let small = plan(&s, v, yaw(0.3), proj, 0.1, (1280, 720), 0.0).unwrap();
        // The water's own motion never starts the blur, but when the camera's does, the
        // passes cover the water's longer one too.
        assert!(plan(&s, v, v, proj, 0.1, (1280, 720), 100.0).is_none());
        assert!(plan(&s, v, yaw(0.001), proj, 0.1, (1280, 720), 100.0).is_none());
        let with_water = plan(&s, v, yaw(0.3), proj, 0.1, (1280, 720), 100.0).unwrap();
        assert_eq!(with_water.passes, 3, "{with_water:?}");
        assert!(
            (with_water.estimate_px - 100.0).abs() < 1e-3,
            "{with_water:?}"
        );
        let medium = plan(&s, v, yaw(3.0), proj, 0.1, (1280, 720), 0.0).unwrap();
        let large = plan(&s, v, yaw(20.0), proj, 0.1, (1280, 720), 0.0).unwrap();
        assert_eq!(small.passes, 1, "{small:?}");
        assert_eq!(medium.passes, 2, "{medium:?}");
        assert_eq!(large.passes, 3, "{large:?}");
        assert!(large.estimate_px <= s.max_length * 720.0 + 1e-3);
        let clamped = plan(&s, v, yaw(80.0), proj, 0.1, (1280, 720), 0.0).unwrap();
        assert!(
            (clamped.estimate_px - s.max_length * 720.0).abs() < 1e-3,
            "{clamped:?}"
        );
        let single = plan(
            &CameraBlurSettings {
                iterative: false,
                ..s
            },
            v,
            yaw(20.0),
            proj,
            0.1,
            (1280, 720),
            0.0,
        )
        .unwrap();
        assert_eq!(
            (single.passes, single.taps, single.virtual_taps),
            (1, 512, 512)
        );
    }

    #[test]
    fn reprojection_of_the_sky_is_rotation_only() {
        let proj = projection(60.0, 1.0, 0.1);
        let v = pose(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0));
        // Translate only: a point at infinity (depth 0) does not move.
        let moved = pose(Vec3::new(5.0, 0.0, 0.0), Vec3::new(5.0, 0.0, -1.0));
        let s = CameraBlurSettings {
            shutter: 1.0,
            ..Default::default()
        };
        let p = plan(&s, v, moved, proj, 0.1, (256, 256), 0.0).unwrap();
        let c = p.reproj * glam::Vec4::new(0.3, -0.2, 0.0, 1.0);
        assert!(
            (c.x / c.w - 0.3).abs() < 1e-4 && (c.y / c.w + 0.2).abs() < 1e-4,
            "{c}"
        );
        // A near point (depth = near / distance) moves.
        let c = p.reproj * glam::Vec4::new(0.3, -0.2, 0.1 / 10.0, 1.0);
        assert!((c.x / c.w - 0.3).abs() > 0.1, "{c}");
    }
}
