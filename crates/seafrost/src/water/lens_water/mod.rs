//! Water on the camera's lens (`post.lens_water`): drops and streaks running down the lens
//! after the camera comes out of the water, and a subtle wobble while it is inside.
//!
//! **The seed.** "Crysis Next-Gen Effects" (GDC 2008), "Camera and water surface
//! intersection", only asks the question: what happens when the camera crosses an animated
//! water surface? Crysis answered it with water drops on the screen and a fade when the
//! player comes out of the water, and a screen distortion under it. The waterline across the
//! screen and the medium are `water.underwater`'s (`crate::water::underwater`); this module is
//! the lens.
//!
//! **What we built.** One full-screen pass on the linear HDR colour, after the sun shafts and
//! before bloom (so the drops' refracted highlights bloom, and exposure sees them), reading
//! the current HDR texture and writing the other of the pair:
//!
//! * **Drops** ([`cpu::drop_state`], then `drop_field` in `lens_water.wgsl`, twin
//!   [`cpu::drop_field`]). A fixed set of [`DROPS`] drops, each drawn from the integer hash of
//!   its index — never of the frame or of the time, so the pattern does not flicker and two
//!   frames at the same time since surfacing are identical. Drop *i*'s state is a pure
//!   function of `t`, the seconds since the eye left the water
//!   ([`crate::frame::WaterCamera::since_surfaced`]): a start point, a radius (1.4 to 5.4 % of
//!   the image height, most drops small), and a kind — two thirds *beads* that creep down a
//!   little, one third *streaks* that hang for a moment, then slide down fast, meandering
//!   slightly and leaving a thin trail that narrows and dries from the top. Each drop has its
//!   own lifetime in [0.55, 1] × `droplet_seconds`; over its last 40 % it shrinks and fades
//!   (a smoothstep), so that at `droplet_seconds` every drop is exactly gone — and from then
//!   on the pass is not even recorded. The states are the same for every pixel: the CPU
//!   computes them once per frame and packs the live ones into the uniform
//!   ([`cpu::pack_drops`]), with, for each of [`BANDS`] vertical bands of the screen, a bit
//!   mask of the drops that can reach it; per pixel the shader walks only its band's drops
//!   and does the geometry below.
//! * **Refraction.** A drop is a spherical cap: at a point `q` of its disc (in radii, the
//!   disc a little taller than wide) its normal leans by `q`. The pixel shows the image
//!   looked up at `−q · radius · amount · (0.6 + 1.2 |q|²)` from itself: near the centre a
//!   lens that magnifies 2.5× (`droplet_amount` = 1), bending harder towards the rim, where
//!   the view turns over and shows what lies on the drop's other side — as a real drop on
//!   glass shows a small inverted view. The rim darkens (up to 50 %: light a real drop's edge
//!   reflects away or bends out of the view), a glint of a light above and to the left
//!   (`max(n·l, 0)^24`, up to ×2.5 of what the drop shows) sits in its upper left, and the
//!   edge is antialiased over one pixel. Where drops overlap, the higher one wins. The
//!   lookups are `bilinear_load`s of the HDR colour (texel loads, the same arithmetic as the
//!   twin).
//! * **The sheet.** For the first `min(0.35 s, droplet_seconds / 4)` a film of water drains
//!   down the lens: below its wavy top edge, which runs off the bottom of the screen, the
//!   wobble below is added with an amplitude of 0.02 uv falling to 0. It bridges the
//!   underwater view and the drops.
//! * **Inside** (`distortion`, the eye below the surface): the image is looked up at `uv +
//!   distortion · w(uv, time)`, `w` two sums of two sines of the position and time (a slow,
//!   smooth swell, components in [−1, 1]). It is small on purpose: the water's refraction and
//!   the medium are elsewhere; this only says "there is water against the glass".
//!
//! **When it runs.** [`LensWater::plan`] returns `None` (nothing recorded, the node listed in
//! `FrameStats::skipped`) unless the scene has water and `[render.underwater] enabled`, and
//! either the eye is below with `distortion` > 0, or `droplets` are on and the eye left the
//! water less than `droplet_seconds` ago and a drop is still there. A camera that never went
//! below never runs it.
//!
//! **Why this way.** Drops as a closed-form function of time, rather than a simulated
//! texture of water on the lens, cost nothing when absent, are deterministic (tests, the
//! viewer's paused frame, `seafrost render` of a single frame at a time since surfacing) and
//! have an exact CPU twin ([`cpu`]) that the tests compare with the GPU. Per pixel the pass
//! walks the live drops of its band (fewer than 8 of the 48, a few operations each when the
//! pixel is outside a drop): at 1080p about 10 M cheap iterations, far under a millisecond
//! on a real GPU; it runs only for a few seconds after surfacing. On lavapipe (2 cores
//! shared with other builds, so the numbers vary by half) the pass alone 1.2 s after
//! surfacing took 55–90 ms at 640×360 (about 220 ms when every pixel walked all 48 drops),
//! the wobble alone 30–45 ms (submit and readback included; the `picture` test prints
//! them). Not measured on a hardware GPU.

