//! Looks side by side: a split view with a draggable divider. Left of it, the frame as the
//! renderer graded it (look A: the scene's look at this hour, or the panel's live edit); right
//! of it, the same frame before grading, or graded with look B (a look file, or one of the
//! project's looks). The seed closes with exactly such comparison images.
//!
//! Both sides come from one rendered frame. When the renderer grades, its tonemapped, ungraded
//! image is in its LDR target ([`Slot::Ldr`]); otherwise its output is that image. The viewer
//! grades it again with look B into a texture of its own (`GradePass`, the renderer's own
//! grading pass). The B side is not anti-aliased by `post.fxaa` (which runs after the
//! renderer's grade only).

use seafrost::frame::names;
use seafrost::frame::targets::Slot;
use seafrost::gpu::Gpu;
use seafrost::post::grade::{GradePass, Look};
use seafrost::render::Renderer;
use std::path::Path;

/// What the right side shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compare {
    Off,
    /// The frame before grading.
    Ungraded,
    /// The frame graded with look B.
    LookB,
}

/// The project's looks, offered as look B.
pub const PROJECT_LOOKS: [&str; 4] = ["day.toml", "sunset.toml", "night.toml", "crysis.toml"];

pub struct Split {
    pub compare: Compare,
    /// The divider's place, as a fraction of the window's width.
    pub divider: f32,
    /// Look B and its name.
    pub look_b: Option<(Look, String)>,
    /// The path typed into the panel for look B.
    pub look_b_path: String,
    grade: Option<GradePass>,
    /// Why look B is not shown (a pass that refused the textures), for the panel.
    pub error: Option<String>,
    target: Option<wgpu::Texture>,
}

impl Default for Split {
    fn default() -> Self {
        Split {
            compare: Compare::Off,
            divider: 0.5,
            look_b: None,
            look_b_path: String::new(),
            grade: None,
            error: None,
            target: None,
        }
    }
}

/// What the blit draws on each side this frame.
pub enum Sides<'a> {
    /// One picture over the whole window.
    Single,
    /// `left` left of the divider's pixel column, `right` from it on.
    Split {
        left: &'a wgpu::Texture,
        right: &'a wgpu::Texture,
    },
}

impl Split {
    /// Forget the GPU objects (after a device loss; they are made again on use).
    pub fn drop_gpu(&mut self) {
        self.grade = None;
        self.target = None;
    }

    pub fn on(&self) -> bool {
        self.compare != Compare::Off
    }

    /// Load look B from a file (relative paths from the working folder) or by a project look's
    /// name.
    pub fn load_look_b(&mut self, name_or_path: &str) -> Result<(), String> {
        let name = name_or_path.trim();
        let look = match seafrost::scene_file::embedded_look(name) {
            Some(src) if !Path::new(name).exists() => {
                Look::from_toml_str(src, Path::new(".")).map_err(|e| format!("{name}: {e}"))?
            }
            _ => Look::load(Path::new(name)).map_err(|e| e.to_string())?,
        };
        self.look_b = Some((look, name.to_string()));
        self.compare = Compare::LookB;
        Ok(())
    }

