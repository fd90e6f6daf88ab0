//! The settings panel and the stats overlay.
//!
//! One collapsing section per subsystem. An effect's section is declared in its own folder,
//! beside its settings (`seafrost::schema::Panel`: a title and rows of keys), and listed once
//! in `RenderSettings::panels`; [`render_settings_ui`] draws every such section with
//! [`super::schema_ui::panel`], so a new effect needs no code here. The water, the tonemapper
//! and the grade have hand-written sections below. Every slider takes its range, scale, step
//! and label from the setting's one declaration (`seafrost::settings_struct!`), with
//! `SliderClamping::Always`, so the panel cannot produce a value that
//! `RenderSettings::validate` rejects.

use super::fly::{self, FlyCamera};
use super::schema_ui::{self, ctl, ctls, elem, elem_in, field};
use egui::{Slider, SliderClamping, Ui};
use seafrost::render::{FrameStats, RenderSettings, Tonemapper};
use seafrost::scene::{Camera, CameraPose, Sun};
use seafrost::schema::{Panel, PanelVisitor};

/// Options of the viewer itself (not of the renderer).
#[derive(Clone, Debug, PartialEq)]
pub struct ViewerOptions {
    /// Renderer resolution as a fraction of the window's physical size (the blit upscales);
    /// with the adaptive scale on, the most it renders at.
    pub render_scale: f32,
    /// Present with vsync (Fifo) or as fast as possible.
    pub vsync: bool,
    pub show_stats: bool,
    /// The frame rate motion is rendered at (`super::motion`): the scene's `[camera] fps`.
    pub nominal_fps: f32,
    /// Lower the render scale while anything moves to hold `target_fps` (`super::adaptive`).
    pub adaptive: bool,
    pub target_fps: f32,
}

impl Default for ViewerOptions {
    fn default() -> Self {
        ViewerOptions {
            render_scale: 1.0,
            vsync: true,
            show_stats: true,
            nominal_fps: 30.0,
            adaptive: true,
            target_fps: super::adaptive::DEFAULT_TARGET_FPS,
        }
    }
}

/// Scene time: playing, paused, or scrubbed.
#[derive(Clone, Debug)]
pub struct Clock {
    /// Scene time in seconds.
    pub time: f32,
    pub paused: bool,
    /// Scene seconds per wall second, 0..=4.
    pub scale: f32,
    /// Set when the time jumped (scrub, step, reset): the next frame is a cut, with no motion.
    pub jumped: bool,
}

impl Clock {
    pub fn new(time: f32) -> Clock {
        Clock {
            time,
            paused: false,
            scale: 1.0,
            jumped: true,
        }
    }

    /// Advance by `wall_dt` seconds and return the scene-time step of this frame (0 when paused).
    pub fn advance(&mut self, wall_dt: f32) -> f32 {
        if self.paused {
            return 0.0;
        }
        let dt = wall_dt.clamp(0.0, 0.25) * self.scale;
        self.time += dt;
        dt
    }
}

/// What the panel edits. Borrowed from the viewer for one UI pass.
pub struct PanelState<'a> {
    pub settings: &'a mut RenderSettings,
    /// The settings the viewer started with (the "Reset" button).
    pub initial: &'a RenderSettings,
    pub sun: &'a mut Sun,
    pub camera: &'a mut Camera,
    pub fly: &'a mut FlyCamera,
    /// The pose the last frame was rendered with (for "take over here").
    pub current_pose: CameraPose,
    pub clock: &'a mut Clock,
    pub viewer: &'a mut ViewerOptions,
    /// Largest 2D texture side the device accepts (caps shadow-map resolutions).
    pub max_texture: u32,
    /// A message to show at the top (e.g. a failed renderer re-creation).
    pub message: Option<&'a str>,
    pub scene_name: &'a str,
    /// The scene's colour grade at the current hour (None: the scene has no looks).
    pub scheduled_look: Option<&'a seafrost::post::grade::Look>,
}

