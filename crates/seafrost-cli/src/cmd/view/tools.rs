//! The panel's tools for artists: looks side by side, capture, record, camera bookmarks and
//! scopes. The sections only ask for work ([`Action`]); the viewer does it between frames.

use super::split::{self, Split};

/// Work a tools section asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Save the 3D view as PNG and EXR.
    Capture,
    /// Start recording [`Tools::record_frames`] frames.
    Record,
    /// Abandon the recording.
    StopRecord,
    /// Save the current camera as a key of the scene's flight.
    Bookmark,
    /// Drop a crate 2 m above the water in front of the camera (key C).
    DropCrate,
}

pub struct Tools {
    pub split: Split,
    /// Where captures and recordings go (relative to the working folder).
    pub capture_dir: String,
    /// Frames of a recording.
    pub record_frames: u32,
    pub show_scopes: bool,
    /// The last thing written, to show under the buttons.
    pub last_written: Option<String>,
}

impl Default for Tools {
    fn default() -> Self {
        Tools {
            split: Split::default(),
            capture_dir: "captures".into(),
            record_frames: 90,
            show_scopes: false,
            last_written: None,
        }
    }
}

/// What the capture section shows about a recording in progress: progress 0..=1 and a line.
pub type Progress = Option<(f32, String)>;

/// The "Compare" and "Capture" sections. `scene_file`: the scene's file, if it has one (a
/// bookmark needs it).
pub fn tools_ui(
    ui: &mut egui::Ui,
    t: &mut Tools,
    recording: Progress,
    scene_file: Option<&std::path::Path>,
    message: &mut Option<String>,
) -> Vec<Action> {
    let mut actions = Vec::new();
    egui::CollapsingHeader::new("Floating bodies")
        .default_open(false)
        .show(ui, |ui| {
            if ui
                .button("Drop a crate (C): 2 m above the water, in front of the camera")
                .clicked()
            {
                actions.push(Action::DropCrate);
            }
        });
    egui::CollapsingHeader::new("Compare looks")
        .default_open(false)
        .show(ui, |ui| {
            split::split_ui(ui, &mut t.split, message);
            ui.checkbox(
                &mut t.show_scopes,
                "scopes (luma histogram, RGB parade, vectorscope)",
            );
        });
    egui::CollapsingHeader::new("Capture")
        .default_open(false)
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.label("folder");
                ui.add(egui::TextEdit::singleline(&mut t.capture_dir).desired_width(180.0));
            });
            if ui.button("Save picture (F12): PNG + linear EXR").clicked() {
                actions.push(Action::Capture);
            }
            ui.horizontal(|ui| {
                ui.add(
                    egui::DragValue::new(&mut t.record_frames)
                        .range(1..=seafrost::limits::MAX_FRAMES.min(100_000) as u32)
                        .suffix(" frames"),
                );
                match &recording {
                    None => {
                        if ui.button("Record").clicked() {
                            actions.push(Action::Record);
                        }
                    }
                    Some(_) => {
                        if ui.button("Stop").clicked() {
                            actions.push(Action::StopRecord);
                        }
                    }
                }
            });
            if let Some((p, line)) = &recording {
                ui.add(egui::ProgressBar::new(*p).text(line.as_str()));
            }
            let bookmark = ui.add_enabled(
                scene_file.is_some(),
                egui::Button::new("Save camera as a key of the flight"),
            );
            if bookmark.clicked() {
                actions.push(Action::Bookmark);
            }
            if scene_file.is_none() {
                ui.label("(a built-in scene has no file to save keys into)");
            }
            if let Some(w) = &t.last_written {
                ui.label(w.as_str());
            }
        });
    actions
}
