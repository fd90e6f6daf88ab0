//! The renderer: it owns the scene on the GPU, the targets and the effects, and renders a
//! frame in two steps — [`prepare`] computes the frame context once, then the
//! [schedule] records every pass in order into one command buffer.

use super::effects::Effects;
use super::prepare;
use super::schedule::{self, Node};
use super::settings::RenderSettings;
use crate::frame::{
    CustomPass, FrameContext, FrameResources, FrameStats, PassIo, Recorder, SceneGpu, Slot,
    Targets, names,
};
use crate::gpu::{Gpu, GpuError};
use crate::post::motion_blur::{MotionBlur, reference::Accumulator};
use crate::scene::Scene;
use crate::scene_pass::{ScenePass, SceneShader};
use std::time::Instant;

pub use crate::frame::FrameInput;
pub use crate::gpu::formats::{
    DEPTH_FORMAT, HDR_FORMAT, ID_FORMAT, LDR_FORMAT, NORMAL_FORMAT, OUTPUT_FORMAT, VELOCITY_FORMAT,
};
pub use crate::post::exposure::ev100_to_exposure;

/// Errors while setting up or rendering.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("image size {0}x{1} is out of range (1..={2} per side)")]
    Size(u32, u32, u32),
    #[error("invalid settings: {0}")]
    Settings(String),
    #[error("no pass named '{0}' in the frame's schedule (see render::schedule::FRAME)")]
    UnknownPass(String),
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    #[error(transparent)]
    Gpu(#[from] GpuError),
}

pub struct Renderer {
    pub settings: RenderSettings,
    targets: Targets,
    gpu_scene: SceneGpu,
    effects: Effects,
    frost: crate::frozen::FrostGpu,
    /// Passes inserted from outside the crate: (index of the node they follow, pass).
    custom: Vec<(usize, Box<dyn CustomPass>)>,
    profiler: wgpu_profiler::GpuProfiler,
    /// Statistics of the last rendered frame.
    pub stats: FrameStats,
    /// GPU pass times of the most recent frame whose queries have resolved.
    pub gpu_times: Vec<(String, f64)>,
    frames_rendered: u64,
    /// The input of the last displayed frame, with the frame count it was displayed at, for
    /// [`Renderer::redisplay`]; `None` before the first frame and after a resize.
    last_display: Option<(FrameInput, u64)>,
}

fn max_size(gpu: &Gpu) -> u32 {
    gpu.limits.max_texture_dimension_2d.min(16384)
}

fn check_size(gpu: &Gpu, size: (u32, u32)) -> Result<(), RenderError> {
    let max = max_size(gpu);
    if size.0 == 0 || size.1 == 0 || size.0 > max || size.1 > max {
        return Err(RenderError::Size(size.0, size.1, max));
    }
    Ok(())
}

impl Renderer {
    /// Upload `scene` and build every pipeline for `size` (width, height). Any wgpu error on
    /// the way (a bug) is [`GpuError::Validation`], on seafrost's device or a caller's
    /// ([`Gpu::from_parts`]).
    pub fn new(
        gpu: &Gpu,
        scene: &Scene,
        size: (u32, u32),
        settings: RenderSettings,
    ) -> Result<Renderer, RenderError> {
        let renderer = gpu.scoped(|| Self::build(gpu, scene, size, settings))?;
        // Shader or pipeline errors are bugs; report them here rather than on the first frame.
        gpu.check_errors()?;
        Ok(renderer)
    }

