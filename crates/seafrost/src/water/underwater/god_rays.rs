//! `water.god_rays`: the seed's underwater god rays (see `god_rays.wgsl` for the method), at
//! `god_ray_downsample` × smaller size, added to the HDR colour. Skipped unless the camera is
//! under or at the water with the sun up.

use super::UnderwaterSettings;
use crate::frame::{FrameContext, Recorder, names};
use crate::gpu::Gpu;
use crate::gpu::formats::HDR_FORMAT;
use crate::gpu::util::{self, layout};
use glam::Vec3;

pub const WGSL: &str = include_str!("god_rays.wgsl");

/// Keep in sync with `struct GodRays` in god_rays.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GodRaysUniform {
    pub a: [f32; 4],
    pub b: [f32; 4],
    pub sun: [f32; 4],
}

/// Toward the sun as seen from under a flat surface: the sunlight's direction refracted into
/// the water (air to water, n = 1.33), reversed.
pub fn refracted_sun(sun: Vec3) -> Vec3 {
    let i = -sun.normalize();
    let n = Vec3::Y;
    let eta = 1.0 / 1.33;
    let cos_i = -n.dot(i);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    let t = i * eta + n * (eta * cos_i - k.max(0.0).sqrt());
    -t.normalize()
}

/// The caustics' pattern and its parameters, from the water.
pub struct Pattern<'a> {
    pub view: &'a wgpu::TextureView,
    /// Frequency (1/m).
    pub scale: f32,
    /// The water's time (s): the caustics move with the waves' clock.
    pub time: f32,
}

fn entry(binding: u32, resource: wgpu::BindingResource<'_>) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry { binding, resource }
}

pub struct GodRays {
    rays_pipeline: wgpu::RenderPipeline,
    add_pipeline: wgpu::RenderPipeline,
    rays_layout: wgpu::BindGroupLayout,
    add_layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
    wrap: wgpu::Sampler,
    clamp: wgpu::Sampler,
    /// The reduced target and its size.
    target: Option<(wgpu::TextureView, (u32, u32))>,
}

