//! Capture from the viewer: the 3D view (without the panels) as a PNG and a linear EXR, and
//! "Record": N frames at the nominal frame rate, rendered offline at full resolution as
//! `seafrost render` renders them, written as a PNG sequence and, when `ffmpeg` is installed,
//! an MP4.
//!
//! The PNG is the renderer's display-referred output; the EXR is its HDR scene colour times the
//! frame's exposure, as `seafrost render --out X.exr` writes it. A recording uses a renderer of
//! its own at the window's full size (whatever the adaptive render scale is doing) with the
//! viewer's current settings, the same warm-up as `render` ([`WARMUP`] frames), and the scene's
//! camera path from the current time, or the fly camera held still. The viewer renders one
//! frame of it per redraw, so the window stays alive and shows the progress.

use super::common;
use crate::error::{CliError, CliResult};
use seafrost::gpu::Gpu;
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::scene::{CameraPose, Scene};
use std::io::BufRead;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

/// Warm-up frames before the first recorded one (as `seafrost render --warmup`'s default).
pub const WARMUP: u32 = 8;

/// The first `STEM-NNNN` in `dir` for which neither `.png` nor `.exr` exists.
pub fn next_capture_stem(dir: &Path, stem: &str) -> PathBuf {
    (1..10_000u32)
        .map(|i| dir.join(format!("{stem}-{i:04}")))
        .find(|p| !p.with_extension("png").exists() && !p.with_extension("exr").exists())
        .unwrap_or_else(|| dir.join(format!("{stem}-last")))
}

/// A file-name-safe version of a scene name.
pub fn safe_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() { "seafrost".into() } else { s }
}

/// Write the renderer's last frame as `STEM.png` (display-referred) and `STEM.exr` (linear,
/// exposed). Returns the two paths.
pub fn capture(gpu: &Gpu, renderer: &Renderer, stem: &Path) -> CliResult<(PathBuf, PathBuf)> {
    if let Some(dir) = stem.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| {
            CliError::runtime_msg(format!(
                "creating the capture folder {}: {e}",
                dir.display()
            ))
        })?;
    }
    let (w, h) = renderer.size();
    let png = stem.with_extension("png");
    let px =
        seafrost::gpu::readback::read_rgba8(gpu, renderer.output()).map_err(common::gpu_error)?;
    common::write_png(&png, w, h, &px)?;
    let exr = stem.with_extension("exr");
    let exposure = renderer.current_exposure(gpu).map_err(common::gpu_error)?;
    let mut hdr =
        seafrost::gpu::readback::read_rgba_f32(gpu, renderer.hdr()).map_err(common::gpu_error)?;
    for p in &mut hdr {
        for c in &mut p[..3] {
            *c *= exposure;
        }
        p[3] = 1.0;
    }
    common::write_exr(&exr, w, h, &hdr)?;
    Ok((png, exr))
}

/// Where a recording's camera comes from.
#[derive(Clone, Copy, Debug)]
pub enum RecordCamera {
    /// The scene's path, from the start time on.
    Path,
    /// A fixed pose (the fly camera's when recording began).
    Fixed(CameraPose),
}

/// What a recording is doing.
#[derive(Clone, Debug, PartialEq)]
pub enum RecordState {
    /// Warm-up frame `i` of [`WARMUP`].
    WarmingUp(u32),
    /// Rendering frame `i` (0-based) of the sequence.
    Rendering(u64),
    /// ffmpeg is encoding; frames done so far.
    Encoding(u64),
    /// Done: what was written.
    Done(String),
    Failed(String),
}

/// A recording in progress.
pub struct Recording {
    renderer: Renderer,
    start: f32,
    fps: f32,
    frames: u64,
    camera: RecordCamera,
    /// `DIR/STEM`: frames are `STEM.0000.png`, ..., the film `STEM.mp4`.
    stem: PathBuf,
    state: RecordState,
    ffmpeg: Option<(Child, Arc<AtomicU64>)>,
}