/// The whole settings panel: viewer, time, camera, sun, the tools (`tools`: compare, capture),
/// then every renderer subsystem.
pub fn settings_panel(ui: &mut Ui, p: &mut PanelState<'_>, tools: impl FnOnce(&mut Ui)) {
    ui.heading(format!("seafrost — {}", p.scene_name));
    if let Some(m) = p.message {
        ui.colored_label(egui::Color32::from_rgb(255, 120, 80), m);
    }
    ui.label(
        "WASD/QE move · right-drag look · shift fast · scroll speed · space pauses · F12 saves \
         a picture · C drops a crate · Esc quits",
    );
    ui.separator();
    egui::ScrollArea::vertical()
        .auto_shrink([false, false])
        .show(ui, |ui| {
            section(ui, "Viewer", true, |ui| viewer_ui(ui, p.viewer));
            section(ui, "Time", true, |ui| {
                time_ui(ui, p.clock, p.camera.path.duration)
            });
            section(ui, "Camera", true, |ui| {
                camera_ui(ui, p.fly, p.camera, &p.current_pose)
            });
            section(ui, "Sun", true, |ui| sun_ui(ui, p.sun, p.clock.time));
            tools(ui);
            render_settings_ui(ui, p.settings, p.max_texture);
            section(ui, "Colour grading", false, |ui| {
                grade_ui(ui, &mut p.settings.grade, p.scheduled_look)
            });
            ui.separator();
            if ui.button("Reset renderer settings").clicked() {
                *p.settings = p.initial.clone();
            }
        });
}

/// Every subsystem of `RenderSettings`, one section each: the sections the effects declare
/// (`RenderSettings::panels`), then the water and the tonemapper.
pub fn render_settings_ui(ui: &mut Ui, s: &mut RenderSettings, max_texture: u32) {
    s.panels(&mut Sections { ui, max_texture });
    section(ui, "Water", false, |ui| water_ui(ui, &mut s.water));
    section(ui, "Tonemapper", false, |ui| {
        tonemap_ui(ui, &mut s.tonemapper)
    });
}

/// Draws each declared section, collapsed.
struct Sections<'a> {
    ui: &'a mut Ui,
    max_texture: u32,
}

impl PanelVisitor for Sections<'_> {
    fn section<P: Panel>(&mut self, s: &mut P) {
        let max = self.max_texture;
        section(self.ui, P::TITLE, false, |ui| schema_ui::panel(ui, s, max));
    }
}

fn section(ui: &mut Ui, title: &str, open: bool, body: impl FnOnce(&mut Ui)) {
    egui::CollapsingHeader::new(title)
        .default_open(open)
        .show(ui, body);
}

/// A clamped slider over `lo..=hi`.
fn slider(ui: &mut Ui, v: &mut f32, lo: f32, hi: f32, text: &str) -> egui::Response {
    ui.add(
        Slider::new(v, lo..=hi)
            .clamping(SliderClamping::Always)
            .text(text),
    )
}

pub fn viewer_ui(ui: &mut Ui, v: &mut ViewerOptions) {
    slider(ui, &mut v.render_scale, 0.25, 1.0, "render scale");
    ui.checkbox(&mut v.adaptive, "adaptive scale while moving");
    ui.add_enabled_ui(v.adaptive, |ui| {
        slider(ui, &mut v.target_fps, 1.0, 60.0, "target fps while moving");
    });
    slider(
        ui,
        &mut v.nominal_fps,
        1.0,
        240.0,
        "motion at fps (blur, velocity)",
    );
    ui.checkbox(&mut v.vsync, "vsync");
    ui.checkbox(&mut v.show_stats, "stats overlay");
}

pub fn time_ui(ui: &mut Ui, c: &mut Clock, path_duration: f32) {
    ui.horizontal(|ui| {
        let label = if c.paused { "Play" } else { "Pause" };
        if ui.button(label).clicked() {
            c.paused = !c.paused;
        }
        if ui.button("Step").clicked() {
            c.paused = true;
            c.time += 1.0 / 30.0;
            c.jumped = true;
        }
        if ui.button("Rewind").clicked() {
            c.time = 0.0;
            c.jumped = true;
        }
    });
    slider(ui, &mut c.scale, 0.0, 4.0, "speed ×");
    // Scrub over the camera path (at least a minute), wrapping the current time into it.
    let span = path_duration.max(60.0);
    let mut t = c.time.rem_euclid(span);
    if ui
        .add(
            Slider::new(&mut t, 0.0..=span)
                .clamping(SliderClamping::Always)
                .text("time (s)"),
        )
        .changed()
    {
        c.time = t;
        c.jumped = true;
    }
    ui.label(format!("t = {:.2} s", c.time));
}