impl GodRays {
    pub fn new(gpu: &Gpu, frame_layout: &wgpu::BindGroupLayout) -> GodRays {
        let f = wgpu::ShaderStages::FRAGMENT;
        let d2 = wgpu::TextureViewDimension::D2;
        let filtering = wgpu::SamplerBindingType::Filtering;
        let bgl = |label: &str, entries: &[wgpu::BindGroupLayoutEntry]| {
            gpu.device
                .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                    label: Some(label),
                    entries,
                })
        };
        let rays_layout = bgl(
            "water.god_rays",
            &[
                layout::uniform(0, f, false),
                layout::texture(1, f, d2, false),
                layout::texture(2, f, d2, true),
                layout::sampler(3, f, filtering),
            ],
        );
        let add_layout = bgl(
            "water.god_rays.add",
            &[
                layout::texture(4, f, d2, true),
                layout::sampler(5, f, filtering),
            ],
        );
        let module = gpu.shader(names::GOD_RAYS, WGSL);
        let pipe = |group1: &wgpu::BindGroupLayout, entry: &str, blend| {
            let pl = gpu
                .device
                .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some(names::GOD_RAYS),
                    bind_group_layouts: &[Some(frame_layout), Some(group1)],
                    immediate_size: 0,
                });
            util::fullscreen_pipeline(gpu, names::GOD_RAYS, &pl, &module, entry, HDR_FORMAT, blend)
        };
        let add = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent::REPLACE,
        };
        let rays_pipeline = pipe(&rays_layout, "fs_rays", None);
        let add_pipeline = pipe(&add_layout, "fs_add", Some(add));
        let sampler = |mode| {
            gpu.device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("water.god_rays"),
                address_mode_u: mode,
                address_mode_v: mode,
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                ..Default::default()
            })
        };
        GodRays {
            rays_pipeline,
            add_pipeline,
            rays_layout,
            add_layout,
            uniform: util::uniform_buffer(
                gpu,
                names::GOD_RAYS,
                std::mem::size_of::<GodRaysUniform>(),
            ),
            wrap: sampler(wgpu::AddressMode::Repeat),
            clamp: sampler(wgpu::AddressMode::ClampToEdge),
            target: None,
        }
    }

    /// The reduced size for a frame of `size` at divisor `ds`.
    pub fn reduced((w, h): (u32, u32), ds: u32) -> (u32, u32) {
        (w.div_ceil(ds).max(1), h.div_ceil(ds).max(1))
    }

    /// `water.god_rays`; false (nothing recorded) when off, the sun is down or the camera is
    /// clear of the water.
    pub fn record(
        &mut self,
        ctx: &FrameContext,
        rec: &mut Recorder,
        s: &UnderwaterSettings,
        pattern: Option<Pattern>,
    ) -> bool {
        let Some(pattern) = pattern else { return false };
        if !s.enabled || !s.god_rays || !ctx.water_camera.in_water() || !ctx.sun.lit {
            return false;
        }
        let gpu = ctx.gpu;
        let ds = s.god_ray_downsample.max(1);
        let size = Self::reduced(ctx.size, ds);
        if self.target.as_ref().is_none_or(|t| t.1 != size) {
            let tex = util::render_target(
                gpu,
                "water.god_rays",
                size,
                HDR_FORMAT,
                wgpu::TextureUsages::empty(),
            );
            self.target = Some((tex.create_view(&Default::default()), size));
        }
        let target = &self.target.as_ref().expect("made above").0;
        let sw = refracted_sun(ctx.sun.dir);
        let u = GodRaysUniform {
            a: [
                s.god_ray_planes as f32,
                s.god_ray_distance,
                s.god_ray_intensity,
                pattern.time,
            ],
            b: [pattern.scale, ctx.scene.sea.level, ds as f32, 0.0],
            sun: [sw.x, sw.y, sw.z, 0.0],
        };
        gpu.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&u));
        let add_bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("water.god_rays.add"),
            layout: &self.add_layout,
            entries: &[
                entry(4, wgpu::BindingResource::TextureView(target)),
                entry(5, wgpu::BindingResource::Sampler(&self.clamp)),
            ],
        });
        let frame_bind = ctx.gpu_scene.frame_bind();
        rec.scope(names::GOD_RAYS, |enc, stats, tg| {
            let rays_bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("water.god_rays"),
                layout: &self.rays_layout,
                entries: &[
                    entry(0, self.uniform.as_entire_binding()),
                    entry(1, wgpu::BindingResource::TextureView(&tg.depth_view)),
                    entry(2, wgpu::BindingResource::TextureView(pattern.view)),
                    entry(3, wgpu::BindingResource::Sampler(&self.wrap)),
                ],
            });
            let passes = [
                (
                    target,
                    &self.rays_pipeline,
                    &rays_bind,
                    wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                ),
                (
                    tg.hdr_current(),
                    &self.add_pipeline,
                    &add_bind,
                    wgpu::LoadOp::Load,
                ),
            ];
            for (view, pipeline, bind, load) in passes {
                util::fullscreen_pass_groups(
                    enc,
                    names::GOD_RAYS,
                    view,
                    pipeline,
                    &[frame_bind, bind],
                    load,
                );
            }
            stats.ran(names::GOD_RAYS);
            stats.draw(names::GOD_RAYS, 2);
        });
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_refracted_sun_is_steeper_and_obeys_snell() {
        let sun = Vec3::new(0.8, 0.3, 0.2).normalize();
        let t = refracted_sun(sun);
        assert!(t.y > sun.y, "steeper under water");
        let sin_air = (1.0 - sun.y * sun.y).sqrt();
        let sin_water = (1.0 - t.y * t.y).sqrt();
        assert!((sin_air - 1.33 * sin_water).abs() < 1e-4);
        // Same azimuth.
        let a = sun.x.atan2(sun.z);
        let b = t.x.atan2(t.z);
        assert!((a - b).abs() < 1e-5);
    }
}