impl Recording {
    /// Start recording `frames` frames of `scene` at `fps` from scene time `start`, at `size`,
    /// into `stem`.NNNN.png.
    #[allow(clippy::too_many_arguments)]
    pub fn start(
        gpu: &Gpu,
        scene: &Scene,
        settings: RenderSettings,
        size: (u32, u32),
        start: f32,
        fps: f32,
        frames: u64,
        camera: RecordCamera,
        stem: PathBuf,
    ) -> CliResult<Recording> {
        if let Some(dir) = stem.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| {
                CliError::runtime_msg(format!(
                    "creating the recording folder {}: {e}",
                    dir.display()
                ))
            })?;
        }
        let renderer = Renderer::new(gpu, scene, size, settings).map_err(common::render_error)?;
        Ok(Recording {
            renderer,
            start,
            fps,
            frames,
            camera,
            stem,
            state: RecordState::WarmingUp(0),
            ffmpeg: None,
        })
    }

    /// Progress in 0..=1 and a line saying where it is.
    pub fn progress(&self) -> (f32, String) {
        let n = self.frames.max(1) as f32;
        match &self.state {
            RecordState::WarmingUp(i) => (0.0, format!("warming up {}/{WARMUP}", i + 1)),
            RecordState::Rendering(i) => {
                (*i as f32 / n, format!("frame {}/{}", i + 1, self.frames))
            }
            RecordState::Encoding(i) => {
                (*i as f32 / n, format!("encoding MP4 {i}/{}", self.frames))
            }
            RecordState::Done(s) => (1.0, s.clone()),
            RecordState::Failed(s) => (1.0, s.clone()),
        }
    }

    pub fn finished(&self) -> bool {
        matches!(self.state, RecordState::Done(_) | RecordState::Failed(_))
    }

    fn input(&self, scene: &Scene, time: f32, index: u64) -> FrameInput {
        let mut input = FrameInput::from_scene(scene, time, 0, self.fps, false);
        input.frame_index = index;
        if let RecordCamera::Fixed(p) = self.camera {
            input.camera = p;
            input.prev_camera = p;
        }
        input
    }

    /// Do the next piece of work: one frame, or a look at the encoder. Errors end the recording
    /// (its state says why) but not the viewer.
    pub fn step(&mut self, gpu: &Gpu, scene: &Scene) {
        if let Err(e) = self.try_step(gpu, scene) {
            self.state = RecordState::Failed(format!("recording failed: {e}"));
        }
    }

    fn try_step(&mut self, gpu: &Gpu, scene: &Scene) -> CliResult<()> {
        match self.state.clone() {
            RecordState::WarmingUp(i) => {
                let back = (WARMUP - i) as f32 / self.fps;
                let input = self.input(scene, self.start - back, 0);
                self.renderer
                    .render(gpu, scene, &input)
                    .map_err(common::render_error)?;
                self.state = if i + 1 < WARMUP {
                    RecordState::WarmingUp(i + 1)
                } else {
                    RecordState::Rendering(0)
                };
            }
            RecordState::Rendering(i) => {
                let time = self.start + i as f32 / self.fps;
                let input = self.input(scene, time, i);
                self.renderer
                    .render(gpu, scene, &input)
                    .map_err(common::render_error)?;
                let px = seafrost::gpu::readback::read_rgba8(gpu, self.renderer.output())
                    .map_err(common::gpu_error)?;
                let (w, h) = self.renderer.size();
                common::write_png(&self.frame_path(i), w, h, &px)?;
                gpu.check_errors().map_err(common::gpu_error)?;
                self.state = if i + 1 < self.frames {
                    RecordState::Rendering(i + 1)
                } else {
                    self.encode_or_finish()
                };
            }
            RecordState::Encoding(_) => self.poll_encoder(),
            RecordState::Done(_) | RecordState::Failed(_) => {}
        }
        Ok(())
    }

    fn frame_path(&self, i: u64) -> PathBuf {
        common::sequence_path(&self.stem.with_extension("png"), i, self.frames)
    }

    fn sequence_text(&self) -> String {
        format!(
            "wrote {} frame{} to {}",
            self.frames,
            if self.frames == 1 { "" } else { "s" },
            self.frame_path(0).display()
        )
    }

    /// After the last frame: start ffmpeg when it is installed (and there is more than one
    /// frame), else finish.
    fn encode_or_finish(&mut self) -> RecordState {
        if self.frames < 2 || !ffmpeg_available() {
            let why = if self.frames < 2 {
                ""
            } else {
                " (no ffmpeg on PATH: no MP4)"
            };
            return RecordState::Done(format!("{}{why}", self.sequence_text()));
        }
        let pattern = self.stem.with_extension("%04d.png");
        let film = self.stem.with_extension("mp4");
        let spawned = Command::new("ffmpeg")
            .args([
                "-hide_banner",
                "-loglevel",
                "error",
                "-nostats",
                "-y",
                "-framerate",
            ])
            .arg(format!("{}", self.fps))
            .arg("-i")
            .arg(&pattern)
            .args([
                "-c:v",
                "libx264",
                "-pix_fmt",
                "yuv420p",
                "-progress",
                "pipe:1",
            ])
            .arg(&film)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn();
        match spawned {
            Ok(mut child) => {
                let done = Arc::new(AtomicU64::new(0));
                if let Some(out) = child.stdout.take() {
                    let done = done.clone();
                    std::thread::spawn(move || {
                        for line in std::io::BufReader::new(out).lines().map_while(Result::ok) {
                            if let Some(n) = line
                                .strip_prefix("frame=")
                                .and_then(|n| n.trim().parse().ok())
                            {
                                done.store(n, Ordering::Relaxed);
                            }
                        }
                    });
                }
                self.ffmpeg = Some((child, done));
                RecordState::Encoding(0)
            }
            Err(e) => RecordState::Failed(format!(
                "{}; ffmpeg did not start: {e}",
                self.sequence_text()
            )),
        }
    }

    fn poll_encoder(&mut self) {
        let Some((child, done)) = self.ffmpeg.as_mut() else {
            return;
        };
        match child.try_wait() {
            Ok(None) => self.state = RecordState::Encoding(done.load(Ordering::Relaxed)),
            Ok(Some(status)) => {
                let film = self.stem.with_extension("mp4");
                let mut err = String::new();
                if let Some(mut e) = child.stderr.take() {
                    let _ = std::io::Read::read_to_string(&mut e, &mut err);
                }
                self.state = if status.success() {
                    RecordState::Done(format!("{} and {}", self.sequence_text(), film.display()))
                } else {
                    RecordState::Failed(format!(
                        "{}; ffmpeg failed ({status}): {}",
                        self.sequence_text(),
                        err.trim()
                    ))
                };
                self.ffmpeg = None;
            }
            Err(e) => {
                self.state = RecordState::Failed(format!("waiting for ffmpeg: {e}"));
                self.ffmpeg = None;
            }
        }
    }
}

