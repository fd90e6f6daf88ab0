//! The scopes window: a luma histogram, an RGB parade and a vectorscope of the graded frame.
//!
//! The counts are computed on the GPU (`seafrost::post::scopes`, which has a CPU twin and tests
//! against it) from the renderer's output each rendered frame, and read back without waiting:
//! a frame requests a copy, a later frame takes it. So the scopes lag the picture by a frame or
//! two, and never stall it. The counts become three small pictures on the CPU
//! (`scope_images`), uploaded as egui textures.

use seafrost::gpu::Gpu;
use seafrost::post::scopes::{ScopeImage, Scopes, scope_images};

#[derive(Default)]
pub struct ScopesView {
    gpu: Option<Scopes>,
    /// Luma, parade, vectorscope, as egui textures (made on the first counts).
    textures: Option<[egui::TextureHandle; 3]>,
    /// New pictures to upload in the next egui pass.
    fresh: Option<[ScopeImage; 3]>,
    /// Why the scopes cannot run (shown in the window).
    error: Option<String>,
}

fn color_image(i: &ScopeImage) -> egui::ColorImage {
    egui::ColorImage::from_rgba_unmultiplied([i.width as usize, i.height as usize], &i.rgba)
}

impl ScopesView {
    pub fn new() -> ScopesView {
        ScopesView::default()
    }

    /// Count `src` (the renderer's output, just rendered) and ask for the counts.
    pub fn record(&mut self, gpu: &Gpu, src: &wgpu::Texture) {
        let scopes = self.gpu.get_or_insert_with(|| Scopes::new(gpu));
        if scopes.read_pending() {
            return; // the last counts are still on their way; skip this frame's
        }
        let mut enc = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("view.scopes"),
            });
        match scopes.record(gpu, &mut enc, src) {
            Ok(()) => {
                gpu.queue.submit([enc.finish()]);
                scopes.request_read(gpu);
                self.error = None;
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Whether nothing was counted yet (a held picture still needs its first counts).
    pub fn needs_counts(&self) -> bool {
        self.textures.is_none()
            && self.fresh.is_none()
            && !self.gpu.as_ref().is_some_and(Scopes::read_pending)
    }

    /// Take counts that have arrived (never waits).
    pub fn poll(&mut self, gpu: &Gpu) {
        if let Some(counts) = self.gpu.as_mut().and_then(|s| s.try_take(gpu)) {
            let i = scope_images(&counts);
            self.fresh = Some([i.luma, i.parade, i.vectorscope]);
        }
    }

    /// The scopes window.
    pub fn window(&mut self, ctx: &egui::Context) {
        if let Some(fresh) = self.fresh.take() {
            let opts = egui::TextureOptions::LINEAR;
            match &mut self.textures {
                Some(t) => {
                    for (h, i) in t.iter_mut().zip(&fresh) {
                        h.set(color_image(i), opts);
                    }
                }
                None => {
                    let [a, b, c] = &fresh;
                    self.textures = Some([
                        ctx.load_texture("scope-luma", color_image(a), opts),
                        ctx.load_texture("scope-parade", color_image(b), opts),
                        ctx.load_texture("scope-vector", color_image(c), opts),
                    ]);
                }
            }
        }
        let frame =
            egui::Frame::window(&ctx.global_style()).fill(egui::Color32::from_black_alpha(200));
        egui::Window::new("Scopes")
            .anchor(egui::Align2::RIGHT_BOTTOM, [-8.0, -8.0])
            .frame(frame)
            .resizable(false)
            .collapsible(true)
            .show(ctx, |ui| {
                if let Some(e) = &self.error {
                    ui.colored_label(egui::Color32::from_rgb(255, 120, 80), e);
                }
                let Some([luma, parade, vector]) = &self.textures else {
                    ui.label("waiting for the first counts…");
                    return;
                };
                ui.horizontal(|ui| {
                    ui.vertical(|ui| {
                        ui.small("luma");
                        ui.image((luma.id(), egui::vec2(192.0, 96.0)));
                        ui.small("RGB parade");
                        ui.image((parade.id(), egui::vec2(288.0, 96.0)));
                    });
                    ui.vertical(|ui| {
                        ui.small("vectorscope");
                        ui.image((vector.id(), egui::vec2(128.0, 128.0)));
                    });
                });
            });
    }
}
