//! What a pass records into: the frame's command encoder, the GPU profiler (one timing scope
//! per pass name), the frame's statistics and targets.

use super::{FrameStats, Targets};

pub struct Recorder<'a> {
    pub encoder: &'a mut wgpu::CommandEncoder,
    pub profiler: &'a wgpu_profiler::GpuProfiler,
    pub stats: &'a mut FrameStats,
    pub targets: &'a mut Targets,
}

impl Recorder<'_> {
    /// Run `f` inside the GPU timing scope `name`.
    pub fn scope<R>(
        &mut self,
        name: &str,
        f: impl FnOnce(&mut wgpu::CommandEncoder, &mut FrameStats, &Targets) -> R,
    ) -> R {
        let scope = self.profiler.scope(name, &mut *self.encoder);
        f(scope.recorder, self.stats, self.targets)
    }
}