pub mod cpu;

use crate::frame::{Effect, FrameContext, Recorder, Slot, names};
use crate::gpu::Gpu;
use crate::gpu::formats::HDR_FORMAT;
use crate::gpu::util;
use crate::water::underwater::UnderwaterSettings;

pub const WGSL: &str = include_str!("lens_water.wgsl");

/// The number of drops on the lens after surfacing.
pub const DROPS: u32 = 48;
/// Vertical bands of the screen: per pixel the shader walks only the drops that reach its
/// band (`BANDS` in the shader).
pub const BANDS: u32 = 16;
/// Longest time (s) of the water sheet draining off the lens after surfacing.
pub const SHEET_SECONDS: f32 = 0.35;
/// The wobble's animation time wraps after this many seconds (keeps the sines' arguments
/// small, so every backend computes them alike).
pub const TIME_WRAP: f32 = 600.0;

/// Keep in sync with `Lens` in lens_water.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LensUniform {
    /// Image width, height (pixels), aspect, 1 / height.
    pub size: [f32; 4],
    /// Seconds since surfacing (< 0: no drops), droplet_seconds, droplet_amount, the sheet's
    /// duration.
    pub drops: [f32; 4],
    /// Wobble amplitude (uv), animation time, number of live drops in `drop_state`, unused.
    pub wobble: [f32; 4],
    /// Two per live drop ([`cpu::pack_drops`]): (centre x, y in aspect units, radius, fade),
    /// (path x0, path phase, trail length or 0, unused).
    pub drop_state: [[f32; 4]; 2 * DROPS as usize],
    /// Per vertical band of the screen, left to right, the bits of the drops that reach it
    /// (x: drops 0..31, y: 32..47 of `drop_state`).
    pub bands: [[u32; 4]; BANDS as usize],
}

impl LensUniform {
    /// The pass on a `size` image, `since_surfaced` seconds after the eye left the water (None:
    /// no drops), `distortion` the wobble's amplitude (0: none), at animation time `time`.
    pub fn new(
        size: (u32, u32),
        s: &UnderwaterSettings,
        since_surfaced: Option<f32>,
        distortion: f32,
        time: f32,
    ) -> LensUniform {
        let (w, h) = (size.0.max(1) as f32, size.1.max(1) as f32);
        let t = since_surfaced
            .filter(|t| s.droplets && *t < s.droplet_seconds)
            .map_or(-1.0, |t| t.max(0.0));
        let packed = if t >= 0.0 {
            cpu::pack_drops(t, s.droplet_seconds, w / h)
        } else {
            cpu::Packed {
                state: [[0.0; 4]; 2 * DROPS as usize],
                bands: [[0; 4]; BANDS as usize],
                count: 0,
            }
        };
        LensUniform {
            size: [w, h, w / h, 1.0 / h],
            drops: [
                t,
                s.droplet_seconds,
                s.droplet_amount,
                SHEET_SECONDS.min(0.25 * s.droplet_seconds),
            ],
            wobble: [
                distortion,
                time.rem_euclid(TIME_WRAP),
                packed.count as f32,
                0.0,
            ],
            drop_state: packed.state,
            bands: packed.bands,
        }
    }
}

