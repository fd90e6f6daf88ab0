//! Water above the waterline (seed: "Surface Tessellation" through "Shore and Foam").
//!
//! Per frame, the CPU simulation (`seafrost-ocean`, Tessendorf FFT) steps once; its FP32
//! displacement and J go to an `Rgba32Float` texture that the vertex shader of a
//! camera-aligned grid ([`grid`]) samples with the same bilinear filter that physics uses, so
//! floating objects ride the very waves that are drawn. The fragment shader adds four moving
//! detail normal layers (baked at start-up from a small second simulation), Schlick fresnel
//! (F0 = 0.02 for water, n = 1.33), sky or planar reflection with GGX sun glitter, refraction
//! of the HDR scene copied before the water (no second scene render, GPU Gems 2 ch. 19) with a
//! mask against leaks and chromatic dispersion, Beer-Lambert absorption with depth, crest
//! scattering, shore and wave foam from 2 moving layers, and a soft intersection.

pub mod decals;
pub mod desc;
pub mod float;
pub mod grid;
pub mod interaction;
pub mod lens_water;
pub mod particle_foam;
pub mod passes;
pub mod reflection;
pub mod reflection_pass;
pub mod rollers;
mod settings;
pub mod shore;
pub mod spray;
pub mod swash;
pub mod textures;
pub mod underwater;

use crate::frame::{FrameContext, Recorder};
use crate::gpu::Gpu;
use crate::gpu::util::{self, layout};
use glam::Vec3;
use seafrost_ocean::{Ocean, OceanFrame};

pub use float::float_pose;

use settings::ocean_error;
pub use settings::{DetailLayer, WaterSettings, WaveModel};

pub const WGSL: &str = include_str!("water.wgsl");
pub const CAUSTICS_WGSL: &str = include_str!("caustics.wgsl");

/// Keep in sync with `struct Caustics` in caustics.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct CausticsUniform {
    pub a: [f32; 4],
    pub b: [f32; 4],
    pub c: [f32; 4],
}

/// Keep in sync with `struct Water` in water.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct WaterUniform {
    pub grid: [f32; 4],
    pub patch: [f32; 4],
    pub fade: [f32; 4],
    pub absorption: [f32; 4],
    pub scatter: [f32; 4],
    pub optics: [f32; 4],
    pub foam: [f32; 4],
    pub misc: [f32; 4],
    pub layers: [[f32; 4]; 4],
    pub reflection: [f32; 4],
    pub interaction: [f32; 4],
    /// The shore waves (`shore::ShoreField::uniform`).
    pub shore: [[f32; 4]; 2],
    /// The decal map's window (`decals::Decals::uniform`).
    pub decals: [f32; 4],
    /// The surface one frame before: the swell's phase then (cos, sin), the sines' time then
    /// (relative to their epoch), 1 when the previous frame is uploaded.
    pub prev: [f32; 4],
    /// The slope pattern's drift over the frame (m, world xz): the drift velocity × dt.
    pub drift: [f32; 4],
}

pub use interaction::surface::{WaterNow, Waves};

/// GPU state of the water.
pub struct Water {
    pub settings: WaterSettings,
    ocean: Ocean,
    /// The sum of sines (`WaveModel::Sines`) and its uniform (group 1, binding 9).
    sines: Option<seafrost_ocean::SinesOcean>,
    sines_uniform: wgpu::Buffer,
    time: f32,
    dt: f32,
    prev: OceanFrame,
    /// The farthest any surface point moved over the last frame (m), for camera blur's plan.
    step_m: f32,
    /// The sea level of the last prepared frame (m).
    sea_level: f32,
    /// The waves' slope pattern's mean phase velocity (m/s, world xz).
    drift: [f32; 2],
    max_height: f32,
    /// The grid, and its coarser twin for the viewer's moving preview ([`Water::set_preview`]).
    grids: [grid::GridMesh; 2],
    preview: bool,
    displacement: wgpu::Texture,
    surface: wgpu::Texture,
    uniform: wgpu::Buffer,
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    detail_view: wgpu::TextureView,
    foam_view: wgpu::TextureView,
    sampler: wgpu::Sampler,
    caustics_pipeline: wgpu::RenderPipeline,
    caustics_layout: wgpu::BindGroupLayout,
    caustics_uniform: wgpu::Buffer,
    caustics_view: wgpu::TextureView,
    depth_copy_layout: wgpu::BindGroupLayout,
    depth_copy_pipeline: wgpu::RenderPipeline,
    /// Size-dependent: the refraction copies and the bind group that reads them.
    sized: Option<Sized>,
    /// Foam raised by particles dying in the water (`particle_foam`).
    pub particle_foam: particle_foam::ParticleFoam,
    /// The wave field that floating objects push (`interaction`), added to the waves.
    pub interaction: interaction::Interaction,
    /// The swell over the terrain (`shore`), added to the waves near the shore.
    pub shore: shore::Shore,
    /// Foam and oil decals (`decals`), read as more foam and as a film.
    pub decals: decals::Decals,
    /// Rolling waves on the swell's breaking crests (`rollers`), drawn over the surface.
    pub rollers: rollers::Rollers,
    /// The swash up the beach and the wet sand (`swash`), drawn over the opaque scene.
    pub swash: swash::Swash,
}

