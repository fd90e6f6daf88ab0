//! `water.reflection`: when the update tricks ask for it, the scene again from the camera
//! mirrored in the water plane, at reduced resolution, with the seed's draw-call cuts
//! ("Reflections added about 1500 drawcalls … final average of 300"), then the sky and the
//! vertical blur (`Reflection::record_blur`).
//!
//! Cuts, per drawable: first-person objects, objects merged into a static batch (the batch is
//! drawn instead), objects hidden from the reflection, objects entirely below the clip plane,
//! objects whose part above the water is smaller than `reflection_min_size` of the screen
//! height, objects outside the mirrored frustum, and objects whose mirror image falls where
//! no water was visible a frame or two ago (the visibility tile mask).

use super::reflection::{self as wr, Reflection};
use super::{Water, WaterSettings};
use crate::camera::{self, Frustum};
use crate::frame::uniforms::FrameUniform;
use crate::frame::{FrameContext, FrameStats, MirrorView, Recorder, View, names};
use crate::gpu::Gpu;
use crate::scene::InReflection;
use crate::scene_pass::transparent::TransparentPass;
use crate::scene_pass::{SceneShader, Variant, hdr_target};
use crate::sky::SkyPass;
use glam::Vec3;

pub struct ReflectionPass {
    /// `fs_base` (sun, ambient, the first `REFLECTION_LIGHTS` lights, no frost), depth-tested and written,
    /// front faces clockwise (the mirror flips winding).
    pipelines: [wgpu::RenderPipeline; 2],
    /// The same with the alpha test of `blend = "mask"` materials (no prepass runs here).
    masked: Option<[wgpu::RenderPipeline; 2]>,
    /// Frame group 0 and the sky's group over the mirrored camera's uniform.
    frame_bind: wgpu::BindGroup,
    sky_bind: wgpu::BindGroup,
}

impl ReflectionPass {
    pub fn new(
        gpu: &Gpu,
        shader: &SceneShader,
        frame_bind: wgpu::BindGroup,
        sky_bind: wgpu::BindGroup,
        any_mask: bool,
    ) -> ReflectionPass {
        let targets = hdr_target();
        let variant = Variant::opaque(
            names::WATER_REFLECTION,
            "fs_base",
            &targets,
            (true, wgpu::CompareFunction::Greater),
            false,
            true,
        );
        let pipelines = shader.pipelines(gpu, &variant);
        // Made only for scenes with cut-out materials (each pipeline costs a CPU rasteriser
        // a shader compile).
        let masked = any_mask.then(|| {
            shader.pipelines(
                gpu,
                &Variant {
                    label: "water.reflection.mask",
                    mask: true,
                    ..variant
                },
            )
        });
        ReflectionPass {
            pipelines,
            masked,
            frame_bind,
            sky_bind,
        }
    }

    /// Record the reflection when the frame context has a mirrored camera.
    pub fn record(
        &self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        (refl, ws): (&Reflection, &WaterSettings),
        sky: &SkyPass,
        transparent: Option<&TransparentPass>,
    ) -> bool {
        let Some(mirror) = &ctx.mirror else {
            return false;
        };
        let g = ctx.gpu_scene;
        rec.scope(names::WATER_REFLECTION, |enc, stats, _| {
            {
                let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some(names::WATER_REFLECTION),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: refl.color_view(),
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                        view: refl.depth_view(),
                        depth_ops: Some(wgpu::Operations {
                            load: wgpu::LoadOp::Clear(0.0),
                            store: wgpu::StoreOp::Discard,
                        }),
                        stencil_ops: None,
                    }),
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_bind_group(0, &self.frame_bind, &[]);
                pass.set_bind_group(3, &g.batch_bind, &[ctx.reflection_batch()]);
                let mut skipped = 0;
                for di in 0..ctx.draws.len() {
                    if ctx.draws[di].blended {
                        continue;
                    }
                    if cut(ctx, mirror, refl, ws, di) {
                        skipped += 1;
                        continue;
                    }
                    let m = &g.materials[g.drawables[di].material];
                    let pipes = match (&self.masked, m.blend) {
                        (Some(masked), crate::scene::Blend::Mask) => masked,
                        _ => &self.pipelines,
                    };
                    pass.set_pipeline(&pipes[m.double_sided as usize]);
                    pass.set_bind_group(2, &m.bind_group, &[]);
                    g.draw(&mut pass, di, stats, names::WATER_REFLECTION);
                }
                stats.counter("reflection_skipped_objects", skipped as f64);
                sky.draw_background(&mut pass, &self.sky_bind);
                stats.draw(names::WATER_REFLECTION, 1);
                if let Some(t) = transparent {
                    // The sky's draw bound its own group 0.
                    pass.set_bind_group(0, &self.frame_bind, &[]);
                    pass.set_bind_group(3, &g.batch_bind, &[ctx.reflection_batch()]);
                    let keep = |di| !cut(ctx, mirror, refl, ws, di);
                    t.draw_mirrored(&mut pass, ctx, mirror, keep, stats);
                }
            }
            refl.record_blur(ctx.gpu, enc, ws.reflection_blur);
            stats.draw(names::WATER_REFLECTION, 1);
            stats.ran(names::WATER_REFLECTION);
        });
        true
    }
}