/// The plan of a frame from the camera against the water: `None` when there is nothing on
/// the lens (see the module's doc).
pub fn plan(
    s: &UnderwaterSettings,
    camera: &crate::frame::WaterCamera,
    size: (u32, u32),
    time: f32,
) -> Option<LensUniform> {
    if !s.enabled || !camera.present {
        return None;
    }
    let inside = camera.below && s.distortion > 0.0;
    let drops = s.droplets && camera.since_surfaced.is_some_and(|t| t < s.droplet_seconds);
    if !inside && !drops {
        return None;
    }
    let amp = if inside { s.distortion } else { 0.0 };
    let u = LensUniform::new(size, s, camera.since_surfaced, amp, time);
    // the last drop may dry a little before `droplet_seconds` (the sheet is long gone then)
    (inside || u.wobble[2] > 0.0).then_some(u)
}

/// The pass's pipeline and uniform.
pub struct LensWater {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
}

impl LensWater {
    pub fn new(gpu: &Gpu) -> LensWater {
        gpu.scoped(|| Self::build(gpu))
    }

    fn build(gpu: &Gpu) -> LensWater {
        let fs = wgpu::ShaderStages::FRAGMENT;
        let layout = gpu
            .device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("post.lens_water"),
                entries: &[
                    util::layout::uniform(0, fs, false),
                    util::layout::texture(1, fs, wgpu::TextureViewDimension::D2, false),
                ],
            });
        let pl = gpu
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("post.lens_water"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
        let module = gpu.shader("post.lens_water", WGSL);
        let pipeline = util::fullscreen_pipeline(
            gpu,
            "post.lens_water",
            &pl,
            &module,
            "fs_lens",
            HDR_FORMAT,
            None,
        );
        let uniform =
            util::uniform_buffer(gpu, "post.lens_water", std::mem::size_of::<LensUniform>());
        LensWater {
            pipeline,
            layout,
            uniform,
        }
    }

    /// Record the pass from `input` (an `Rgba16Float` HDR colour of the uniform's size) into
    /// `output` (same format). Writes the uniform with `queue.write_buffer`: record at most once
    /// per submission.
    pub fn record_views(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        u: &LensUniform,
        input: &wgpu::TextureView,
        output: &wgpu::TextureView,
    ) {
        gpu.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(u));
        let group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post.lens_water"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: self.uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(input),
                },
            ],
        });
        util::fullscreen_pass(encoder, "post.lens_water", output, &self.pipeline, &group);
    }
}

impl Effect<UnderwaterSettings> for LensWater {
    type Plan = LensUniform;

    /// Nothing unless the eye is below (distortion) or drops are still on the lens.
    fn plan(&mut self, ctx: &FrameContext, s: &UnderwaterSettings) -> Option<LensUniform> {
        plan(s, &ctx.water_camera, ctx.size, ctx.input.time)
    }

    /// `post.lens_water`: the current HDR colour into the other of the pair, made current.
    fn record(
        &mut self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        _s: &UnderwaterSettings,
        u: LensUniform,
    ) {
        rec.targets.ensure_pair(ctx.gpu, Slot::Hdr);
        rec.scope(names::LENS_WATER, |enc, stats, tg| {
            let (current, output) = tg.pair_views(Slot::Hdr).expect("the HDR pair");
            self.record_views(ctx.gpu, enc, &u, current, output);
            stats.draw(names::LENS_WATER, 1);
        });
        rec.targets.swap(Slot::Hdr);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::WaterCamera;

    #[test]
    fn uniform_matches_wgsl() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("post.lens_water", WGSL).unwrap();
        let rust = rust_layout!(LensUniform {
            size,
            drops,
            wobble,
            drop_state,
            bands
        });
        if let Err(e) = check_layout(&m, "Lens", rust) {
            panic!("{e}");
        }
    }

    fn camera(below: bool, since: Option<f32>) -> WaterCamera {
        WaterCamera {
            present: true,
            below,
            since_surfaced: since,
            ..Default::default()
        }
    }