struct Sized {
    size: (u32, u32),
    reflection_size: (u32, u32),
    depth_copy_bind: wgpu::BindGroup,
    depth_view: wgpu::TextureView,
    caustics_bind: wgpu::BindGroup,
    refraction: wgpu::Texture,
    _depth: wgpu::Texture,
    /// `water.surface`'s second target: the surface's own screen motion (uv, now − before).
    motion: wgpu::Texture,
    motion_view: wgpu::TextureView,
    bind: wgpu::BindGroup,
    /// Counts the rebuilds (bind groups over `depth_view` elsewhere tell by it).
    generation: usize,
}

impl Water {
    pub fn new(
        gpu: &Gpu,
        settings: WaterSettings,
        (frame_layout, hdr, depth): (
            &wgpu::BindGroupLayout,
            wgpu::TextureFormat,
            wgpu::TextureFormat,
        ),
        shore: Option<shore::ShoreField>,
    ) -> Result<Water, String> {
        settings.validate()?;
        let ocean = Ocean::new(settings.ocean.clone()).map_err(|e| ocean_error(&e))?;
        let d = &gpu.device;
        let n = settings.ocean.size as u32;
        let grids = [
            grid::GridMesh::new(d, settings.grid.clone()),
            grid::GridMesh::new(d, settings.grid.preview()),
        ];
        let tex = |label, format, mips, rows| {
            d.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width: n,
                    height: rows,
                    depth_or_array_layers: 1,
                },
                mip_level_count: mips,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            })
        };
        // N × 2N: this frame's displacement in rows 0..N, the previous frame's below.
        let displacement = tex(
            "water.displacement",
            wgpu::TextureFormat::Rgba32Float,
            1,
            2 * n,
        );
        let mips = 32 - n.leading_zeros();
        let surface = tex("water.surface", wgpu::TextureFormat::Rgba16Float, mips, n);
        let detail_view = textures::detail_normals(gpu, &settings.ocean)?;
        let foam_view = textures::foam(gpu);
        let fs = wgpu::ShaderStages::FRAGMENT;
        let vf = wgpu::ShaderStages::VERTEX | fs;
        let d2 = wgpu::TextureViewDimension::D2;
        let layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("water"),
            entries: &[
                layout::uniform(0, vf, false),
                layout::texture(1, wgpu::ShaderStages::VERTEX_FRAGMENT, d2, false),
                layout::texture(2, fs, d2, true),
                layout::texture(3, fs, d2, true),
                layout::texture(4, fs, d2, true),
                layout::texture(5, fs, d2, true),
                layout::utexture(6, fs),
                layout::texture(7, fs, d2, true),
                layout::sampler(8, fs, wgpu::SamplerBindingType::Filtering),
                layout::uniform(9, wgpu::ShaderStages::VERTEX, false),
                layout::storage(10, fs, true),
                layout::texture(11, wgpu::ShaderStages::VERTEX_FRAGMENT, d2, false),
                layout::texture(12, wgpu::ShaderStages::VERTEX_FRAGMENT, d2, false),
                layout::texture(13, wgpu::ShaderStages::VERTEX_FRAGMENT, d2, false),
                layout::texture(14, fs, d2, false),
            ],
        });
        let module = gpu.shader("water", WGSL);
        let sines = match settings.model {
            WaveModel::Sines => Some(
                seafrost_ocean::SinesOcean::new(&settings.ocean, settings.sine_count as usize)
                    .map_err(|e| format!("water.sine_count: {e}"))?,
            ),
            WaveModel::Fft => None,
        };
        let sines_uniform = util::uniform_buffer(
            gpu,
            "water.sines",
            std::mem::size_of::<seafrost_ocean::SinesUniform>(),
        );
        let sines_constant = [("SINES", if sines.is_some() { 1.0 } else { 0.0 })];
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("water"),
            bind_group_layouts: &[Some(frame_layout), Some(&layout)],
            immediate_size: 0,
        });
        let attrs = wgpu::vertex_attr_array![0 => Float32x3];
        let pipeline = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("water.surface"),
            layout: Some(&pl),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_water"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &sines_constant,
                    ..Default::default()
                },
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: 12,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &attrs,
                })],
            },
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: depth,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Greater),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_water"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &sines_constant,
                    ..Default::default()
                },
                targets: &[
                    Some(wgpu::ColorTargetState {
                        format: hdr,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    }),
                    Some(wgpu::ColorTargetState {
                        format: MOTION_FORMAT,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    }),
                ],
            }),
            multiview_mask: None,
            cache: None,
        });
        let sampler = d.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("water"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            anisotropy_clamp: gpu.anisotropy(),
            ..Default::default()
        });
        let uniform = util::uniform_buffer(gpu, "water", std::mem::size_of::<WaterUniform>());
        let caustics_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("water.caustics"),
            entries: &[
                layout::uniform(0, fs, false),
                layout::utexture(1, fs),
                layout::texture(2, fs, d2, false),
                layout::texture(3, fs, d2, true),
                layout::texture(4, fs, d2, true),
                layout::sampler(5, fs, wgpu::SamplerBindingType::Filtering),
            ],
        });
        let cmodule = gpu.shader("water.caustics", CAUSTICS_WGSL);
        let cpl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("water.caustics"),
            bind_group_layouts: &[Some(frame_layout), Some(&caustics_layout)],
            immediate_size: 0,
        });
        // dst · (1 + c): src · dst + dst.
        let mul_add = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::Dst,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::Zero,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
        };
        let caustics_pipeline = util::fullscreen_pipeline(
            gpu,
            "water.caustics",
            &cpl,
            &cmodule,
            "fs_caustics",
            hdr,
            Some(mul_add),
        );
        let caustics_uniform = util::uniform_buffer(
            gpu,
            "water.caustics",
            std::mem::size_of::<CausticsUniform>(),
        );
        let caustics_view = crate::frame::gpu_scene::upload_texture(
            gpu,
            &crate::scene::TextureData {
                name: "water.caustics".into(),
                width: 256,
                height: 256,
                rgba8: textures::caustic_pattern(256),
                srgb: false,
            },
        );
        // The depth copy: a full-screen pass, not `copy_texture_to_texture` (wgpu's GL backend
        // does not copy Depth32Float textures; an R32Float colour target works everywhere).
        let depth_copy_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("water.depth_copy"),
            entries: &[layout::texture(0, fs, d2, false)],
        });
        let dmodule = gpu.shader("water.depth_copy", DEPTH_COPY_WGSL);
        let dpl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("water.depth_copy"),
            bind_group_layouts: &[Some(&depth_copy_layout)],
            immediate_size: 0,
        });
        let depth_copy_pipeline = util::fullscreen_pipeline(
            gpu,
            "water.depth_copy",
            &dpl,
            &dmodule,
            "fs_depth_copy",
            DEPTH_COPY_FORMAT,
            None,
        );
        let drift = match &sines {
            Some(o) => textures::sines_drift(o.waves()),
            None => textures::pattern_drift(&settings.ocean),
        };
        let max_height = match &sines {
            // The sum of sines: no higher than the sum of the amplitudes.
            Some(o) => o.waves().iter().map(|w| w.amplitude).sum::<f32>().max(0.1),
            None => textures::estimate_max_height(&settings.ocean),
        };
        if sines.is_some() {
            // The FFT textures are not used for the waves: flat (J = 1) for the passes that read
            // the surface (caustics, the refraction's height test).
            textures::upload_flat_surface(gpu, &surface, n);
        }
        let crests = shore.as_ref().map(|f| rollers::cpu::Crests::new(&f.waves));
        let layouts = (frame_layout, &layout, hdr, depth);
        let rollers = rollers::Rollers::new(gpu, layouts, sines.is_some(), crests);
        let waves = shore.as_ref().map(|f| (&*f.waves, f.settings.period));
        let swash = swash::Swash::new(
            gpu,
            (frame_layout, hdr),
            waves.map(|w| w.0),
            waves.map_or(1.0, |w| w.1),
        );
        Ok(Water {
            settings,
            ocean,
            sines,
            sines_uniform,
            time: 0.0,
            dt: 0.0,
            prev: OceanFrame::default(),
            step_m: 0.0,
            sea_level: 0.0,
            drift,
            max_height,
            grids,
            preview: false,
            displacement,
            surface,
            uniform,
            layout,
            pipeline,
            detail_view,
            foam_view,
            sampler,
            caustics_pipeline,
            caustics_layout,
            caustics_uniform,
            caustics_view,
            depth_copy_layout,
            depth_copy_pipeline,
            sized: None,
            particle_foam: particle_foam::ParticleFoam::new(gpu),
            interaction: interaction::Interaction::new(gpu),
            decals: decals::Decals::new(gpu),
            rollers,
            swash,
            shore: shore::Shore::new(gpu, shore),
        })
    }

    /// Take the settings that apply to a running water (every field but those of
    /// [`WaterSettings::needs_rebuild`], which keep their values). Returns false, changing
    /// nothing, when `s` needs a new [`Water`] or fails to validate.
    pub fn set_live_settings(&mut self, s: &WaterSettings) -> bool {
        if self.settings.needs_rebuild(s) || s.validate().is_err() {
            return false;
        }
        self.settings = s.clone();
        true
    }

    /// The surface that physics samples at the current time (after [`Water::prepare`]): the
    /// FFT frame or the sum of sines, near the shore faded and with the swell, and the wave
    /// field: the very surface that is drawn.
    pub fn surface_now(&self) -> WaterNow<'_> {
        let sines = self.sines.as_ref().map(|o| o.surface(self.time));
        WaterNow::of(sines, self.ocean.frame(), self.interaction.now())
            .with_shore(self.shore_at(self.time))
    }

    /// The surface at the previous frame's time.
    pub fn surface_prev(&self) -> WaterNow<'_> {
        let sines = self.sines.as_ref().map(|o| o.surface(self.time - self.dt));
        WaterNow::of(sines, &self.prev, self.interaction.prev())
            .with_shore(self.shore_at(self.time - self.dt))
    }

    /// The shore's swell and its hand-over depth, for the dynamic bodies' twin (None: no shore
    /// field).
    pub fn shore_waves(&self) -> Option<(std::sync::Arc<seafrost_ocean::shore::ShoreWaves>, f32)> {
        let f = self.shore.field.as_ref()?;
        Some((f.waves.clone(), f.settings.fft_depth))
    }

    /// The shore's swell at the water's time `t`, for the physics (None: no shore field).
    fn shore_at(&self, t: f32) -> Option<interaction::surface::ShoreAt<'_>> {
        let f = self.shore.field.as_ref()?;
        Some((&*f.waves, f.settings.fft_depth, t as f64))
    }

    /// Step the simulation to `t` (and `t − dt` for previous transforms) and upload.
    #[allow(clippy::too_many_arguments)]
    pub fn prepare(
        &mut self,
        gpu: &Gpu,
        t: f32,
        dt: f32,
        sea_level: f32,
        camera: Vec3,
        forward: Vec3,
        refl_available: bool,
        refl_size: (u32, u32),
    ) {
        self.time = t;
        self.dt = dt;
        self.sea_level = sea_level;
        let n = self.settings.ocean.size as u32;
        // The sines' epoch: whole 100 s steps, so that the shader's f32 phase stays precise.
        let epoch = (t / 100.0).floor() * 100.0;
        if let Some(o) = &self.sines {
            gpu.queue.write_buffer(
                &self.sines_uniform,
                0,
                bytemuck::bytes_of(&o.uniform(epoch as f64)),
            );
            // No point moves faster than a ω (up and down) and as much again sideways.
            let speed: f32 = o.waves().iter().map(|w| w.amplitude * w.omega).sum();
            self.step_m = speed * std::f32::consts::SQRT_2 * dt.abs();
        } else {
            let mut prev = std::mem::take(&mut self.prev);
            self.ocean.step_into((t - dt) as f64, &mut prev);
            self.prev = prev;
            let prev_bytes = self.prev.displacement_j_bytes();
            textures::upload_displacement(gpu, &self.displacement, prev_bytes, n, n);
            let frame = self.ocean.step(t as f64);
            self.step_m =
                textures::largest_step(self.prev.displacement_j(), frame.displacement_j());
            textures::upload_displacement(
                gpu,
                &self.displacement,
                frame.displacement_j_bytes(),
                n,
                0,
            );
            textures::upload_surface_mips(gpu, &self.surface, frame);
        }
        let s = &self.settings;
        let (c, yaw) = self.grid().shape.snap(camera, forward);
        let mut layers = [[0.0f32; 4]; 4];
        for (i, l) in s.detail_layers.iter().enumerate() {
            layers[i] = [l.velocity[0], l.velocity[1], l.scale, l.weight];
        }
        let u = WaterUniform {
            grid: [c.x, c.y, yaw, sea_level],
            patch: [s.ocean.patch as f32, n as f32, 1.0 / n as f32, 1.0],
            fade: [s.displacement_fade[0], s.displacement_fade[1], t, epoch],
            absorption: [
                s.absorption[0],
                s.absorption[1],
                s.absorption[2],
                s.soft_depth,
            ],
            scatter: [
                s.scatter_color[0],
                s.scatter_color[1],
                s.scatter_color[2],
                s.crest_scatter,
            ],
            optics: [
                s.refraction_strength,
                s.dispersion_amount,
                s.reflection_distortion,
                if refl_available { 1.0 } else { 0.0 },
            ],
            foam: [
                s.foam_height,
                s.foam_jacobian,
                s.foam_shore_width,
                s.foam_strength,
            ],
            misc: [
                s.detail_strength,
                s.glitter_roughness,
                self.max_height,
                s.flags() as f32,
            ],
            layers,
            reflection: [
                1.0 / refl_size.0.max(1) as f32,
                1.0 / refl_size.1.max(1) as f32,
                0.0,
                0.0,
            ],
            interaction: self.interaction.window(),
            shore: self.shore.uniform(t as f64),
            decals: self.decals.uniform(),
            prev: {
                let sp = self.shore.uniform((t - dt) as f64)[1];
                [
                    sp[0],
                    sp[1],
                    t - dt - epoch,
                    if dt > 0.0 { 1.0 } else { 0.0 },
                ]
            },
            drift: [self.drift[0] * dt, self.drift[1] * dt, 0.0, 0.0],
        };
        gpu.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&u));
        let cu = CausticsUniform {
            a: [
                s.caustics_intensity,
                s.caustics_scale,
                s.caustics_depth_fade,
                t,
            ],
            b: [
                sea_level,
                s.wet_height,
                s.wet_darkening,
                s.caustics_dispersion,
            ],
            c: [s.ocean.patch as f32, 150.0, 400.0, 0.0],
        };
        gpu.queue
            .write_buffer(&self.caustics_uniform, 0, bytemuck::bytes_of(&cu));
    }

    /// Make sure the refraction copies match the frame size; rebuild the bind group.
    #[allow(clippy::too_many_arguments)]
    pub fn ensure_size(
        &mut self,
        gpu: &Gpu,
        size: (u32, u32),
        hdr: wgpu::TextureFormat,
        scene_depth: &wgpu::TextureView,
        reflection: &wgpu::TextureView,
        reflection_size: (u32, u32),
        scene_normals: &wgpu::TextureView,
    ) {
        if self
            .sized
            .as_ref()
            .is_some_and(|s| s.size == size && s.reflection_size == reflection_size)
        {
            return;
        }
        let mk = |label, format| {
            gpu.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width: size.0,
                    height: size.1,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            })
        };
        let refraction = mk("water.refraction", hdr);
        let v = |t: &wgpu::Texture| t.create_view(&wgpu::TextureViewDescriptor::default());
        let depth_tex = util::render_target(
            gpu,
            "water.refraction_depth",
            size,
            DEPTH_COPY_FORMAT,
            wgpu::TextureUsages::empty(),
        );
        let depth_view = v(&depth_tex);
        let depth_copy_bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("water.depth_copy"),
            layout: &self.depth_copy_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(scene_depth),
            }],
        });
        let bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("water"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: self.uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&v(&self.displacement)),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&v(&self.surface)),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&self.detail_view),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::TextureView(&self.foam_view),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: wgpu::BindingResource::TextureView(&v(&refraction)),
                },
                wgpu::BindGroupEntry {
                    binding: 6,
                    resource: wgpu::BindingResource::TextureView(&depth_view),
                },
                wgpu::BindGroupEntry {
                    binding: 7,
                    resource: wgpu::BindingResource::TextureView(reflection),
                },
                wgpu::BindGroupEntry {
                    binding: 8,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 9,
                    resource: self.sines_uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 10,
                    resource: self.particle_foam.levels.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 11,
                    resource: wgpu::BindingResource::TextureView(self.interaction.view()),
                },
                wgpu::BindGroupEntry {
                    binding: 12,
                    resource: wgpu::BindingResource::TextureView(&self.shore.views()[0]),
                },
                wgpu::BindGroupEntry {
                    binding: 13,
                    resource: wgpu::BindingResource::TextureView(&self.shore.views()[1]),
                },
                wgpu::BindGroupEntry {
                    binding: 14,
                    resource: wgpu::BindingResource::TextureView(&self.decals.view),
                },
            ],
        });
        let motion = util::render_target(
            gpu,
            "water.motion",
            size,
            MOTION_FORMAT,
            wgpu::TextureUsages::COPY_SRC,
        );
        let caustics_bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("water.caustics"),
            layout: &self.caustics_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: self.caustics_uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&depth_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(scene_normals),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&self.caustics_view),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::TextureView(&v(&self.surface)),
                },
                wgpu::BindGroupEntry {
                    binding: 5,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        });
        self.sized = Some(Sized {
            size,
            reflection_size,
            depth_copy_bind,
            depth_view,
            _depth: depth_tex,
            motion_view: v(&motion),
            motion,
            caustics_bind,
            refraction,
            bind,
            generation: self.sized.as_ref().map_or(1, |s| s.generation + 1),
        });
    }

    /// `water.caustics`: multiply the lit underwater scene by (1 + caustics), darken the wet
    /// band. Returns false (recording nothing) when switched off.
    pub fn record_caustics(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        frame_bind: &wgpu::BindGroup,
        hdr: &wgpu::TextureView,
    ) -> bool {
        let Some(s) = &self.sized else { return false };
        if !self.settings.caustics {
            return false;
        }
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("water.caustics"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: hdr,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.caustics_pipeline);
        pass.set_bind_group(0, frame_bind, &[]);
        pass.set_bind_group(1, &s.caustics_bind, &[]);
        pass.draw(0..3, 0..1);
        true
    }

    /// Part of `water.refraction_copy`: the scene depth, before caustics and the water (both
    /// read the copy; lavapipe crashed sampling the live depth attachment as a float texture).
    pub fn record_depth_copy(&self, encoder: &mut wgpu::CommandEncoder) {
        let Some(s) = &self.sized else { return };
        util::fullscreen_pass(
            encoder,
            "water.depth_copy",
            &s.depth_view,
            &self.depth_copy_pipeline,
            &s.depth_copy_bind,
        );
    }

    /// `water.surface`'s second target, once sized: the surface's own screen motion over the
    /// last frame (uv, now − before, in xy; z = 1 where the water is what is seen, 0 where it
    /// was not drawn). Camera blur adds it
    /// to its reprojection of the depth, which moves the surface with the camera only.
    pub fn motion_view(&self) -> Option<&wgpu::TextureView> {
        self.sized.as_ref().map(|s| &s.motion_view)
    }

    /// The texture of [`Water::motion_view`] (tests read it back).
    pub fn motion_texture(&self) -> Option<&wgpu::Texture> {
        self.sized.as_ref().map(|s| &s.motion)
    }

    /// How far (m) the surface point that moved most moved over the last frame (the FFT's
    /// displacement, or a bound of the sines'; not the swell's or the wave field's).
    pub fn step_m(&self) -> f32 {
        self.step_m
    }

    /// The sea level of the last prepared frame (m).
    pub fn sea_level(&self) -> f32 {
        self.sea_level
    }

    /// The copy of the scene depth before the water (R32Uint bits), once sized.
    pub fn depth_copy_view(&self) -> Option<&wgpu::TextureView> {
        self.sized.as_ref().map(|s| &s.depth_view)
    }

    /// `water.refraction_copy`: the HDR scene (with caustics) before the water is drawn.
    pub fn record_refraction_copy(&self, encoder: &mut wgpu::CommandEncoder, hdr: &wgpu::Texture) {
        let Some(s) = &self.sized else { return };
        let ext = wgpu::Extent3d {
            width: s.size.0,
            height: s.size.1,
            depth_or_array_layers: 1,
        };
        let src = |t| wgpu::TexelCopyTextureInfo {
            texture: t,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        };
        encoder.copy_texture_to_texture(src(hdr), src(&s.refraction), ext);
    }

    /// `water.surface`: draw the grid into the HDR target (depth tested and written).
    pub fn draw_surface(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        frame_bind: &wgpu::BindGroup,
    ) -> u64 {
        let Some(s) = &self.sized else { return 0 };
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, frame_bind, &[]);
        pass.set_bind_group(1, &s.bind, &[]);
        self.grid().draw(pass)
    }

    /// The grid drawn now: the full one, or the preview's.
    fn grid(&self) -> &grid::GridMesh {
        &self.grids[self.preview as usize]
    }

    /// The viewer's moving preview at a small render scale: draw the grid with a quarter of
    /// the triangles ([`grid::GridShape::preview`]) from the next prepared frame on. The
    /// water's vertex work does not shrink with the pixels (a CPU rasteriser spends about a
    /// fifth of the island's 160×90 frame on it); `render` and the tests never set it.
    pub fn set_preview(&mut self, on: bool) {
        self.preview = on;
    }

    /// The swash's uniform and bind group for this frame ([`swash::Swash::prepare`]), at the
    /// water's clock, over the depth copy and the prepass `normals`.
    pub fn prepare_swash(
        &mut self,
        gpu: &Gpu,
        s: &swash::SwashSettings,
        sea_level: f32,
        normals: &wgpu::TextureView,
    ) {
        let Some(z) = &self.sized else { return };
        let depth = (&z.depth_view, z.generation, normals);
        let foam = (&self.foam_view, &self.sampler);
        self.swash
            .prepare(gpu, s, (self.time, sea_level), depth, foam);
    }

    /// The swell's phase `(cos ωt, sin ωt)` at the last prepared time, as the water's uniform
    /// has it (`Water::shore[1].xy`), for [`rollers::Rollers::prepare`].
    pub fn shore_phase(&self) -> (f32, f32) {
        let u = self.shore.uniform(self.time as f64);
        (u[1][0], u[1][1])
    }

    /// `water.rollers` ([`rollers::Rollers::record`]), with the surface's group 1.
    pub fn record_rollers(&self, ctx: &FrameContext, rec: &mut Recorder) -> bool {
        let Some(s) = &self.sized else { return false };
        self.rollers.record(ctx, rec, &s.bind)
    }

    /// What `water.underwater` reads: the FFT displacement (None with the sines), the tiling.
    pub fn underwater_inputs(&self, sea_level: f32) -> underwater::pass::WaterInputs<'_> {
        let s = &self.settings;
        let tile = (s.ocean.patch as f32, s.ocean.size as f32);
        let displacement = self.sines.is_none().then_some(&self.displacement);
        underwater::pass::WaterInputs {
            displacement,
            tile,
            sea_level,
        }
    }

    /// The caustics' pattern, for `water.god_rays`.
    pub fn caustic_pattern(&self) -> underwater::god_rays::Pattern<'_> {
        let scale = self.settings.caustics_scale;
        underwater::god_rays::Pattern {
            view: &self.caustics_view,
            scale,
            time: self.time,
        }
    }

    /// Rough largest crest height of the sea state (for crest scattering and foam).
    pub fn max_height(&self) -> f32 {
        self.max_height
    }
}

/// Format of the water's copy of the scene depth: the Depth32Float values' bits (wgpu's GL
/// backend renders to neither Depth32Float copies nor R32Float, but to R32Uint everywhere).
const DEPTH_COPY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;

/// Format of [`Water::motion_view`].
pub const MOTION_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// The depth copy's shader (`depth_copy.wgsl`).
pub const DEPTH_COPY_WGSL: &str = include_str!("depth_copy.wgsl");

#[cfg(test)]
mod uniform_tests {
    use super::*;

    #[test]
    fn uniform_matches_wgsl() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("water", WGSL).unwrap();
        let rust = rust_layout!(WaterUniform {
            grid,
            tile = patch,
            fade,
            absorption,
            scatter,
            optics,
            foam,
            misc,
            layers,
            reflection,
            interaction,
            shore,
            decals,
            prev,
            drift
        });
        if let Err(e) = check_layout(&m, "Water", rust) {
            panic!("{e}");
        }
    }
}