/// Whether the reflection leaves drawable `di` out (see the module's list of cuts).
fn cut(
    ctx: &FrameContext,
    mirror: &MirrorView,
    refl: &Reflection,
    ws: &WaterSettings,
    di: usize,
) -> bool {
    let st = &ctx.draws[di];
    let dr = &ctx.gpu_scene.drawables[di];
    let level = ctx.scene.sea.level;
    // Projected radius as a fraction of the screen height: (r / d) / (2 tan(fov / 2)).
    let k = 0.5 / (ctx.view.fov_y_deg.to_radians() * 0.5).tan();
    let bottom = level - ws.reflection_clip_offset;
    // Only the part above the clip plane is drawn: size it by that cap's height.
    let above = (st.radius.min(st.center.y + st.radius - bottom)).max(0.0);
    let tiny = above / st.center.distance(mirror.position).max(1e-3) * k < ws.reflection_min_size;
    // Its mirror image must land where water was visible (a frame or two ago; the rectangle
    // grows by the bump distortion and a tile for the camera's motion).
    let unseen = || {
        let Some(mask) = refl.mask() else {
            return false;
        };
        let Some((lo, hi)) =
            wr::mirrored_sphere_rect(ctx.view.view_proj, st.center, st.radius, level)
        else {
            return false;
        };
        let pad = glam::Vec2::splat(ws.reflection_distortion)
            + glam::Vec2::new(1.0 / mask.tiles.0 as f32, 1.0 / mask.tiles.1 as f32);
        !mask.any_in(lo - pad, hi + pad)
    };
    dr.first_person
        || dr.batched
        || st.in_reflection == InReflection::Hidden
        || st.center.y + st.radius < bottom
        || tiny
        || !mirror.frustum.intersects_sphere(st.center, st.radius)
        || unseen()
}

/// The update tricks, before anything else of the frame: size the reflection for the screen,
/// deliver finished occlusion readbacks, and decide whether to re-render it now. Returns
/// (update now, a reflection is available to sample this frame).
#[allow(clippy::too_many_arguments)]
pub fn decide(
    gpu: &Gpu,
    water: &Water,
    refl: &mut Reflection,
    screen: (u32, u32),
    time: f32,
    frames_rendered: u64,
    camera: (Vec3, Vec3),
    sea_level: f32,
    stats: &mut FrameStats,
) -> (bool, bool) {
    let ws = &water.settings;
    refl.ensure_size(
        gpu,
        Reflection::size_for(screen, ws.reflection_scale),
        crate::gpu::formats::HDR_FORMAT,
        crate::gpu::formats::DEPTH_FORMAT,
    );
    // Deliver finished occlusion readbacks (never waits).
    let _ = gpu.device.poll(wgpu::PollType::Poll);
    let ratio = refl.water_ratio(screen.0 as u64 * screen.1 as u64);
    let (cam_pos, cam_fwd) = camera;
    let mut update = false;
    let mut available = false;
    if ws.reflection && cam_pos.y > sea_level {
        update = ws
            .reflection_policy()
            .decide(
                refl.last.as_ref(),
                time,
                frames_rendered,
                cam_pos,
                cam_fwd,
                ratio,
            )
            .is_some();
        available = update || refl.last.is_some();
    } else {
        // Switched off or under water: the next reflection starts afresh.
        refl.last = None;
    }
    stats.counter("reflection_updates", if update { 1.0 } else { 0.0 });
    (update, available)
}

/// The reflected camera's frame uniform (mirrored view, oblique near plane at the water),
/// written to the reflection's buffer; the update is remembered for the tricks.
#[allow(clippy::too_many_arguments)]
pub fn mirror_frame(
    gpu: &Gpu,
    refl: &mut Reflection,
    ws: &WaterSettings,
    main: &FrameUniform,
    view: &View,
    sea_level: f32,
    (time, dt): (f32, f32),
    frames_rendered: u64,
) -> MirrorView {
    let rview = wr::mirror_view(view.view, sea_level);
    let clip = glam::Vec4::new(0.0, 1.0, 0.0, -(sea_level - ws.reflection_clip_offset));
    let (rw, rh) = refl.size();
    let raspect = rw as f32 / rh as f32;
    let plain = camera::projection(view.fov_y_deg, raspect, view.near);
    let rproj = wr::oblique_projection(
        plain,
        wr::plane_to_view(rview, clip),
        view.fov_y_deg,
        raspect,
    );
    let rvp = rproj * rview;
    let rcam = wr::mirror(sea_level).transform_point3(view.position);
    let mut ru = *main;
    ru.view = rview.to_cols_array_2d();
    ru.proj = rproj.to_cols_array_2d();
    ru.view_proj = rvp.to_cols_array_2d();
    // Full-screen passes (the sky) rebuild rays from this: the plain projection's, as the
    // oblique one's far plane is no longer at infinity.
    ru.inv_view_proj = (plain * rview).inverse().to_cols_array_2d();
    ru.prev_view_proj = ru.view_proj;
    ru.camera_pos = [rcam.x, rcam.y, rcam.z, time];
    ru.prev_camera_pos = [rcam.x, rcam.y, rcam.z, dt];
    ru.viewport = [rw as f32, rh as f32, 1.0 / rw as f32, 1.0 / rh as f32];
    gpu.queue
        .write_buffer(&refl.frame_buf, 0, bytemuck::bytes_of(&ru));
    refl.last = Some(wr::LastUpdate {
        time,
        frame: frames_rendered,
        position: view.position,
        forward: view.forward,
    });
    MirrorView {
        frustum: Frustum::from_matrix(rvp),
        position: rcam,
    }
}
