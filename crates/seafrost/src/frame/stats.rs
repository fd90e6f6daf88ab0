//! Per-frame statistics: per-pass draw calls, triangles, whether the pass ran, GPU time.

/// What one pass did in one frame.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct PassStat {
    pub name: String,
    pub draw_calls: u32,
    pub triangles: u64,
    /// Whether the pass recorded anything this frame.
    pub ran: bool,
    /// GPU time from timestamp queries, when available (filled in later).
    pub gpu_ms: Option<f64>,
}

/// Counters and pass records of one frame.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct FrameStats {
    pub passes: Vec<PassStat>,
    /// CPU time per stage in milliseconds.
    pub cpu_ms: Vec<(String, f64)>,
    /// Named counters (e.g. `light_passes`).
    pub counters: Vec<(String, f64)>,
    /// The schedule's nodes that recorded nothing this frame (switched off, or nothing to do).
    pub skipped: Vec<String>,
}

impl FrameStats {
    /// The record for `name`, created on first use.
    pub fn pass(&mut self, name: &str) -> &mut PassStat {
        if let Some(i) = self.passes.iter().position(|p| p.name == name) {
            return &mut self.passes[i];
        }
        self.passes.push(PassStat {
            name: name.to_string(),
            ..Default::default()
        });
        self.passes.last_mut().unwrap()
    }
    pub fn draw(&mut self, name: &str, triangles: u64) {
        let p = self.pass(name);
        p.ran = true;
        p.draw_calls += 1;
        p.triangles += triangles;
    }
    pub fn ran(&mut self, name: &str) {
        self.pass(name).ran = true;
    }
    pub fn counter(&mut self, name: &str, v: f64) {
        match self.counters.iter_mut().find(|c| c.0 == name) {
            Some(c) => c.1 += v,
            None => self.counters.push((name.to_string(), v)),
        }
    }
    /// Drop what the nodes `nodes` recorded and the CPU times `cpu`, before those nodes run
    /// again on the same frame (`Renderer::redisplay`): a pass that does not run this time
    /// is then not reported as run.
    pub fn forget(&mut self, nodes: &[&str], cpu: &[&str]) {
        self.passes.retain(|p| !nodes.contains(&p.name.as_str()));
        self.skipped.retain(|n| !nodes.contains(&n.as_str()));
        self.cpu_ms.retain(|(n, _)| !cpu.contains(&n.as_str()));
    }
    pub fn cpu(&mut self, name: &str, ms: f64) {
        self.cpu_ms.push((name.to_string(), ms));
    }
    pub fn total_draw_calls(&self) -> u32 {
        self.passes.iter().map(|p| p.draw_calls).sum()
    }
    pub fn total_triangles(&self) -> u64 {
        self.passes.iter().map(|p| p.triangles).sum()
    }
}
