//! `scene.transparent`: blended surfaces (`blend = "alpha"` or `"additive"`), drawn after the
//! opaque scene without writing depth, sorted back to front by their bounding spheres'
//! centres, lit like `scene.opaque` (the sun with its cascaded shadows, sky ambient and
//! reflection, point lights in batches of 7 with their shadows), then fogged above the water or
//! carried through the water's medium below it. The seed's water section asks for caustics
//! "for opaque and transparent geometry" and names alpha blending as what its object motion
//! blur could not handle; docs/TRANSPARENCY.md says what this does about both.
//!
//! **Where they go in the frame.** A transparent surface on the far side of the water from the
//! camera must be *in* the water's refraction copy, or the water would paint over it; one on
//! the camera's side must come *after* the water, or the water would paint over it. So the
//! schedule draws the same sorted list twice, each time keeping only the fragments on one side
//! of the sea plane (`CLIP_SIDE` in scene.wgsl):
//! - **far** (before `water.surface`): refracted and tinted by the water with what is behind
//!   them, and multiplied by the caustics of the point behind them (the caustics pass reads
//!   the opaque depth);
//! - **near** (after `water.underwater`, before `water.god_rays`): over the water, with fog or,
//!   when both the camera and the fragment are under the water, the medium along the way in
//!   their own shader.
//!
//! Without water one pass draws everything. The planar reflection draws them too, after its
//! sky (`draw_mirrored`).
//!
//! **Blending** is premultiplied: the shader returns `(c·α, α)` and the pipelines blend
//! `One, OneMinusSrcAlpha` (alpha) or `One, One` (additive); further light batches add
//! `c·α` with `One, One`, which is exact for both, because the composite is linear in `c`.
//! Double-sided surfaces draw their back faces first, then their front faces, so a glass box
//! shows its far side through its near one.
//!
//! Blended surfaces write no depth, normal, id or velocity, and cast no shadow.

use super::{SceneShader, Variant};
use crate::frame::gpu_scene::UniformArray;
use crate::frame::uniforms::LIGHTS_PER_PASS;
use crate::frame::{FrameContext, FrameStats, MirrorView, Recorder, names};
use crate::gpu::Gpu;
use crate::gpu::formats::HDR_FORMAT;
use crate::gpu::util;
use crate::scene::Blend;

/// Which fragments a transparent pass keeps (`CLIP_SIDE`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Everything (no water).
    All = 0,
    /// The other side of the sea plane from the camera: before the water.
    Far = 1,
    /// The camera's side: after the water.
    Near = 2,
}

/// `[alpha base, additive base, further lights]`, each `[one-sided, double-sided]`: for a
/// double-sided material the second pipeline culls front faces and the draw is repeated with
/// the first (back faces, then front faces).
type Set = [[wgpu::RenderPipeline; 2]; 3];

pub struct TransparentPass {
    /// Indexed by [`Side`]; only the sides the scene needs are made.
    main: [Option<Set>; 3],
    /// For the planar reflection (front faces clockwise, everything kept).
    mirrored: Option<Set>,
}

/// `One, OneMinusSrcAlpha` on premultiplied colour.
const PREMULTIPLIED: wgpu::BlendState = wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING;

/// `One, One` on colour; alpha kept.
const ADD: wgpu::BlendState = wgpu::BlendState {
    color: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    },
    alpha: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::Zero,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    },
};

fn set(gpu: &Gpu, shader: &SceneShader, side: Side, mirrored: bool) -> Set {
    let one = |label: &str, fragment: &str, blend: wgpu::BlendState| {
        let targets = [Some(wgpu::ColorTargetState {
            format: HDR_FORMAT,
            blend: Some(blend),
            write_mask: wgpu::ColorWrites::ALL,
        })];
        shader.pipelines_culled(
            gpu,
            &Variant {
                label,
                fragment,
                targets: &targets,
                depth_write: false,
                depth_compare: wgpu::CompareFunction::Greater,
                frost: false,
                mirrored,
                mask: false,
                clip_side: side as u32,
                blend: Some(blend),
            },
            [Some(wgpu::Face::Back), Some(wgpu::Face::Front)],
        )
    };
    [
        one("scene.transparent.alpha", "fs_transparent", PREMULTIPLIED),
        one("scene.transparent.additive", "fs_transparent", ADD),
        one("scene.transparent.lights", "fs_transparent_add", ADD),
    ]
}