pub fn camera_ui(ui: &mut Ui, fly: &mut FlyCamera, cam: &mut Camera, current: &CameraPose) {
    let was = fly.follow_path;
    ui.checkbox(&mut fly.follow_path, "follow the scene's camera path");
    if was && !fly.follow_path {
        fly.set_from_pose(current);
    }
    ui.add(
        Slider::new(&mut fly.speed, fly::MIN_SPEED..=fly::MAX_SPEED)
            .logarithmic(true)
            .clamping(SliderClamping::Always)
            .text("fly speed (m/s)"),
    );
    ctl(ui, cam, "fov_y_deg");
    let p = current.position;
    ui.label(format!("position {:.1} {:.1} {:.1}", p.x, p.y, p.z));
}

/// The sun (`seafrost::scene::Sun`'s schema): "hour now" edits the time of day so that the
/// hour at the current time is the one set.
pub fn sun_ui(ui: &mut Ui, sun: &mut Sun, time: f32) {
    let tod = field::<Sun>("time_of_day");
    let mut hour = sun.hour_at(time);
    let (lo, hi) = (tod.min, tod.max);
    if slider(ui, &mut hour, lo, hi, tod.label).changed() {
        sun.time_of_day = (hour - sun.hours_per_second * time).rem_euclid(24.0);
    }
    ctls(
        ui,
        sun,
        &[
            "hours_per_second",
            "azimuth_deg",
            "max_elevation_deg",
            "intensity",
        ],
    );
}

pub fn tonemap_ui(ui: &mut Ui, t: &mut Tonemapper) {
    ui.radio_value(t, Tonemapper::AcesFitted, "ACES (Narkowicz fit)");
    ui.radio_value(t, Tonemapper::Hable, "Hable (Uncharted 2)");
    ui.radio_value(t, Tonemapper::Reinhard, "Reinhard (extended, luminance)");
}

/// `post.grade`: on/off, and a live look that replaces the scene's looks by hour (it starts
/// from the scene's look of the current hour), with every operation of the look (each part's
/// sliders from its schema: `Sharpen`, `Levels`, ... are `settings_struct!`s) and a button that
/// writes it as a look file (`seafrost grade --look`, scene `[grade] look`).
pub fn grade_ui(
    ui: &mut Ui,
    g: &mut seafrost::post::grade::GradeSettings,
    scheduled: Option<&seafrost::post::grade::Look>,
) {
    use seafrost::post::grade::{Levels, Look};
    ui.checkbox(&mut g.enabled, "enabled");
    let mut live = g.look.is_some();
    if ui
        .checkbox(
            &mut live,
            "edit a look live (replaces the scene's looks by hour)",
        )
        .changed()
    {
        g.look = live.then(|| scheduled.cloned().unwrap_or_default());
    }
    if !live {
        ui.label(if scheduled.is_some() {
            "the scene's look of the current hour"
        } else {
            "the scene has no looks: identity"
        });
    }
    let Some(look) = &mut g.look else { return };
    ui.add_enabled_ui(g.enabled, |ui| {
        ctl(ui, &mut look.sharpen, "amount");
        ui.label("levels");
        let l = &mut look.levels;
        ctls(ui, l, &["in_black", "in_white"]);
        // Keep the input range valid (in_white − in_black ≥ 1/255) while dragging.
        let gap = Levels::MIN_INPUT_RANGE * 1.01;
        l.in_white = l.in_white.max((l.in_black + gap).min(1.0));
        l.in_black = l.in_black.min(l.in_white - gap);
        ctls(ui, l, &["gamma", "out_black", "out_white"]);
        ui.label("adjust");
        ctls(
            ui,
            &mut look.adjust,
            &["brightness", "contrast", "saturation"],
        );
        ui.label("selective colour (CMYK)");
        let sel = &mut look.selective;
        ctl(ui, sel, "color");
        for (i, name) in ["cyan", "magenta", "yellow", "black"].iter().enumerate() {
            elem(ui, sel, "cmyk", i, |_| name.to_string());
        }
        ui.label("photo filter");
        ctls(ui, &mut look.photo_filter, &["color", "density"]);
        ui.label("grain");
        ctls(ui, &mut look.grain, &["amount", "luma_weight"]);
        if let Some(lut) = &mut look.lut {
            ctl(ui, lut, "mix");
        }
        ui.horizontal(|ui| {
            if ui.button("Save as viewer-look.toml").clicked() {
                match std::fs::write("viewer-look.toml", look.to_toml()) {
                    Ok(()) => eprintln!("seafrost view: look written to viewer-look.toml"),
                    Err(e) => eprintln!("seafrost view: cannot write viewer-look.toml: {e}"),
                }
            }
            if ui.button("Identity").clicked() {
                *look = Look::default();
            }
        });
    });
}