    #[test]
    fn plans_only_with_something_on_the_lens() {
        let s = UnderwaterSettings::default();
        let size = (64, 36);
        assert!(plan(&s, &camera(false, None), size, 1.0).is_none());
        assert!(plan(&s, &camera(false, Some(s.droplet_seconds)), size, 1.0).is_none());
        let last = (0..DROPS)
            .map(|i| s.droplet_seconds * (0.55 + 0.45 * cpu::rnd(i, 7)))
            .fold(0.0, f32::max);
        assert!(plan(&s, &camera(false, Some(last)), size, 1.0).is_none());
        assert!(plan(&s, &camera(false, Some(last - 0.01)), size, 1.0).is_some());
        let p = plan(&s, &camera(false, Some(0.5)), size, 1.0).unwrap();
        assert_eq!(p.drops[0], 0.5);
        assert_eq!(p.wobble[0], 0.0);
        let p = plan(&s, &camera(true, None), size, 1.0).unwrap();
        assert_eq!(p.drops[0], -1.0);
        assert_eq!(p.wobble[0], s.distortion);
        // switched off
        let off = UnderwaterSettings {
            enabled: false,
            ..s.clone()
        };
        assert!(plan(&off, &camera(true, None), size, 1.0).is_none());
        let dry = UnderwaterSettings {
            droplets: false,
            distortion: 0.0,
            ..s.clone()
        };
        assert!(plan(&dry, &camera(false, Some(0.5)), size, 1.0).is_none());
        assert!(plan(&dry, &camera(true, None), size, 1.0).is_none());
        let mut absent = camera(true, None);
        absent.present = false;
        assert!(plan(&s, &absent, size, 1.0).is_none());
    }

    /// Every drop is gone at `droplet_seconds`, fresh ones cover a clear part of the lens,
    /// and the field depends on the time alone.
    #[test]
    fn drops_fade_to_nothing_and_are_stable() {
        let (w, h) = (96u32, 54u32);
        let s = UnderwaterSettings::default();
        let at = |t| LensUniform::new((w, h), &s, Some(t), 0.0, 7.0);
        let fresh = cpu::coverage_map(&at(0.2));
        let covered = fresh.iter().filter(|&&c| c > 0.5).count();
        assert!(
            covered > (w * h) as usize / 50,
            "{covered} of {} pixels under a drop",
            w * h
        );
        assert_eq!(fresh, cpu::coverage_map(&at(0.2)));
        for i in 0..DROPS {
            let d = cpu::drop_state(i, s.droplet_seconds, s.droplet_seconds, 16.0 / 9.0);
            assert_eq!(d.fade, 0.0, "drop {i}");
        }
        let late = LensUniform::new((w, h), &s, Some(s.droplet_seconds - 1e-3), 0.0, 7.0);
        let left = cpu::coverage_map(&late).iter().sum::<f32>();
        assert!(left < 1e-3, "{left}");
        // the bands leave out only drops that cannot reach a pixel: the same field as when
        // every pixel walks every drop; and a band holds a few of them
        for t in [0.05, 0.8, 1.7] {
            let u = at(t);
            let mut all = u;
            let n = u.wobble[2] as u32;
            let bits = |w: u32| match n.saturating_sub(32 * w) {
                0 => 0,
                k if k >= 32 => u32::MAX,
                k => (1u32 << k) - 1,
            };
            for b in all.bands.iter_mut() {
                *b = [bits(0), bits(1), 0, 0];
            }
            assert!(n > 10, "{n} drops at {t} s");
            assert_eq!(cpu::coverage_map(&u), cpu::coverage_map(&all), "t = {t}");
            let per_band = u
                .bands
                .iter()
                .map(|b| (b[0].count_ones() + b[1].count_ones()) as f32)
                .sum::<f32>()
                / BANDS as f32;
            assert!(per_band < 8.0, "{per_band} drops per band at {t} s");
        }
        // streaks run downward
        let a = cpu::drop_state(3, 0.5, 3.0, 1.5);
        let b = cpu::drop_state(3, 1.0, 3.0, 1.5);
        assert!(b.center.y >= a.center.y);
    }
}