    fn build(
        gpu: &Gpu,
        scene: &Scene,
        size: (u32, u32),
        settings: RenderSettings,
    ) -> Result<Renderer, RenderError> {
        gpu.check_lost()?;
        check_size(gpu, size)?;
        settings.validate().map_err(RenderError::Settings)?;
        scene.validate()?;
        crate::frame::gpu_scene::check_buffers(gpu, &scene.meshes)
            .map_err(|e| RenderError::Scene(crate::scene::SceneError::Invalid(e)))?;
        let skin = crate::skin::SkinPass::new(gpu);
        let with_water = scene.sea.enabled && settings.water.enabled;
        let mut gpu_scene = SceneGpu::new(
            gpu,
            scene,
            scene.sea.enabled && !with_water,
            with_water,
            &skin.layout,
        );
        let sh = &settings.shadows;
        let l = &gpu_scene.layouts;
        let shadows = crate::shadow::Shadows::new(
            gpu,
            sh.cascade_resolution,
            sh.point_resolution,
            &l.shadow_view,
            &l.object,
            &l.material,
        );
        let mut sky = crate::sky::SkyPass::new(gpu);
        sky.bind_main(gpu, &gpu_scene.frame_buf, gpu_scene.clamp_sampler());
        let frost = crate::frozen::FrostGpu::new(gpu);
        let resources = FrameResources {
            sun_shadows: &shadows.sun_view,
            point_shadows: &shadows.point_view,
            sky_lut: sky.lut_view(),
            layer_uniform: &frost.uniform,
            layer_textures: [&frost.droplets, &frost.glitter],
        };
        gpu_scene.bind_frame(gpu, &resources);
        let shader = SceneShader::new(gpu, &gpu_scene.layouts);
        let water = if with_water {
            let shore = crate::water::shore::ShoreField::new(
                gpu,
                &settings.shore,
                &scene.terrains,
                scene.sea.level,
            );
            Some(Self::new_water(
                gpu, &settings, size, &gpu_scene, &shader, &sky, &resources, shore,
            )?)
        } else {
            None
        };
        let l = &gpu_scene.layouts;
        let needs = crate::scene_pass::Needs::of(scene);
        let effects = Effects {
            skin,
            scene: ScenePass::new(gpu, &shader, needs),
            transparent: needs.blended.then(|| {
                crate::scene_pass::transparent::TransparentPass::new(gpu, &shader, with_water)
            }),
            shadows,
            water,
            motion_blur: MotionBlur::new(gpu, size, &l.frame, &l.object),
            sun_shafts: crate::post::sun_shafts::SunShafts::new(
                gpu,
                size,
                settings.sun_shafts.downsample,
            ),
            lens_water: crate::water::lens_water::LensWater::new(gpu),
            finish: crate::post::finish::Finish::new(gpu, size),
            fxaa: crate::post::fxaa::FxaaPass::for_output(gpu),
            taa: crate::post::taa::Taa::new(gpu, size),
            underwater: crate::water::underwater::pass::UnderwaterPass::new(gpu, &l.frame),
            god_rays: crate::water::underwater::god_rays::GodRays::new(gpu, &l.frame),
            particles: crate::particles::Particles::new(gpu, &l.frame),
            spray: Default::default(),
            bodies: Default::default(),
            reference: None,
            look: None,
            keep_ldr: false,
            last_below: None,
            sky,
        };
        let profiler = wgpu_profiler::GpuProfiler::new(
            &gpu.device,
            wgpu_profiler::GpuProfilerSettings {
                enable_timer_queries: gpu.has_timestamps(),
                enable_debug_groups: false,
                max_num_pending_frames: 4,
            },
        )
        .map_err(|e| {
            RenderError::Gpu(GpuError::Device {
                adapter: gpu.info.name.clone(),
                message: e.to_string(),
            })
        })?;
        Ok(Renderer {
            settings,
            targets: Targets::new(gpu, size),
            gpu_scene,
            effects,
            frost,
            custom: Vec::new(),
            profiler,
            stats: FrameStats::default(),
            gpu_times: Vec::new(),
            frames_rendered: 0,
            last_display: None,
        })
    }

    /// The water, its planar reflection and the reflection's pass over the mirrored camera.
    #[allow(clippy::too_many_arguments)]
    fn new_water(
        gpu: &Gpu,
        settings: &RenderSettings,
        size: (u32, u32),
        g: &SceneGpu,
        shader: &SceneShader,
        sky: &crate::sky::SkyPass,
        resources: &FrameResources,
        shore: Option<crate::water::shore::ShoreField>,
    ) -> Result<crate::water::passes::WaterEffect, RenderError> {
        use crate::water::reflection::Reflection;
        let water = crate::water::Water::new(
            gpu,
            settings.water.clone(),
            (&g.layouts.frame, HDR_FORMAT, DEPTH_FORMAT),
            shore,
        )
        .map_err(RenderError::Settings)?;
        let reflection = Reflection::new(
            gpu,
            Reflection::size_for(size, water.settings.reflection_scale),
            HDR_FORMAT,
            DEPTH_FORMAT,
            std::mem::size_of::<crate::frame::uniforms::FrameUniform>() as u64,
        );
        let frame_bind = g.frame_group(gpu, &reflection.frame_buf, resources);
        let sky_bind = sky.bind_for(gpu, &reflection.frame_buf, g.clamp_sampler());
        let pass = crate::water::reflection_pass::ReflectionPass::new(
            gpu,
            shader,
            frame_bind,
            sky_bind,
            {
                g.materials
                    .iter()
                    .any(|m| m.blend == crate::scene::Blend::Mask)
            },
        );
        Ok(crate::water::passes::WaterEffect::new(
            water, reflection, pass,
        ))
    }

