//! One frame of the viewer: input → reload → clock and camera → egui pass → apply what the
//! panel changed → pick the render scale → render (unless the picture is settled) → the split
//! view's B side and the scopes → capture → composite onto the window → present.

use super::capture::{self, RecordCamera, Recording};
use super::motion::{self, CameraSource};
use super::split::{self, Sides};
use super::tools::Action;
use super::{Options, Viewer, common, faults, render_size};
use crate::error::{CliError, CliResult};
use std::time::Instant;

impl Viewer {
    /// One frame. Returns whether it reached the window.
    pub(super) fn redraw(&mut self, args: &Options) -> CliResult<bool> {
        let cpu_start = Instant::now();
        let real_dt = (cpu_start - self.last_frame).as_secs_f32();
        // The scene's clock: the wall clock, or fixed 1/30 s steps in a --frames run.
        let wall_dt = if args.frames.is_some() {
            1.0 / 30.0
        } else {
            real_dt
        };
        let frame_ms = f64::from(real_dt) * 1e3;
        self.last_frame = cpu_start;
        // The last frame's cost at its render scale (unknown when it was held).
        let last_render_ms = self.rendered_last.then_some(frame_ms);
        let call = self.redraw_calls;
        self.redraw_calls += 1;
        self.inject_faults(call, args);
        let size = match self.faults.zero_size_at {
            Some(z) if (z..z + faults::ZERO_SIZE_REDRAWS).contains(&call) => Default::default(),
            _ => self.window.inner_size(),
        };
        if size.width == 0 || size.height == 0 {
            return Ok(false); // minimised: never configure a 0-sized surface
        }
        if self.reconfigure || self.config.width != size.width || self.config.height != size.height
        {
            self.configure();
        }
        let reloaded = self.poll_reload()?;
        let looks_reloaded = reloaded == Reload::Looks;
        let reloaded = reloaded == Reload::Scene;

        // ---- clock and camera
        let scene_dt = self.clock.advance(wall_dt);
        self.fly.update(wall_dt);
        let cut = std::mem::take(&mut self.clock.jumped) || self.last_pose.is_none();
        let pose_before_ui = self.pose_now();

        // ---- UI
        let (mut full, actions) = self.run_ui(pose_before_ui, frame_ms);
        self.egui_state
            .handle_platform_output(&self.window, std::mem::take(&mut full.platform_output));
        // Upload new egui textures now; free the old ones after painting. The delta counts as
        // handled from here on, whatever happens later in the frame.
        let mut textures = std::mem::take(&mut full.textures_delta);
        for (id, deltas) in &textures.set {
            for delta in deltas {
                self.egui_renderer
                    .update_texture(&self.gpu.device, &self.gpu.queue, *id, delta);
            }
        }
        let to_free: Vec<egui::TextureId> = textures.free.iter().copied().collect();
        textures.clear();

        // ---- apply what the panel changed
        if self.options.vsync != self.vsync_configured {
            self.vsync_configured = self.options.vsync;
            self.reconfigure = true;
        }
        if let Err(e) = self.renderer.settings.validate() {
            // The panel's ranges should make this impossible; never hand the renderer a bad value.
            self.message = Some(format!("reverted an invalid setting: {e}"));
            self.renderer.settings = self.last_valid.clone();
        }
        let settings_changed = self.renderer.settings != self.last_valid;
        // Bloom, exposure, tonemapper or look alone (a reloaded look file among them): the
        // last frame's HDR image is displayed again (`Renderer::redisplay`) when nothing else
        // asks for a new frame. A panel change of anything else in the same frame draws it.
        let display_only = if settings_changed {
            self.renderer.settings.display_only_change(&self.last_valid)
        } else {
            looks_reloaded
        };
        let sun_changed = self.scene.sun != self.last_sun;
        self.last_sun = self.scene.sun.clone();
        let split_changed = self.tools.split.compare != self.last_compare;
        self.last_compare = self.tools.split.compare;
        self.pending.extend(actions);
        for a in std::mem::take(&mut self.pending) {
            self.act(a);
        }

        // ---- a recording takes the GPU's time; the preview holds its last picture meanwhile
        let recording = self.recording.is_some();
        if let Some(rec) = &mut self.recording {
            rec.step(&self.gpu, &self.scene);
            if rec.finished() {
                let (_, line) = rec.progress();
                eprintln!("seafrost: {line}");
                self.tools.last_written = Some(line);
                self.recording = None;
            }
        }

        // ---- the render scale, and whether to render at all
        let pose = self.pose_now();
        let moving = cut
            || reloaded
            || (settings_changed && !display_only)
            || sun_changed
            || split_changed
            || scene_dt > 0.0
            || self.last_pose != Some(pose);
        let shot_frame = self.is_last(args) && args.screenshot.is_some();
        let full_res = self.capture_pending || shot_frame;
        self.adaptive.enabled = self.options.adaptive;
        self.adaptive.target_fps = self.options.target_fps;
        let ceiling = self.options.render_scale;
        let mut scale = self.adaptive.update(moving, last_render_ms, ceiling);
        if full_res {
            scale = ceiling;
        }
        let at_scale = (self.renderer.size()
            == render_size(
                (self.config.width, self.config.height),
                scale,
                self.max_side(),
            ))
            && self.frame_index > 0;
        let hold = recording || (!moving && !full_res && self.adaptive.hold() && at_scale);
        let rsize = render_size(
            (self.config.width, self.config.height),
            scale,
            self.max_side(),
        );
        let sh = &self.renderer.settings.shadows;
        let wanted = (sh.cascade_resolution, sh.point_resolution);
        // Water changes wait for the pointer's release (not every step of a slider drag).
        let water_changed = self.renderer.settings.water != self.water_made_with
            && !self.egui_ctx.input(|i| i.pointer.any_down());
        if !hold {
            if wanted != self.made_with || water_changed {
                self.recreate_renderer(rsize)?;
            } else if rsize != self.renderer.size() {
                self.renderer
                    .resize(&self.gpu, rsize)
                    .map_err(common::render_error)?;
            }
        }
        self.last_valid = self.renderer.settings.clone();
        self.renderer
            .set_preview(self.adaptive.preview() && !full_res);

        // ---- render the scene
        if !hold {
            let source = if self.fly.follow_path {
                CameraSource::Path
            } else {
                CameraSource::Free {
                    now: pose,
                    last: match (&self.last_pose, cut) {
                        (Some(p), false) => Some((p, wall_dt)),
                        _ => None,
                    },
                }
            };
            let input = motion::frame_input(
                &self.scene,
                self.clock.time,
                self.options.nominal_fps,
                source,
                self.frame_index,
            );
            self.renderer
                .render(&self.gpu, &self.scene, &input)
                .map_err(common::render_error)?;
            self.last_pose = Some(pose);
            self.frame_index += 1;
        }
        // A held frame whose display settings changed: only the display part runs again.
        let redisplayed = hold && display_only && !recording;
        if redisplayed {
            self.renderer
                .redisplay(&self.gpu, &self.scene)
                .map_err(common::render_error)?;
        }
        self.rendered_last = !hold;

        // ---- the split view's sides, the scopes, a capture
        let (cw, ch) = (self.config.width, self.config.height);
        let divider = split::divider_px(self.tools.split.divider, cw);
        let split_sides = match self
            .tools
            .split
            .record(&self.gpu, &self.renderer, self.frame_index)
        {
            Sides::Single => None,
            Sides::Split { left, right } => Some((left.clone(), right.clone())),
        };
        match &split_sides {
            Some((left, right)) => {
                self.blit.set_source(&self.gpu, left);
                self.blit_b.set_source(&self.gpu, right);
            }
            None => self.blit.set_source(&self.gpu, self.renderer.output()),
        }
        if self.tools.show_scopes && (!hold || redisplayed || self.scopes.needs_counts()) {
            self.scopes.record(&self.gpu, self.renderer.output());
        }
        self.scopes.poll(&self.gpu);
        if self.capture_pending && !hold {
            self.capture_pending = false;
            self.capture_now();
        }

        // ---- composite onto the window
        if self.reconfigure {
            self.configure();
        }
        // Acquiring can block until the GPU frees a swapchain image; that wait is not CPU work.
        let acquire_start = Instant::now();
        let acquired = match self.faults.surface_fault(call) {
            Some(fault) => fault,
            None => self.surface.get_current_texture(),
        };
        let acquire_wait = acquire_start.elapsed();
        let frame = match acquired {
            wgpu::CurrentSurfaceTexture::Success(t) => t,
            wgpu::CurrentSurfaceTexture::Suboptimal(t) => {
                self.reconfigure = true;
                t
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                self.free_egui_textures(&to_free);
                return Ok(false);
            }
            wgpu::CurrentSurfaceTexture::Outdated => {
                self.reconfigure = true;
                self.free_egui_textures(&to_free);
                return Ok(false);
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                self.recreate_surface()?;
                self.free_egui_textures(&to_free);
                return Ok(false);
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                self.message = Some("the surface reported a validation error; retrying".into());
                self.reconfigure = true;
                self.free_egui_textures(&to_free);
                return Ok(false);
            }
        };
        let ppp = full.pixels_per_point;
        let jobs = self.egui_ctx.tessellate(full.shapes, ppp);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [cw, ch],
            pixels_per_point: ppp,
        };
        let mut encoder = self
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("view.composite"),
            });
        let extra = self.egui_renderer.update_buffers(
            &self.gpu.device,
            &self.gpu.queue,
            &mut encoder,
            &jobs,
            &screen,
        );
        let split_at = split_sides.as_ref().map(|_| divider);
        let target = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        self.composite(&mut encoder, &target, &jobs, &screen, split_at);
        // The last frame of a --window-screenshot run goes to an offscreen copy as well.
        let last = self.is_last(args);
        let window_shot = match (&args.window_screenshot, last) {
            (Some(_), true) => {
                let tex = self.gpu.device.create_texture(&wgpu::TextureDescriptor {
                    label: Some("view.screenshot"),
                    size: wgpu::Extent3d {
                        width: cw,
                        height: ch,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: self.config.format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                    view_formats: &[],
                });
                let view = tex.create_view(&wgpu::TextureViewDescriptor::default());
                self.composite(&mut encoder, &view, &jobs, &screen, split_at);
                Some(tex)
            }
            _ => None,
        };
        self.gpu
            .queue
            .submit(extra.into_iter().chain([encoder.finish()]));
        let cpu_ms = cpu_start
            .elapsed()
            .saturating_sub(acquire_wait)
            .as_secs_f64()
            * 1e3;
        self.window.pre_present_notify();
        self.gpu.queue.present(frame);
        self.free_egui_textures(&to_free);

        if let (Some(tex), Some(path)) = (window_shot, &args.window_screenshot) {
            self.write_screenshot(&tex, path)?;
        }
        if let (true, Some(path)) = (last, &args.screenshot) {
            // The 3D view, without the panels: the renderer's output at full scale.
            let px = seafrost::gpu::readback::read_rgba8(&self.gpu, self.renderer.output())
                .map_err(common::gpu_error)?;
            let (w, h) = self.renderer.size();
            common::write_png(path, w, h, &px)?;
        }
        self.check_gpu(args)?;

        // ---- timings for the overlay
        self.timings.frame_ms = super::ema(self.timings.frame_ms, frame_ms);
        self.timings.cpu_ms = super::ema(self.timings.cpu_ms, cpu_ms);
        if let Some(g) = super::panel::total_gpu_ms(&self.renderer.gpu_times) {
            self.timings.gpu_ms = super::ema(self.timings.gpu_ms, g);
        }
        if args.frames.is_some() {
            self.frame_log.push((frame_ms, self.renderer.size(), hold));
        }
        Ok(true)
    }

    /// The camera now: the scene's path at the clock's time, or the fly camera.
    pub(super) fn pose_now(&self) -> seafrost::scene::CameraPose {
        if self.fly.follow_path {
            self.scene.camera_at(self.clock.time)
        } else {
            self.fly.pose()
        }
    }

    pub(super) fn max_side(&self) -> u32 {
        self.gpu
            .limits
            .max_texture_dimension_2d
            .min(common::MAX_SIDE)
    }

    /// Do what the panel or a key asked for.
    fn act(&mut self, a: Action) {
        match a {
            Action::Capture => self.capture_pending = true,
            Action::StopRecord => {
                if self.recording.take().is_some() {
                    self.tools.last_written = Some("recording stopped".into());
                }
            }
            Action::Record => {
                let size = render_size(
                    (self.config.width, self.config.height),
                    1.0,
                    self.max_side(),
                );
                let camera = if self.fly.follow_path {
                    RecordCamera::Path
                } else {
                    RecordCamera::Fixed(self.fly.pose())
                };
                let dir = std::path::PathBuf::from(&self.tools.capture_dir);
                let stem = capture::next_capture_stem(&dir, &self.capture_stem());
                match Recording::start(
                    &self.gpu,
                    &self.scene,
                    self.renderer.settings.clone(),
                    size,
                    self.clock.time,
                    self.options.nominal_fps,
                    u64::from(self.tools.record_frames),
                    camera,
                    stem,
                ) {
                    Ok(r) => self.recording = Some(r),
                    Err(e) => self.message = Some(format!("cannot record: {e}")),
                }
            }
            Action::DropCrate => self.drop_crate(),
            Action::Bookmark => {
                let Some(path) = self.scene_path.clone() else {
                    return;
                };
                let pose = self.pose_now();
                match super::bookmark::save_camera_key(&path, &pose) {
                    Ok(()) => {
                        let p = pose.position;
                        self.tools.last_written = Some(format!(
                            "saved a camera key at ({:.1}, {:.1}, {:.1}) into {}",
                            p.x,
                            p.y,
                            p.z,
                            path.display()
                        ));
                    }
                    Err(e) => self.message = Some(e),
                }
            }
        }
    }

    fn capture_stem(&self) -> String {
        capture::safe_stem(&self.scene.name)
    }

    fn capture_now(&mut self) {
        let dir = std::path::PathBuf::from(&self.tools.capture_dir);
        let stem = capture::next_capture_stem(&dir, &self.capture_stem());
        match capture::capture(&self.gpu, &self.renderer, &stem) {
            Ok((png, exr)) => {
                let line = format!("saved {} and {}", png.display(), exr.display());
                eprintln!("seafrost: {line}");
                self.tools.last_written = Some(line);
            }
            Err(e) => self.message = Some(format!("capture failed: {e}")),
        }
    }

    /// Blit the renderer's output over `target` (split at pixel column `split`: the B side
    /// from there on), then draw egui on top.
    pub(super) fn composite(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        jobs: &[egui::ClippedPrimitive],
        screen: &egui_wgpu::ScreenDescriptor,
        split: Option<u32>,
    ) {
        let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("view.composite"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        let mut pass = pass.forget_lifetime();
        self.blit.draw(&mut pass);
        let [w, h] = screen.size_in_pixels;
        if let Some(x) = split.filter(|&x| x < w) {
            pass.set_scissor_rect(x, 0, w - x, h);
            self.blit_b.draw(&mut pass);
            pass.set_scissor_rect(0, 0, w, h);
        }
        self.egui_renderer.render(&mut pass, jobs, screen);
    }

    /// Free the textures egui no longer needs (after painting).
    pub(super) fn free_egui_textures(&mut self, ids: &[egui::TextureId]) {
        for id in ids {
            self.egui_renderer.free_texture(id);
        }
    }

    /// Apply a change the file watcher saw, and say what it changed.
    fn poll_reload(&mut self) -> CliResult<Reload> {
        let (Some(r), Some(path)) = (self.reloader.as_mut(), self.scene_path.clone()) else {
            return Ok(Reload::Nothing);
        };
        let Some(change) = r.poll() else {
            return Ok(Reload::Nothing);
        };
        self.reloads += 1;
        let (result, kind) = match &change {
            super::reload::Change::Dependencies(files)
                if files
                    .iter()
                    .all(|f| f.extension().is_some_and(|e| e == "toml" || e == "cube")) =>
            {
                (self.reload_looks(&path), Reload::Looks)
            }
            _ => (self.reload_scene(&path), Reload::Scene),
        };
        let kind = match result {
            Ok(what) => {
                eprintln!("seafrost: reloaded {what}");
                self.message = Some(format!("reloaded {what}"));
                kind
            }
            Err(e) => {
                eprintln!("seafrost: reload failed, kept the last good state: {e}");
                self.message = Some(format!("{e}\n(kept the last good state)"));
                // The last good state is still what is drawn; only the panel's message is new.
                Reload::Nothing
            }
        };
        if let Some(r) = self.reloader.as_mut() {
            r.refresh();
        }
        Ok(kind)
    }

    /// Only the looks changed: replace the grade's schedule, keep everything else.
    fn reload_looks(&mut self, path: &std::path::Path) -> Result<String, CliError> {
        let looks = common::load_grade(path, &self.assets)?;
        self.renderer.settings.grade.looks = looks.clone();
        self.initial_settings.grade.looks = looks;
        self.last_valid = self.renderer.settings.clone();
        Ok(format!("the looks of {}", path.display()))
    }

    /// The scene file changed: rebuild the scene and the renderer, keeping the camera and the
    /// clock. On any failure the old scene and renderer stay.
    fn reload_scene(&mut self, path: &std::path::Path) -> Result<String, CliError> {
        let loaded = common::load_scene(Some(path), &self.assets)?;
        let renderer = seafrost::render::Renderer::new(
            &self.gpu,
            &loaded.scene,
            self.renderer.size(),
            loaded.settings.clone(),
        )
        .map_err(common::render_error)?;
        self.scene = loaded.scene;
        self.renderer = renderer;
        self.initial_settings = loaded.settings.clone();
        self.last_valid = loaded.settings.clone();
        self.last_sun = self.scene.sun.clone();
        self.made_with = (
            loaded.settings.shadows.cascade_resolution,
            loaded.settings.shadows.point_resolution,
        );
        self.water_made_with = loaded.settings.water.clone();
        self.blit.set_source(&self.gpu, self.renderer.output());
        self.options.nominal_fps = self.scene.camera.fps;
        Ok(path.display().to_string())
    }

    /// Median frame time of the last `n` rendered frames of a --frames run, with their size.
    pub(super) fn frame_summary(&self, n: usize) -> Option<String> {
        let rendered: Vec<&(f64, (u32, u32), bool)> =
            self.frame_log.iter().filter(|f| !f.2).collect();
        let tail = &rendered[rendered.len().saturating_sub(n)..];
        if tail.is_empty() {
            return None;
        }
        let mut ms: Vec<f64> = tail.iter().map(|f| f.0).collect();
        ms.sort_by(f64::total_cmp);
        let med = ms[ms.len() / 2];
        let (w, h) = tail[tail.len() - 1].1;
        let held = self.frame_log.iter().filter(|f| f.2).count();
        Some(format!(
            "view: {} frames presented ({held} held); median frame {med:.1} ms ({:.2} fps) over the last {}; render size {w}x{h} (scale {:.3})",
            self.frame_log.len(),
            1000.0 / med,
            tail.len(),
            w as f32 / self.config.width.max(1) as f32,
        ))
    }
}

/// What a file watcher's change reloaded.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Reload {
    /// Nothing, or a reload that failed and kept the last good state.
    Nothing,
    /// The looks alone: the held frame is displayed again with them.
    Looks,
    /// The scene file: a new renderer, a new frame.
    Scene,
}