/// `seafrost::water::WaterSettings` (ranges as validated there). The simulation
/// (`water.ocean`) and the grid need a new water: they are left to the scene file.
pub fn water_ui(ui: &mut Ui, s: &mut seafrost::water::WaterSettings) {
    ctl(ui, s, "enabled");
    ui.label("ocean and grid: scene file only ([render.water.ocean], [render.water.grid])");
    ui.add_enabled_ui(s.enabled, |ui| {
        ui.strong("Refraction");
        ctl(ui, s, "refraction");
        ui.add_enabled_ui(s.refraction, |ui| {
            ctls(ui, s, &["refraction_strength", "dispersion"]);
            ui.add_enabled_ui(s.dispersion, |ui| ctl(ui, s, "dispersion_amount"));
        });
        ctls(
            ui,
            s,
            &["absorption", "scatter_color", "crest_scatter", "soft_depth"],
        );

        ui.strong("Reflection");
        ctls(ui, s, &["reflection", "reflection_distortion"]);
        ui.add_enabled_ui(s.reflection, |ui| {
            ctls(
                ui,
                s,
                &[
                    "reflection_scale",
                    "reflection_blur",
                    "reflection_max_age",
                    "reflection_move",
                    "reflection_turn",
                    "reflection_min_size",
                    "reflection_clip_offset",
                ],
            );
        });
        ctl(ui, s, "glitter_roughness");

        ui.strong("Caustics");
        ctl(ui, s, "caustics");
        ui.add_enabled_ui(s.caustics, |ui| {
            ctls(
                ui,
                s,
                &[
                    "caustics_intensity",
                    "caustics_scale",
                    "caustics_depth_fade",
                    "caustics_dispersion",
                    "wet_height",
                    "wet_darkening",
                ],
            );
        });

        ui.strong("Foam");
        ctls(ui, s, &["foam_waves", "foam_shore"]);
        ui.add_enabled_ui(s.foam_waves || s.foam_shore, |ui| {
            ctls(
                ui,
                s,
                &[
                    "foam_height",
                    "foam_jacobian",
                    "foam_shore_width",
                    "foam_strength",
                ],
            );
        });

        ui.strong("Detail normals");
        ctl(ui, s, "detail");
        ui.add_enabled_ui(s.detail, |ui| {
            ctl(ui, s, "detail_strength");
            for (i, l) in s.detail_layers.iter_mut().enumerate() {
                let f = field::<seafrost::water::DetailLayer>("weight");
                ui.add(
                    Slider::new(&mut l.weight, f.range())
                        .clamping(SliderClamping::Always)
                        .text(format!("layer {i} {}", f.label)),
                );
            }
        });

        ui.strong("Surface");
        // fade start ≤ fade end is part of validity: each slider's range stops at the other.
        let end = s.displacement_fade[1];
        elem_in(ui, s, "displacement_fade", 0, f32::NEG_INFINITY, end, |l| {
            format!("{l} from")
        });
        let start = s.displacement_fade[0];
        elem_in(ui, s, "displacement_fade", 1, start, f32::INFINITY, |l| {
            format!("{l} gone at")
        });
    });
}

/// `seafrost::frozen::FrostSettings` (ranges as validated there).
/// Frame timings the overlay shows (smoothed by the caller).
#[derive(Clone, Copy, Debug)]
pub struct Timings {
    /// Wall time between frames.
    pub frame_ms: f64,
    /// CPU time of one frame: update, UI, recording and submission.
    pub cpu_ms: f64,
    /// Sum of the per-pass GPU times, when the adapter has timestamps.
    pub gpu_ms: Option<f64>,
    /// The render scale of the last frame, whether the adaptive scale is on, and whether the
    /// last frame held the settled picture instead of rendering.
    pub scale: f32,
    pub adaptive: bool,
    pub held: bool,
}