    pub fn size(&self) -> (u32, u32) {
        self.targets.size
    }

    /// Resize the render targets. A zero size (a minimised window) is ignored.
    pub fn resize(&mut self, gpu: &Gpu, size: (u32, u32)) -> Result<(), RenderError> {
        if size.0 == 0 || size.1 == 0 || size == self.targets.size {
            return Ok(());
        }
        check_size(gpu, size)?;
        gpu.scoped(|| {
            self.targets = Targets::new(gpu, size);
            self.last_display = None;
            let e = &mut self.effects;
            e.finish.resize(gpu, size);
            e.motion_blur.resize(gpu, size);
            e.taa.resize(gpu, size);
            e.sun_shafts
                .resize(gpu, size, self.settings.sun_shafts.downsample);
            e.reference = None;
        });
        Ok(())
    }

    pub fn targets(&self) -> &Targets {
        &self.targets
    }

    /// The display-referred output of the last frame (`Rgba8Unorm`, sRGB-encoded values).
    pub fn output(&self) -> &wgpu::Texture {
        self.targets.current(Slot::Output).expect("a pair").0
    }

    /// The water surface of the last frame, as physics samples it and as it was drawn (None
    /// without water).
    pub fn water_surface(&self) -> Option<crate::water::WaterNow<'_>> {
        self.effects.water.as_ref().map(|w| w.water.surface_now())
    }

    /// The water surface one frame before the last frame (None without water).
    pub fn water_surface_prev(&self) -> Option<crate::water::WaterNow<'_>> {
        self.effects.water.as_ref().map(|w| w.water.surface_prev())
    }

    /// The water's own screen motion over the last frame (`water.surface`'s second target,
    /// `Rgba16Float`: uv now − before in xy, 1 in z where the water is seen; None without
    /// water).
    pub fn water_motion(&self) -> Option<&wgpu::Texture> {
        self.effects.water.as_ref()?.water.motion_texture()
    }

    /// The scene object drawn with object id `id` (the id target's value: the drawable's
    /// index + 1; 0 is the sky), if that drawable is an object.
    pub fn object_of_id(&self, id: u32) -> Option<usize> {
        let i = (id as usize).checked_sub(1)?;
        self.gpu_scene.drawables.get(i)?.object
    }

    /// The particle system (its live count and the spray's births, for tests).
    pub fn particles(&self) -> &crate::particles::Particles {
        &self.effects.particles
    }

    /// The spray of the last frame: its emitters (after the scene's) and bursts.
    pub fn spray(&self) -> &crate::render::spray::SprayState {
        &self.effects.spray
    }

    /// The dynamic floating objects (their poses this frame, impacts, counts).
    pub fn bodies(&self) -> &crate::water::float::bodies::Bodies {
        &self.effects.bodies
    }

    /// The HDR scene colour of the last frame (linear, before exposure).
    pub fn hdr(&self) -> &wgpu::Texture {
        self.targets.current(Slot::Hdr).expect("a pair").0
    }

    /// The sky radiance table of the last frame (for tests against the CPU atmosphere).
    #[doc(hidden)]
    pub fn sky_lut(&self) -> &wgpu::Texture {
        self.effects.sky.lut_texture()
    }

    /// The skinned vertices (12 floats each, as `gpu_scene::interleave`) of scene object
    /// `object` for the last frame and the one before, if it is skinned (for tests against
    /// the CPU skinning).
    #[doc(hidden)]
    pub fn skinned_vertices(&self, object: usize) -> Option<(&wgpu::Buffer, &wgpu::Buffer)> {
        let g = &self.gpu_scene;
        g.skinned
            .iter()
            .find(|s| g.drawables[s.object].object == Some(object))
            .map(|s| (&s.current, &s.previous))
    }

    /// The exposure multiplier used by the last frame (reads the GPU state back when auto).
    pub fn current_exposure(&self, gpu: &Gpu) -> Result<f32, GpuError> {
        let e = &self.settings.exposure;
        if !e.auto {
            return Ok(ev100_to_exposure(e.fixed_ev) * 2f32.powf(e.compensation));
        }
        let buf = self.effects.finish.exposure.buffer();
        crate::gpu::readback::read_buffer_f32(gpu, buf, 1).map(|v| v[0])
    }

    /// Insert `pass` after the schedule's node `after` (a name from [`crate::frame::names`],
    /// e.g. `names::TONEMAP`). Passes inserted after the same node run in insertion order.
    pub fn insert_pass(
        &mut self,
        after: &str,
        pass: Box<dyn CustomPass>,
    ) -> Result<(), RenderError> {
        let (i, _) = schedule::find(after).ok_or_else(|| RenderError::UnknownPass(after.into()))?;
        self.custom.push((i, pass));
        Ok(())
    }

    /// Tonemap into the 16-bit LDR target ([`crate::frame::Slot::Ldr`]) even when no grade
    /// follows; the grade, when there is one, still writes the output. For the supersampled
    /// reference, which filters that image before grading (`render::supersample`).
    pub fn set_keep_ldr(&mut self, on: bool) {
        self.effects.keep_ldr = on;
    }

    /// Carry the floating bodies' simulation over from `old`, a renderer of the same scene
    /// before free bodies were added to it (the viewer's dropped crate): the bodies already
    /// there go on from where they are, and their wave fields with them, instead of
    /// re-simulating up to a minute of scene time; only the new ones start. Where that would
    /// not be what a fresh renderer computes (other bodies changed, a new body released
    /// before the time simulated so far, other water), the bodies restart as in a fresh one
    /// (`water::float::bodies`).
    pub fn carry_bodies_from(&mut self, old: &mut Renderer) {
        self.effects.bodies = std::mem::take(&mut old.effects.bodies);
    }

    /// The viewer's moving preview: from the next frame on, lighter geometry where its cost
    /// does not shrink with the render scale (the water's grid: [`crate::water::Water::set_preview`]).
    /// Off by default; `render`, `bench` and the tests never set it.
    pub fn set_preview(&mut self, on: bool) {
        if let Some(w) = &mut self.effects.water {
            w.water.set_preview(on);
        }
    }

    /// Render one frame into [`Renderer::output`] and submit it.
    pub fn render(
        &mut self,
        gpu: &Gpu,
        scene: &Scene,
        input: &FrameInput,
    ) -> Result<(), RenderError> {
        gpu.scoped(|| self.render_frame(gpu, scene, input, false))
    }

    fn render_frame(
        &mut self,
        gpu: &Gpu,
        scene: &Scene,
        input: &FrameInput,
        reference_subframe: bool,
    ) -> Result<(), RenderError> {
        // Nothing recorded on a lost device would run; say so instead of drawing nothing.
        gpu.check_lost()?;
        let cpu_start = Instant::now();
        let mut stats = FrameStats::default();
        let s = self.settings.clone();
        s.validate().map_err(RenderError::Settings)?;
        let Renderer {
            targets,
            gpu_scene,
            effects,
            frost,
            custom,
            profiler,
            frames_rendered,
            ..
        } = self;
        let frame = prepare::Frame {
            gpu,
            scene,
            input,
            settings: &s,
            frames_rendered: *frames_rendered,
            reference_subframe,
        };
        let ctx = prepare::frame(&frame, gpu_scene, effects, targets, frost, &mut stats);
        stats.cpu(names::CPU_PREPARE, cpu_start.elapsed().as_secs_f64() * 1e3);
        let record_start = Instant::now();
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        targets.reset_pairs();
        let mut rec = Recorder {
            encoder: &mut encoder,
            profiler,
            stats: &mut stats,
            targets,
        };
        run(schedule::FRAME, 0, effects, custom, &s, &ctx, &mut rec);
        drop(ctx);
        if !reference_subframe {
            self.last_display = Some((*input, self.frames_rendered));
            self.frames_rendered += 1;
        }
        self.submit(gpu, encoder, stats, record_start);
        if let Some(w) = &mut self.effects.water {
            w.after_submit();
        }
        self.effects.particles.after_submit();
        Ok(())
    }

    /// The ground truth of motion blur (`seafrost render --motion-reference K`): render each of
    /// `subframes` (see [`crate::post::motion_blur::reference::subframes`]) sharp, with camera
    /// and object blur off, sum their HDR images, and bloom, expose and tonemap the mean as
    /// one frame. The result is in [`Renderer::output`] and [`Renderer::hdr`].
    pub fn render_motion_reference(
        &mut self,
        gpu: &Gpu,
        scene: &Scene,
        subframes: &[FrameInput],
    ) -> Result<(), RenderError> {
        gpu.scoped(|| self.motion_reference_frames(gpu, scene, subframes))
    }

    fn motion_reference_frames(
        &mut self,
        gpu: &Gpu,
        scene: &Scene,
        subframes: &[FrameInput],
    ) -> Result<(), RenderError> {
        let Some(last) = subframes.last() else {
            return Err(RenderError::Settings(
                "--motion-reference needs at least one sub-frame".into(),
            ));
        };
        let size = self.targets.size;
        let e = &mut self.effects;
        if e.reference.as_ref().is_none_or(|a| a.size() != size) {
            e.reference = Some(Accumulator::new(gpu, size).map_err(RenderError::Settings)?);
        }
        if let Some(acc) = e.reference.as_mut() {
            acc.reset();
        }
        let saved = self.settings.clone();
        self.settings.camera_blur.enabled = false;
        self.settings.object_blur.enabled = false;
        let mut result = Ok(());
        for f in subframes {
            result = self.render_frame(gpu, scene, f, true);
            if result.is_err() {
                break;
            }
        }
        self.settings = saved;
        result?;
        // The mean as one frame: resolve the sums into the HDR target, then the display part
        // of the schedule.
        let at = self.frames_rendered;
        self.display_part(gpu, scene, last, at, true);
        self.last_display = Some((*last, at));
        self.frames_rendered += 1;
        Ok(())
    }

    /// Run the display part of the schedule again (from [`schedule::DISPLAY_FROM`]: bloom,
    /// exposure, tonemap, grade, FXAA) on the last frame's HDR image, with the current
    /// [`Renderer::settings`], into [`Renderer::output`]. The scene is not drawn again, so a
    /// change of the display's settings (exposure, tonemapper, bloom, the look) shows at the
    /// cost of a few full-screen passes. With a fixed exposure the output is what a frame
    /// rendered with these settings gives (`tests/render`, `redisplay_*`); with auto
    /// exposure the adaptation takes one more step, as if the same frame came again. The
    /// frame's input and number are the last frame's, so film grain and the look of the
    /// hour stay. Errors before the first frame, after a resize, or on invalid settings.
    pub fn redisplay(&mut self, gpu: &Gpu, scene: &Scene) -> Result<(), RenderError> {
        let Some((input, at)) = self.last_display else {
            return Err(RenderError::Settings(
                "nothing to display again: no frame rendered at this size yet".into(),
            ));
        };
        self.settings.validate().map_err(RenderError::Settings)?;
        gpu.scoped(|| self.display_part(gpu, scene, &input, at, false));
        gpu.check_errors()?;
        Ok(())
    }

    /// The display part of the schedule for the frame `input`, numbered `at`: on the
    /// `--motion-reference` mean (`reference`: the pairs start over and the accumulated sums
    /// are resolved into the HDR target first) or on the HDR image the last frame left.
    fn display_part(
        &mut self,
        gpu: &Gpu,
        scene: &Scene,
        input: &FrameInput,
        at: u64,
        reference: bool,
    ) {
        let record_start = Instant::now();
        let (from, _) = schedule::find(schedule::DISPLAY_FROM).expect("the display part");
        let mut stats = std::mem::take(&mut self.stats);
        if !reference {
            // The last frame's statistics, less what the display part is about to record.
            let display: Vec<&str> = schedule::FRAME[from..].iter().map(|n| n.name).collect();
            stats.forget(&display, &[names::CPU_RECORD, names::CPU_SUBMIT]);
        }
        let s = self.settings.clone();
        let Renderer {
            targets,
            gpu_scene,
            effects,
            custom,
            profiler,
            ..
        } = self;
        let frame = prepare::Frame {
            gpu,
            scene,
            input,
            settings: &s,
            frames_rendered: at,
            reference_subframe: false,
        };
        let ctx = prepare::display(&frame, gpu_scene, effects, targets.size);
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some(if reference {
                    "motion_reference"
                } else {
                    "redisplay"
                }),
            });
        if reference {
            targets.reset_pairs();
            if let Some(acc) = &effects.reference {
                acc.resolve(gpu, &mut encoder, targets.hdr_current());
                stats.counter("motion_reference.subframes", acc.count() as f64);
            }
        } else {
            // The HDR image stays where the last frame left it; the display's own targets
            // start over, as in a frame.
            targets.reset_display_pairs();
        }
        let mut rec = Recorder {
            encoder: &mut encoder,
            profiler,
            stats: &mut stats,
            targets,
        };
        run(
            &schedule::FRAME[from..],
            from,
            effects,
            custom,
            &s,
            &ctx,
            &mut rec,
        );
        drop(ctx);
        self.submit(gpu, encoder, stats, record_start);
    }

    /// Wait for the GPU and collect the timings of every frame still in flight.
    pub fn finish_timings(&mut self, gpu: &Gpu) {
        gpu.wait();
        while let Some(results) = self
            .profiler
            .process_finished_frame(gpu.queue.get_timestamp_period())
        {
            self.gpu_times = flatten_times(&results);
        }
    }

    /// Resolve the timing queries, submit, and keep the frame's statistics.
    fn submit(
        &mut self,
        gpu: &Gpu,
        mut encoder: wgpu::CommandEncoder,
        mut stats: FrameStats,
        record_start: Instant,
    ) {
        self.profiler.resolve_queries(&mut encoder);
        stats.cpu(
            names::CPU_RECORD,
            record_start.elapsed().as_secs_f64() * 1e3,
        );
        let submit_start = Instant::now();
        gpu.queue.submit([encoder.finish()]);
        let _ = self.profiler.end_frame();
        stats.cpu(
            names::CPU_SUBMIT,
            submit_start.elapsed().as_secs_f64() * 1e3,
        );
        if let Some(results) = self
            .profiler
            .process_finished_frame(gpu.queue.get_timestamp_period())
        {
            self.gpu_times = flatten_times(&results);
        }
        self.stats = stats;
    }
}