impl Drop for Recording {
    fn drop(&mut self) {
        // A recording abandoned half-way (the viewer closed) stops its encoder.
        if let Some((mut child, _)) = self.ffmpeg.take() {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

/// Whether `ffmpeg` is on PATH.
pub fn ffmpeg_available() -> bool {
    std::env::var_os("PATH")
        .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join("ffmpeg").is_file()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capture_names_do_not_overwrite() {
        let d = std::env::temp_dir().join(format!("seafrost-capture-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let a = next_capture_stem(&d, "island");
        assert_eq!(a, d.join("island-0001"));
        std::fs::write(a.with_extension("exr"), b"x").unwrap();
        assert_eq!(next_capture_stem(&d, "island"), d.join("island-0002"));
    }

    /// A recording writes what `seafrost render --time T --fps F` writes (the same warm-up,
    /// frame times and camera), frame for frame, then an MP4 when ffmpeg is installed; a capture
    /// writes the renderer's output as PNG and its exposed HDR as EXR.
    #[test]
    fn a_recording_is_what_render_writes_and_a_capture_is_the_view() {
        let gpu = Gpu::headless().expect("a GPU adapter (lavapipe or llvmpipe)");
        let scene = seafrost::testbed::courtyard(2);
        let d = std::env::temp_dir().join(format!("seafrost-record-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        let size = (64, 36);
        let mut rec = Recording::start(
            &gpu,
            &scene,
            RenderSettings::default(),
            size,
            1.0,
            30.0,
            3,
            RecordCamera::Path,
            d.join("rec"),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let mut steps = 0;
        while !rec.finished() {
            rec.step(&gpu, &scene);
            steps += 1;
            assert!(
                steps < 20_000,
                "the recording never finished: {:?}",
                rec.state
            );
            if matches!(rec.state, RecordState::Encoding(_)) {
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
        }
        let RecordState::Done(line) = &rec.state else {
            panic!("{:?}", rec.state)
        };
        assert!(line.contains("wrote 3 frames"), "{line}");
        // `render`'s loop (cmd/render.rs): warm-up frames back in time, then frame i at t + i/fps.
        let mut r = Renderer::new(&gpu, &scene, size, RenderSettings::default()).unwrap();
        for i in 0..WARMUP {
            let back = (WARMUP - i) as f32 / 30.0;
            let input = FrameInput::from_scene(&scene, 1.0 - back, 0, 30.0, false);
            r.render(&gpu, &scene, &input).unwrap();
        }
        for i in 0..3u64 {
            let input = FrameInput::from_scene(&scene, 1.0, i, 30.0, false);
            r.render(&gpu, &scene, &input).unwrap();
            let want = seafrost::gpu::readback::read_rgba8(&gpu, r.output()).unwrap();
            let path = d.join(format!("rec.{i:04}.png"));
            let got = image::open(&path).unwrap().to_rgba8();
            assert_eq!(got.dimensions(), size);
            let differ = got
                .as_raw()
                .iter()
                .zip(&want)
                .filter(|(a, b)| a != b)
                .count();
            assert_eq!(differ, 0, "frame {i}: {differ} bytes differ from render's");
        }
        if ffmpeg_available() {
            let mp4 = std::fs::metadata(d.join("rec.mp4"))
                .map(|m| m.len())
                .unwrap_or(0);
            assert!(mp4 > 0 && line.contains("rec.mp4"), "{line}");
        } else {
            eprintln!("ffmpeg is not installed: the MP4 was not checked");
        }
        // A capture of the last frame.
        let (png, exr) = capture(&gpu, &r, &d.join("shot")).unwrap_or_else(|e| panic!("{e}"));
        let got = image::open(&png).unwrap().to_rgba8();
        let want = seafrost::gpu::readback::read_rgba8(&gpu, r.output()).unwrap();
        assert_eq!(got.as_raw(), &want);
        let hdr = exr::prelude::read_first_rgba_layer_from_file(
            &exr,
            |res, _| vec![[0f32; 3]; res.width() * res.height()],
            |px: &mut Vec<[f32; 3]>, pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                px[pos.y() * 64 + pos.x()] = [r, g, b];
            },
        )
        .unwrap();
        let px = &hdr.layer_data.channel_data.pixels;
        assert_eq!(px.len(), 64 * 36);
        assert!(px.iter().flatten().all(|c| c.is_finite() && *c >= 0.0));
        assert!(px.iter().any(|p| p[0] > 0.05), "the linear picture is lit");
        gpu.check_errors().unwrap();
    }

    #[test]
    fn stems_are_file_name_safe() {
        assert_eq!(safe_stem("my island/v2 é"), "my_island_v2__");
        assert_eq!(safe_stem(""), "seafrost");
    }
}