/// The stats overlay: frame times, draw calls, triangles, and one row per pass. Small text, so
/// that it stays out of the way on small windows.
pub fn stats_ui(
    ui: &mut Ui,
    adapter: &str,
    size: (u32, u32),
    t: &Timings,
    stats: &FrameStats,
    gpu_times: &[(String, f64)],
) {
    ui.style_mut().override_text_style = Some(egui::TextStyle::Small);
    ui.spacing_mut().interact_size.y = 0.0; // table rows as tall as their text
    ui.label(adapter);
    let fps = if t.frame_ms > 0.0 {
        1000.0 / t.frame_ms
    } else {
        0.0
    };
    ui.label(format!(
        "{}×{} · frame {:.2} ms · {fps:.1} fps",
        size.0, size.1, t.frame_ms
    ));
    ui.label(format!(
        "render scale {:.2}{}{}",
        t.scale,
        if t.adaptive { " (adaptive)" } else { "" },
        if t.held {
            " · settled, not re-rendering"
        } else {
            ""
        }
    ));
    let gpu = t
        .gpu_ms
        .map(|g| format!("{g:.2} ms"))
        .unwrap_or_else(|| "n/a".into());
    ui.strong(format!("CPU {:.2} ms · GPU {gpu}", t.cpu_ms));
    ui.label(format!(
        "{} draw calls · {} triangles",
        stats.total_draw_calls(),
        group_thousands(stats.total_triangles())
    ));
    // The table grows with every effect: at most 40% of the window, scrolling beyond.
    let max_h = (ui.ctx().content_rect().height() * 0.4).max(60.0);
    egui::ScrollArea::vertical()
        .max_height(max_h)
        .show(ui, |ui| pass_table(ui, stats, gpu_times));
    egui::CollapsingHeader::new("counters")
        .default_open(false)
        .show(ui, |ui| {
            for (k, v) in &stats.counters {
                ui.label(format!("{k}: {v}"));
            }
            for (k, v) in &stats.cpu_ms {
                ui.label(format!("{k}: {v:.2} ms"));
            }
        });
}

fn pass_table(ui: &mut Ui, stats: &FrameStats, gpu_times: &[(String, f64)]) {
    egui::Grid::new("passes")
        .striped(true)
        .num_columns(4)
        .spacing([10.0, 1.0])
        .show(ui, |ui| {
            for h in ["pass", "draws", "triangles", "GPU ms"] {
                ui.strong(h);
            }
            ui.end_row();
            for p in stats.passes.iter().filter(|p| p.ran) {
                ui.label(&p.name);
                ui.label(p.draw_calls.to_string());
                ui.label(group_thousands(p.triangles));
                ui.label(
                    pass_gpu_ms(gpu_times, &p.name)
                        .map(|g| format!("{g:.3}"))
                        .unwrap_or_else(|| "n/a".into()),
                );
                ui.end_row();
            }
        });
}

/// GPU milliseconds of `pass` (summed if the profiler reported it more than once).
pub fn pass_gpu_ms(gpu_times: &[(String, f64)], pass: &str) -> Option<f64> {
    let mut it = gpu_times.iter().filter(|(n, _)| n == pass).peekable();
    it.peek()?;
    Some(it.map(|(_, t)| t).sum())
}

/// Total GPU milliseconds of a frame: the sum of its pass times, `None` without timestamps.
pub fn total_gpu_ms(gpu_times: &[(String, f64)]) -> Option<f64> {
    if gpu_times.is_empty() {
        None
    } else {
        Some(gpu_times.iter().map(|(_, t)| t).sum())
    }
}