/// Run `nodes` (starting at schedule index `first`) and the custom passes after each.
fn run(
    nodes: &[Node],
    first: usize,
    effects: &mut Effects,
    custom: &mut [(usize, Box<dyn CustomPass>)],
    s: &RenderSettings,
    ctx: &FrameContext,
    rec: &mut Recorder,
) {
    for (k, node) in nodes.iter().enumerate() {
        if !(node.run)(effects, s, ctx, rec) {
            rec.stats.skipped.push(node.name.to_string());
        }
        let index = first + k;
        for (_, pass) in custom.iter_mut().filter(|(i, _)| *i == index) {
            if let Some(slot) = schedule::image_after(node, effects.tonemap_to_ldr()) {
                run_custom(pass.as_mut(), slot, ctx, rec);
            }
        }
    }
}

/// One custom pass on the image `slot`: it reads the current texture of the pair, writes
/// the other, which then becomes current.
fn run_custom(pass: &mut dyn CustomPass, slot: Slot, ctx: &FrameContext, rec: &mut Recorder) {
    let Some(format) = Targets::format(slot) else {
        return;
    };
    let size = rec.targets.size;
    let name = pass.name().to_string();
    let Some((input, output)) = rec.targets.pair(ctx.gpu, slot) else {
        return;
    };
    let io = PassIo {
        slot,
        input,
        output,
        format,
        size,
    };
    let scope = rec.profiler.scope(name.as_str(), &mut *rec.encoder);
    let ran = pass.record(ctx, scope.recorder, &io);
    drop(scope);
    if ran {
        rec.stats.draw(&name, 1);
        rec.targets.swap(slot);
    } else {
        rec.stats.skipped.push(name);
    }
}

fn flatten_times(results: &[wgpu_profiler::GpuTimerQueryResult]) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for r in results {
        if let Some(t) = &r.time {
            out.push((r.label.clone(), (t.end - t.start) * 1e3));
        }
        out.extend(flatten_times(&r.nested_queries));
    }
    out
}
