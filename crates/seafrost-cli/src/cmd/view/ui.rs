//! The viewer's egui pass: the settings panel (with the tools), the stats overlay, the split
//! view's divider and the scopes window.

use super::Viewer;
use super::panel::{self, PanelState, Timings};
use super::tools::{self, Action};
use seafrost::scene::{CameraPose, Scene};

impl Viewer {
    /// Run egui for this frame. Returns its output and the work the panel asked for.
    pub(super) fn run_ui(
        &mut self,
        pose_before_ui: CameraPose,
        frame_ms: f64,
    ) -> (egui::FullOutput, Vec<Action>) {
        let raw = self.egui_state.take_egui_input(&self.window);
        let stats_timings = Timings {
            frame_ms: self.timings.frame_ms.unwrap_or(frame_ms),
            cpu_ms: self.timings.cpu_ms.unwrap_or(0.0),
            gpu_ms: self.timings.gpu_ms,
            scale: self.adaptive.current(),
            adaptive: self.options.adaptive,
            held: !self.rendered_last,
        };
        let max_texture = self.gpu.limits.max_texture_dimension_2d;
        let recording = self.recording.as_ref().map(|r| r.progress());
        let mut actions = Vec::new();
        let Viewer {
            renderer,
            initial_settings,
            scene,
            fly,
            clock,
            options,
            message,
            adapter_label,
            egui_ctx,
            tools,
            scene_path,
            scopes,
            ..
        } = self;
        let rsize = renderer.size();
        let stats = renderer.stats.clone();
        let gpu_times = renderer.gpu_times.clone();
        let gpu_available = !gpu_times.is_empty();
        let scene_name = scene.name.clone();
        // The scene's look at the current hour: where a live grade edit starts from.
        let scheduled_look = renderer
            .settings
            .grade
            .looks
            .as_ref()
            .map(|l| l.sample(scene.sun.hour_at(clock.time)));
        let Scene { sun, camera, .. } = scene;
        let full = egui_ctx.run_ui(raw, |ui| {
            egui::Panel::left("settings")
                .default_size(340.0)
                .resizable(true)
                .show(ui, |ui| {
                    let shown = message.clone();
                    let mut p = PanelState {
                        settings: &mut renderer.settings,
                        initial: initial_settings,
                        sun,
                        camera,
                        fly,
                        current_pose: pose_before_ui,
                        clock,
                        viewer: options,
                        max_texture,
                        message: shown.as_deref(),
                        scene_name: &scene_name,
                        scheduled_look: scheduled_look.as_ref(),
                    };
                    panel::settings_panel(ui, &mut p, |ui| {
                        actions = tools::tools_ui(
                            ui,
                            tools,
                            recording.clone(),
                            scene_path.as_deref(),
                            message,
                        );
                    });
                });
            if options.show_stats {
                // Translucent, so that the scene shows through on small windows.
                let frame =
                    egui::Frame::window(ui.style()).fill(egui::Color32::from_black_alpha(150));
                egui::Window::new("Stats")
                    .anchor(egui::Align2::RIGHT_TOP, [-8.0, 8.0])
                    .frame(frame)
                    .resizable(false)
                    .collapsible(true)
                    .show(ui.ctx(), |ui| {
                        let t = Timings {
                            gpu_ms: if gpu_available {
                                stats_timings.gpu_ms
                            } else {
                                None
                            },
                            ..stats_timings
                        };
                        panel::stats_ui(ui, adapter_label, rsize, &t, &stats, &gpu_times);
                    });
            }
            if tools.split.on() {
                divider_ui(ui.ctx(), &mut tools.split);
            }
            if tools.show_scopes {
                scopes.window(ui.ctx());
            }
        });
        (full, actions)
    }
}

/// The split view's divider: a vertical line over the scene that can be dragged, with the
/// sides' names at its top.
fn divider_ui(ctx: &egui::Context, split: &mut super::split::Split) {
    let screen = ctx.content_rect();
    let x = screen.left() + split.divider.clamp(0.0, 1.0) * screen.width();
    let (left, right) = split.labels();
    let left = left.to_string();
    egui::Area::new(egui::Id::unique("split-divider"))
        .order(egui::Order::Foreground)
        .fixed_pos(egui::pos2(x - 6.0, screen.top()))
        .show(ctx, |ui| {
            let (rect, resp) =
                ui.allocate_exact_size(egui::vec2(12.0, screen.height()), egui::Sense::drag());
            if resp.dragged() {
                let nx = x + resp.drag_delta().x;
                split.divider = ((nx - screen.left()) / screen.width()).clamp(0.0, 1.0);
            }
            let p = ui.painter();
            let stroke = egui::Stroke::new(
                if resp.hovered() || resp.dragged() {
                    3.0
                } else {
                    1.5
                },
                egui::Color32::from_white_alpha(220),
            );
            p.line_segment([rect.center_top(), rect.center_bottom()], stroke);
            if resp.hovered() {
                ui.ctx().set_cursor_icon(egui::CursorIcon::ResizeHorizontal);
            }
        });
    let label = |id: &str, pos: egui::Pos2, align: egui::Align2, text: &str| {
        egui::Area::new(egui::Id::unique(id))
            .order(egui::Order::Foreground)
            .pivot(align)
            .fixed_pos(pos)
            .interactable(false)
            .show(ctx, |ui| {
                egui::Frame::new()
                    .fill(egui::Color32::from_black_alpha(160))
                    .inner_margin(4.0)
                    .show(ui, |ui| ui.label(text));
            });
    };
    let y = screen.bottom() - 8.0;
    label(
        "split-a",
        egui::pos2(x - 10.0, y),
        egui::Align2::RIGHT_BOTTOM,
        &left,
    );
    label(
        "split-b",
        egui::pos2(x + 10.0, y),
        egui::Align2::LEFT_BOTTOM,
        &right,
    );
}