fn group_thousands(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, ch) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(ch);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thousands() {
        assert_eq!(group_thousands(0), "0");
        assert_eq!(group_thousands(999), "999");
        assert_eq!(group_thousands(1000), "1,000");
        assert_eq!(group_thousands(1234567), "1,234,567");
    }

    #[test]
    fn gpu_sums() {
        let t = vec![("a".to_string(), 1.0), ("b".to_string(), 2.5)];
        assert_eq!(total_gpu_ms(&t), Some(3.5));
        assert_eq!(total_gpu_ms(&[]), None);
        assert_eq!(pass_gpu_ms(&t, "b"), Some(2.5));
        assert_eq!(pass_gpu_ms(&t, "c"), None);
    }

    #[test]
    fn clock_pauses_and_scales() {
        let mut c = Clock::new(0.0);
        c.scale = 2.0;
        assert_eq!(c.advance(0.1), 0.2);
        c.paused = true;
        assert_eq!(c.advance(0.1), 0.0);
        assert!((c.time - 0.2).abs() < 1e-6);
    }

    /// The whole panel and the overlay run headlessly (no window, no GPU) for a few frames and
    /// leave the default settings valid.
    #[test]
    fn panel_runs_headlessly() {
        let ctx = egui::Context::default();
        let mut settings = RenderSettings::default();
        let initial = settings.clone();
        let mut sun = Sun::default();
        let mut camera = Camera::default();
        let mut fly = FlyCamera::new();
        let mut clock = Clock::new(0.0);
        let mut viewer = ViewerOptions::default();
        let mut tools = super::super::tools::Tools::default();
        for _ in 0..3 {
            let out = ctx.run_ui(egui::RawInput::default(), |ui| {
                let mut p = PanelState {
                    settings: &mut settings,
                    initial: &initial,
                    sun: &mut sun,
                    camera: &mut camera,
                    fly: &mut fly,
                    current_pose: CameraPose {
                        position: glam::Vec3::ZERO,
                        target: glam::Vec3::NEG_Z,
                        roll: 0.0,
                    },
                    clock: &mut clock,
                    viewer: &mut viewer,
                    max_texture: 2048,
                    message: Some("hello"),
                    scene_name: "test",
                    scheduled_look: None,
                };
                // The tools' sections too (collapsed), with a recording in progress.
                settings_panel(ui, &mut p, |ui| {
                    let mut message = None;
                    let actions = super::super::tools::tools_ui(
                        ui,
                        &mut tools,
                        Some((0.5, "frame 3/6".into())),
                        None,
                        &mut message,
                    );
                    assert!(actions.is_empty(), "nothing was clicked");
                });
                stats_ui(
                    ui,
                    "adapter",
                    (320, 180),
                    &Timings {
                        frame_ms: 16.0,
                        cpu_ms: 3.0,
                        gpu_ms: None,
                        scale: 0.5,
                        adaptive: true,
                        held: false,
                    },
                    &FrameStats::default(),
                    &[],
                );
            });
            out.drop_without_applying_deltas();
        }
        settings.validate().unwrap();
    }

    /// The grade section starts a live look from the scene's and leaves it valid.
    #[test]
    fn grade_section_runs() {
        let ctx = egui::Context::default();
        let mut g = seafrost::post::grade::GradeSettings::default();
        let mut start = seafrost::post::grade::Look::default();
        start.adjust.contrast = 1.3;
        start.levels.in_black = 0.5;
        start.levels.in_white = 0.5;
        g.look = Some(start);
        for _ in 0..2 {
            let out = ctx.run_ui(egui::RawInput::default(), |ui| grade_ui(ui, &mut g, None));
            out.drop_without_applying_deltas();
        }
        g.validate().unwrap();
        assert_eq!(g.look.as_ref().unwrap().adjust.contrast, 1.3);
    }

    /// Every renderer section (collapsed in the panel test above) runs, so every key the
    /// panel names is in its settings' schema, and leaves valid settings.
    #[test]
    fn every_settings_section_runs() {
        let ctx = egui::Context::default();
        let mut s = RenderSettings::default();
        for _ in 0..2 {
            let out = ctx.run_ui(egui::RawInput::default(), |ui| {
                // Open, as the sections collapse by default.
                struct Open<'a>(&'a mut Ui);
                impl PanelVisitor for Open<'_> {
                    fn section<P: Panel>(&mut self, s: &mut P) {
                        schema_ui::panel(self.0, s, 2048);
                    }
                }
                s.panels(&mut Open(ui));
                tonemap_ui(ui, &mut s.tonemapper);
            });
            out.drop_without_applying_deltas();
        }
        s.validate().unwrap();
        assert_eq!(s, RenderSettings::default());
    }

    /// The water and frost sections (collapsed in the panel test above) run and leave valid
    /// settings, also from the edges of their ranges.
    #[test]
    fn water_and_frost_sections_run() {
        let ctx = egui::Context::default();
        let mut settings = RenderSettings::default();
        settings.water.reflection_scale = 0.125;
        settings.water.displacement_fade = [5.0, 5.0];
        settings.frost.glitter_exponent = 4096.0;
        for _ in 0..2 {
            let out = ctx.run_ui(egui::RawInput::default(), |ui| {
                water_ui(ui, &mut settings.water);
                schema_ui::panel(ui, &mut settings.frost, 2048);
            });
            out.drop_without_applying_deltas();
        }
        settings.validate().unwrap();
    }
}