impl TransparentPass {
    /// The pipelines a scene with blended materials needs: far and near with water (and the
    /// reflection's), one pass without.
    pub fn new(gpu: &Gpu, shader: &SceneShader, water: bool) -> TransparentPass {
        let mk = |side| Some(set(gpu, shader, side, false));
        TransparentPass {
            main: if water {
                [None, mk(Side::Far), mk(Side::Near)]
            } else {
                [mk(Side::All), None, None]
            },
            mirrored: water.then(|| set(gpu, shader, Side::All, true)),
        }
    }

    /// One side's pass over the visible blended drawables, farthest first. False when there
    /// are none (the node is skipped).
    pub fn record(&self, ctx: &FrameContext, rec: &mut Recorder, side: Side) -> bool {
        let Some(pipes) = &self.main[side as usize] else {
            return false;
        };
        let list = ctx.visible_blended();
        if list.is_empty() {
            return false;
        }
        let g = ctx.gpu_scene;
        let lights = ctx.light_spheres();
        rec.scope(names::TRANSPARENT, |enc, stats, tg| {
            let mut pass = util::color_depth_pass(
                enc,
                names::TRANSPARENT,
                tg.hdr_current(),
                wgpu::LoadOp::Load,
                &tg.depth_view,
                None,
            );
            pass.set_bind_group(0, g.frame_bind(), &[]);
            for di in list {
                let st = &ctx.draws[di];
                for b in 0..ctx.light_batches.max(1) {
                    let lo = (b * LIGHTS_PER_PASS).min(lights.len());
                    let hi = ((b + 1) * LIGHTS_PER_PASS).min(lights.len());
                    if b > 0
                        && !lights[lo..hi]
                            .iter()
                            .any(|(p, r)| p.distance(st.center) < r + st.radius)
                    {
                        continue;
                    }
                    pass.set_bind_group(3, &g.batch_bind, &[UniformArray::offset(b)]);
                    draw_one(&mut pass, ctx, pipes, di, b > 0, stats, names::TRANSPARENT);
                }
            }
            stats.ran(names::TRANSPARENT);
        });
        true
    }

    /// The blended drawables in the planar reflection, farthest from the mirrored eye first,
    /// with the first light batch (as the reflection's opaque draws). `keep(di)`: the
    /// reflection's own cuts. Called inside the reflection's pass, after its sky.
    pub fn draw_mirrored(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        ctx: &FrameContext,
        mirror: &MirrorView,
        keep: impl Fn(usize) -> bool,
        stats: &mut FrameStats,
    ) {
        let Some(pipes) = &self.mirrored else {
            return;
        };
        let mut list: Vec<(f32, usize)> = (0..ctx.draws.len())
            .filter(|&di| ctx.draws[di].blended && keep(di))
            .map(|di| (ctx.draws[di].center.distance_squared(mirror.position), di))
            .collect();
        list.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        for (_, di) in list {
            draw_one(pass, ctx, pipes, di, false, stats, names::WATER_REFLECTION);
        }
    }
}

/// Draw drawable `di` with its material's pipeline of `pipes` (`extra`: a further light batch),
/// back faces first when it is double-sided.
fn draw_one(
    pass: &mut wgpu::RenderPass<'_>,
    ctx: &FrameContext,
    pipes: &Set,
    di: usize,
    extra: bool,
    stats: &mut FrameStats,
    name: &str,
) {
    let g = ctx.gpu_scene;
    let m = &g.materials[g.drawables[di].material];
    let kind = match (extra, m.blend) {
        (true, _) => 2,
        (false, Blend::Additive) => 1,
        _ => 0,
    };
    pass.set_bind_group(2, &m.bind_group, &[]);
    if m.double_sided {
        pass.set_pipeline(&pipes[kind][1]);
        g.draw(pass, di, stats, name);
    }
    pass.set_pipeline(&pipes[kind][0]);
    g.draw(pass, di, stats, name);
}
