//! Scopes window (being wired to `seafrost::post::scopes`).

use seafrost::gpu::Gpu;

pub struct ScopesView {}

impl ScopesView {
    pub fn new() -> ScopesView {
        ScopesView {}
    }
    pub fn record(&mut self, _gpu: &Gpu, _src: &wgpu::Texture, _size: (u32, u32)) {}
    pub fn poll(&mut self, _gpu: &Gpu) {}
    pub fn window(&mut self, _ctx: &egui::Context) {}
}
