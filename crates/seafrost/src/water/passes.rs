//! The water as one effect of the frame: the simulation step and the planar reflection's
//! update decision (prepare), then its passes in order — `water.reflection` (when due),
//! `water.refraction_copy` (depth, before caustics), `water.caustics`,
//! `water.refraction_copy` (colour), `water.surface` (inside the occlusion query of the
//! update tricks) and `water.visibility` (the tile mask for the next reflections' culling).

use super::reflection::Reflection;
use super::reflection_pass::{self, ReflectionPass};
use super::{Water, WaterSettings};
use crate::frame::uniforms::FrameUniform;
use crate::frame::{FrameContext, FrameStats, MirrorView, Recorder, Targets, View, names};
use crate::gpu::Gpu;
use crate::gpu::formats::HDR_FORMAT;
use crate::gpu::util;
use crate::scene_pass::transparent::TransparentPass;
use crate::sky::SkyPass;
use glam::Vec3;

pub struct WaterEffect {
    pub water: Water,
    /// The planar reflection: its targets, blur, occlusion query and visibility mask.
    pub reflection: Reflection,
    pub reflection_pass: ReflectionPass,
    /// The reflection is re-rendered this frame (set by [`WaterEffect::prepare`]).
    update: bool,
}

impl WaterEffect {
    pub fn new(water: Water, reflection: Reflection, reflection_pass: ReflectionPass) -> Self {
        WaterEffect {
            water,
            reflection,
            reflection_pass,
            update: false,
        }
    }

    /// Before the objects are placed (floating ones sample the water), after the live settings
    /// were applied (`Water::set_live_settings`, by the frame's prepare step before the
    /// bodies'): decide the reflection's update, step the simulation and size the refraction
    /// copies.
    #[allow(clippy::too_many_arguments)]
    pub fn prepare(
        &mut self,
        gpu: &Gpu,
        settings: &WaterSettings,
        targets: &Targets,
        (time, dt): (f32, f32),
        frames_rendered: u64,
        camera: (Vec3, Vec3),
        sea_level: f32,
        stats: &mut FrameStats,
    ) {
        let size = targets.size;
        let (update, available) = reflection_pass::decide(
            gpu,
            &self.water,
            &mut self.reflection,
            size,
            time,
            frames_rendered,
            camera,
            sea_level,
            stats,
        );
        self.update = update;
        let (refl_view, refl_size) = (self.reflection.view(), self.reflection.size());
        // The water's own clock (`time_scale`; 0 holds the waves).
        let k = settings.time_scale;
        self.water.prepare(
            gpu,
            time * k,
            dt * k,
            sea_level,
            camera.0,
            camera.1,
            available,
            refl_size,
        );
        self.water.ensure_size(
            gpu,
            size,
            HDR_FORMAT,
            &targets.depth_view,
            refl_view,
            refl_size,
            &targets.normal_view,
        );
    }

    /// After the main frame uniform: the mirrored camera's, when the reflection updates.
    pub fn mirror(
        &mut self,
        gpu: &Gpu,
        main: &FrameUniform,
        view: &View,
        sea_level: f32,
        time_dt: (f32, f32),
        frames_rendered: u64,
    ) -> Option<MirrorView> {
        if !self.update {
            return None;
        }
        Some(reflection_pass::mirror_frame(
            gpu,
            &mut self.reflection,
            &self.water.settings,
            main,
            view,
            sea_level,
            time_dt,
            frames_rendered,
        ))
    }

    /// Before recording: whether this frame measures the water's visible pixels.
    pub fn begin_frame(&mut self) {
        self.reflection.begin_occlusion();
    }

    /// After submitting: start the asynchronous readbacks.
    pub fn after_submit(&mut self) {
        self.reflection.after_submit();
    }

    /// `water.reflection`.
    pub fn record_reflection(
        &self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        sky: &SkyPass,
        transparent: Option<&TransparentPass>,
    ) -> bool {
        self.reflection_pass.record(
            ctx,
            rec,
            (&self.reflection, &self.water.settings),
            sky,
            transparent,
        )
    }

    /// `water.refraction_copy` (depth), `water.caustics`, `water.refraction_copy` (colour),
    /// `water.surface`.
    pub fn record_surface(&self, ctx: &FrameContext, rec: &mut Recorder) -> bool {
        let water = &self.water;
        let frame_bind = ctx.gpu_scene.frame_bind();
        rec.scope(names::WATER_REFRACTION_COPY, |enc, _, _| {
            water.record_depth_copy(enc)
        });
        rec.scope(names::WATER_CAUSTICS, |enc, stats, tg| {
            if water.record_caustics(enc, frame_bind, tg.hdr_current()) {
                stats.draw(names::WATER_CAUSTICS, 1);
            }
        });
        rec.scope(names::WATER_SWASH, |enc, stats, tg| {
            if water.swash.record(enc, frame_bind, tg.hdr_current()) {
                stats.draw(names::WATER_SWASH, 1);
                stats.ran(names::WATER_SWASH);
            }
        });
        rec.scope(names::WATER_REFRACTION_COPY, |enc, stats, tg| {
            let hdr = tg.current(crate::frame::Slot::Hdr).expect("hdr").0;
            water.record_refraction_copy(enc, hdr);
            stats.ran(names::WATER_REFRACTION_COPY);
        });
        let refl = &self.reflection;
        rec.scope(names::WATER_SURFACE, |enc, stats, tg| {
            let query = refl.query_set();
            let Some(motion) = water.motion_view() else {
                return;
            };
            // The colour, and the surface's own motion (cleared: 0 where no water is drawn).
            let colors = [
                (tg.hdr_current(), wgpu::LoadOp::Load),
                (motion, wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT)),
            ];
            let mut pass =
                util::colors_depth_pass(enc, names::WATER_SURFACE, &colors, &tg.depth_view, query);
            // The water's visible pixels, for the reflection's update tricks.
            if query.is_some() {
                pass.begin_occlusion_query(0);
            }
            let tris = water.draw_surface(&mut pass, frame_bind);
            if query.is_some() {
                pass.end_occlusion_query();
            }
            drop(pass);
            refl.resolve_occlusion(enc);
            stats.draw(names::WATER_SURFACE, tris);
        });
        true
    }

    /// `water.visibility`: where the water is visible (the reflection's draw cuts use it a
    /// frame or two later).
    pub fn record_visibility(&mut self, ctx: &FrameContext, rec: &mut Recorder) -> bool {
        let Some(before) = self.water.depth_copy_view() else {
            return false;
        };
        let refl = &mut self.reflection;
        rec.scope(names::WATER_VISIBILITY, |enc, stats, tg| {
            refl.record_visibility(ctx.gpu, enc, &tg.depth_view, before, ctx.size);
            stats.ran(names::WATER_VISIBILITY);
        });
        true
    }
}