    /// Record the right side of the frame the renderer just drew, and say what to draw where.
    pub fn record<'a>(
        &'a mut self,
        gpu: &Gpu,
        renderer: &'a Renderer,
        frame_index: u64,
    ) -> Sides<'a> {
        if !self.on() {
            return Sides::Single;
        }
        let graded = renderer
            .stats
            .passes
            .iter()
            .any(|p| p.name == names::GRADE && p.ran);
        let left = renderer.output();
        // The ungraded image: the LDR target when a grade ran, else the output itself.
        let (base, base_view) = match renderer.targets().current(Slot::Ldr) {
            Some((t, v)) if graded => (t, v.clone()),
            _ => (left, left.create_view(&Default::default())),
        };
        let look = match (&self.compare, &self.look_b) {
            (Compare::LookB, Some((look, _))) if !look.is_identity() => look,
            _ => return Sides::Split { left, right: base },
        };
        let size = renderer.size();
        let stale = self
            .target
            .as_ref()
            .is_none_or(|t| (t.width(), t.height()) != size);
        if stale {
            self.target = Some(gpu.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("view.split.b"),
                size: wgpu::Extent3d {
                    width: size.0,
                    height: size.1,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba8Unorm,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING
                    | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            }));
        }
        let target = self.target.as_ref().expect("made above");
        if self.grade.is_none() {
            match GradePass::new(gpu, wgpu::TextureFormat::Rgba8Unorm) {
                Ok(p) => self.grade = Some(p),
                Err(e) => {
                    self.error = Some(format!("look B cannot be applied: {e}"));
                    return Sides::Split { left, right: base };
                }
            }
        }
        let pass = self.grade.as_mut().expect("made above");
        let mut enc = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("view.split"),
            });
        let out = target.create_view(&Default::default());
        let recorded = pass.record(
            gpu,
            &mut enc,
            &base_view,
            &out,
            size,
            look,
            frame_index as u32,
        );
        gpu.queue.submit([enc.finish()]);
        match recorded {
            Ok(_) => {
                self.error = None;
                Sides::Split {
                    left,
                    right: target,
                }
            }
            Err(e) => {
                self.error = Some(format!("look B cannot be applied: {e}"));
                Sides::Split { left, right: base }
            }
        }
    }

    /// The label of each side, for the overlay.
    pub fn labels(&self) -> (&str, String) {
        let right = match (&self.compare, &self.look_b) {
            (Compare::LookB, Some((_, name))) => format!("B: {name}"),
            (Compare::LookB, None) => "B: (load a look)".into(),
            _ => "ungraded".into(),
        };
        ("A: graded", right)
    }
}

/// The split panel section.
pub fn split_ui(ui: &mut egui::Ui, s: &mut Split, message: &mut Option<String>) {
    ui.horizontal(|ui| {
        ui.radio_value(&mut s.compare, Compare::Off, "off");
        ui.radio_value(&mut s.compare, Compare::Ungraded, "before/after");
        ui.radio_value(&mut s.compare, Compare::LookB, "look A/B");
    });
    if let Some(e) = &s.error {
        ui.colored_label(egui::Color32::from_rgb(255, 120, 80), e);
    }
    if s.on() {
        ui.add(
            egui::Slider::new(&mut s.divider, 0.0..=1.0)
                .clamping(egui::SliderClamping::Always)
                .text("divider"),
        );
    }
    ui.horizontal(|ui| {
        ui.label("look B");
        egui::ComboBox::from_id_salt("look_b")
            .selected_text(
                s.look_b
                    .as_ref()
                    .map_or("none", |(_, n)| n.as_str())
                    .to_string(),
            )
            .show_ui(ui, |ui| {
                for name in PROJECT_LOOKS {
                    if ui.selectable_label(false, name).clicked() {
                        *message = s.load_look_b(name).err();
                    }
                }
            });
    });
    ui.horizontal(|ui| {
        ui.add(
            egui::TextEdit::singleline(&mut s.look_b_path)
                .hint_text("a look file")
                .desired_width(180.0),
        );
        if ui.button("Load").clicked() {
            let p = s.look_b_path.clone();
            *message = s.load_look_b(&p).err();
        }
    });
}

/// Where the divider falls, in pixels of a window `width` wide.
pub fn divider_px(divider: f32, width: u32) -> u32 {
    ((divider.clamp(0.0, 1.0) * width as f32).round() as u32).min(width)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn divider_in_pixels() {
        assert_eq!(divider_px(0.5, 641), 321);
        assert_eq!(divider_px(-1.0, 640), 0);
        assert_eq!(divider_px(2.0, 640), 640);
    }

    #[test]
    fn project_looks_load_and_bad_files_are_errors() {
        let mut s = Split::default();
        for name in PROJECT_LOOKS {
            s.load_look_b(name)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(s.compare, Compare::LookB);
        }
        let d = std::env::temp_dir().join(format!("seafrost-split-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let bad = d.join("bad.toml");
        std::fs::write(&bad, "[adjust]\nsaturation = 99.0\n").unwrap();
        let e = s.load_look_b(bad.to_str().unwrap()).unwrap_err();
        assert!(e.contains("bad.toml") && e.contains("saturation"), "{e}");
        let e = s.load_look_b("/no/such/look.toml").unwrap_err();
        assert!(e.contains("look.toml"), "{e}");
    }
}
