//! The frame: one function per pass, run in the order of the frame's data flow.
//!
//! 1. CPU: transforms at `t` and `t − dt`, culling, cascade fitting, uniforms.
//! 2. `scene.skinning`: compute skinning for this frame and the previous one.
//! 3. `sky.lut`: the sky radiance table for the current sun.
//! 4. `shadow.sun` (cascades), `shadow.points` (cube faces of up to 8 lights).
//! 5. `scene.prepass`: depth, normals + roughness, object id, velocity.
//! 6. `scene.opaque`: forward lighting, sun + 4 point lights in the base pass, then one additive
//!    pass per further 4 lights (depth-equal against the prepass).
//! 7. `sky`: the background where nothing was drawn.
//! 8. `post.bloom`, `post.exposure`, `post.tonemap` (and later effects) into the output.

use super::camera::{self, Frustum};
use super::frame::*;
use super::gpu_scene::{self, GpuMaterial, GpuMesh, SkinnedInstance, UniformArray, VERTEX_STRIDE};
use super::settings::RenderSettings;
use super::stats::FrameStats;
use super::util::{self, layout};
use crate::gpu::{Gpu, GpuError};
use crate::post::bloom::Bloom;
use crate::post::exposure::AutoExposure;
use crate::post::tonemap::{Exposure, TonemapPass};
use crate::scene::{CameraPose, InReflection, Material, MeshData, Object, Scene, ShadingModel};
use glam::{Mat4, Vec3};
use std::time::Instant;
use wgpu::util::DeviceExt;

pub const HDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
pub const NORMAL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
pub const ID_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
pub const VELOCITY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg16Float;
/// Display-referred output (sRGB-encoded values stored as plain unorm, as graded).
pub const OUTPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The tonemapped image before grading (display-referred values, kept at 16 bits so that the
/// grade does not band).
pub const LDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
const MAX_POINT_SHADOWS: usize = 8;
const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Errors while setting up or rendering.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("image size {0}x{1} is out of range (1..={2} per side)")]
    Size(u32, u32, u32),
    #[error("invalid settings: {0}")]
    Settings(String),
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    #[error(transparent)]
    Gpu(#[from] GpuError),
}

/// What one frame needs from the caller: the time, the step since the previous frame, and the
/// camera now and then (so that a viewer's fly camera and a scene's path work alike).
#[derive(Clone, Copy, Debug)]
pub struct FrameInput {
    pub time: f32,
    pub dt: f32,
    pub camera: CameraPose,
    pub prev_camera: CameraPose,
    pub frame_index: u64,
}

impl FrameInput {
    /// Frame `index` of a scene's own camera path at `fps`, starting at `start`.
    /// With `static_camera`, the camera stays at its pose at `start`.
    pub fn from_scene(
        scene: &Scene,
        start: f32,
        index: u64,
        fps: f32,
        static_camera: bool,
    ) -> FrameInput {
        let dt = 1.0 / fps;
        let time = start + index as f32 * dt;
        let (ct, pt) = if static_camera {
            (start, start)
        } else {
            (time, time - dt)
        };
        FrameInput {
            time,
            dt,
            camera: scene.camera_at(ct),
            prev_camera: scene.camera_at(pt),
            frame_index: index,
        }
    }
}

/// Size-dependent render targets.
pub struct Targets {
    pub size: (u32, u32),
    pub hdr: wgpu::Texture,
    pub hdr_view: wgpu::TextureView,
    pub depth: wgpu::Texture,
    pub depth_view: wgpu::TextureView,
    pub normal: wgpu::Texture,
    pub normal_view: wgpu::TextureView,
    pub id: wgpu::Texture,
    pub id_view: wgpu::TextureView,
    pub velocity: wgpu::Texture,
    pub velocity_view: wgpu::TextureView,
    pub output: wgpu::Texture,
    pub output_view: wgpu::TextureView,
    /// The tonemapped image before grading (display-referred, sRGB-encoded values), when a
    /// grade runs.
    pub ldr: wgpu::Texture,
    pub ldr_view: wgpu::TextureView,
}

impl Targets {
    fn new(gpu: &Gpu, size: (u32, u32)) -> Targets {
        let src = wgpu::TextureUsages::COPY_SRC;
        let mk = |label, format, extra| {
            let t = util::render_target(gpu, label, size, format, extra);
            let v = t.create_view(&wgpu::TextureViewDescriptor::default());
            (t, v)
        };
        let (hdr, hdr_view) = mk("hdr", HDR_FORMAT, src | wgpu::TextureUsages::COPY_DST);
        let (depth, depth_view) = mk("depth", DEPTH_FORMAT, src);
        let (normal, normal_view) = mk("normal", NORMAL_FORMAT, src);
        let (id, id_view) = mk("object_id", ID_FORMAT, src);
        let (velocity, velocity_view) = mk("velocity", VELOCITY_FORMAT, src);
        let (output, output_view) = mk("output", OUTPUT_FORMAT, src);
        let (ldr, ldr_view) = mk("ldr", LDR_FORMAT, src);
        Targets {
            size,
            hdr,
            hdr_view,
            depth,
            depth_view,
            normal,
            normal_view,
            id,
            id_view,
            velocity,
            velocity_view,
            output,
            output_view,
            ldr,
            ldr_view,
        }
    }
}

struct Pipelines {
    prepass: [wgpu::RenderPipeline; 2], // [culled, double-sided]
    base: [wgpu::RenderPipeline; 2],
    add: [wgpu::RenderPipeline; 2],
    /// `base` and `add` with the frost layer compiled in (`FROST_LAYER`), for frozen objects:
    /// CPU rasterisers execute a skipped branch's body anyway (masked SIMD), so unfrozen
    /// objects get pipelines without it.
    base_frost: [wgpu::RenderPipeline; 2],
    add_frost: [wgpu::RenderPipeline; 2],
    /// The planar reflection's cheap shader: `fs_base` (sun, ambient, the first 4 lights, no
    /// frost), depth-tested and written, front faces clockwise (the mirror flips winding).
    reflect: [wgpu::RenderPipeline; 2],
    shadow: wgpu::RenderPipeline,
    sky_lut: wgpu::RenderPipeline,
    sky: wgpu::RenderPipeline,
    skin: wgpu::ComputePipeline,
}

/// A drawable: a scene object or the renderer's own sea plane.
struct Drawable {
    mesh: usize,
    material: usize,
    cast_shadows: bool,
    first_person: bool,
    /// Index into `skinned` when the mesh is skinned.
    skinned: Option<usize>,
    /// Scene object index (None for the sea and the reflection batches).
    object: Option<usize>,
    in_reflection: InReflection,
    /// A static object merged into a reflection batch: the reflection draws the batch.
    batched: bool,
}

/// The camera and sun of a frame, as the HDR post passes need them.
struct HdrPostView {
    view: Mat4,
    prev_view: Mat4,
    proj: Mat4,
    cam_fwd: Vec3,
    sun_dir: Vec3,
    sun_up: bool,
    near: f32,
}

/// Per-frame CPU state of a drawable.
#[derive(Clone, Copy)]
struct DrawState {
    center: Vec3,
    radius: f32,
    /// Its transform or bones changed since the previous frame (object motion blur draws it).
    moving: bool,
    /// Upper bound of any vertex's motion since the previous frame (world units).
    motion: f32,
    /// Its frost amount is above 0 this frame (drawn with the frost pipelines).
    frozen: bool,
    /// How it appears in the planar reflection; `Only` objects skip every main-view pass.
    in_reflection: InReflection,
}

impl DrawState {
    /// Drawn in the main view (not a reflection-only stand-in).
    fn main(&self) -> bool {
        self.in_reflection != InReflection::Only
    }
}

pub struct Renderer {
    pub settings: RenderSettings,
    targets: Targets,
    pipelines: Pipelines,
    frame_buf: wgpu::Buffer,
    frame_bind: wgpu::BindGroup,
    sky_bind: wgpu::BindGroup,
    lut_frame_bind: wgpu::BindGroup,
    object_bind: wgpu::BindGroup,
    batch_bind: wgpu::BindGroup,
    shadow_view_bind: wgpu::BindGroup,
    objects: UniformArray,
    batches: UniformArray,
    shadow_views: UniformArray,
    point_faces_buf: wgpu::Buffer,
    meshes: Vec<GpuMesh>,
    materials: Vec<GpuMaterial>,
    skinned: Vec<SkinnedInstance>,
    drawables: Vec<Drawable>,
    sun_layers: Vec<wgpu::TextureView>,
    point_layers: Vec<wgpu::TextureView>,
    sky_lut_view: wgpu::TextureView,
    frost: crate::frozen::FrostGpu,
    water: Option<crate::water::Water>,
    /// The planar reflection (exactly when there is water), its frame and sky bind groups.
    reflection: Option<crate::water::reflection::Reflection>,
    refl_frame_bind: Option<wgpu::BindGroup>,
    refl_sky_bind: Option<wgpu::BindGroup>,
    bloom: Bloom,
    motion_blur: crate::post::motion_blur::MotionBlur,
    sun_shafts: crate::post::sun_shafts::SunShafts,
    /// Sums of `--motion-reference` sub-frames (created on first use).
    motion_reference: Option<crate::post::motion_blur::reference::Accumulator>,
    /// Set while rendering reference sub-frames: the HDR result is summed, post is skipped.
    accumulating: bool,
    exposure: AutoExposure,
    tonemap: TonemapPass,
    /// Tonemapping into `Targets::ldr` when a grade follows.
    tonemap_ldr: TonemapPass,
    grade: crate::post::grade::GradePass,
    profiler: wgpu_profiler::GpuProfiler,
    /// Statistics of the last rendered frame.
    pub stats: FrameStats,
    /// GPU pass times of the most recent frame whose queries have resolved.
    pub gpu_times: Vec<(String, f64)>,
    frames_rendered: u64,
}

fn max_size(gpu: &Gpu) -> u32 {
    gpu.limits.max_texture_dimension_2d.min(16384)
}

fn vertex_layouts() -> [wgpu::VertexBufferLayout<'static>; 2] {
    const A0: [wgpu::VertexAttribute; 4] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Float32x4];
    const A1: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![4 => Float32x3];
    [
        wgpu::VertexBufferLayout {
            array_stride: VERTEX_STRIDE,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &A0,
        },
        wgpu::VertexBufferLayout {
            array_stride: VERTEX_STRIDE,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &A1,
        },
    ]
}

/// The WGSL of the scene passes; it imports what it needs (see [`crate::shaders`]).
pub fn scene_wgsl() -> &'static str {
    include_str!("scene_pass/scene.wgsl")
}
pub fn sky_wgsl() -> &'static str {
    super::sky::WGSL
}
pub fn shadow_wgsl() -> &'static str {
    include_str!("shadow/shadow.wgsl")
}
pub fn skin_wgsl() -> &'static str {
    super::skin::WGSL
}

impl Renderer {
    /// Upload `scene` and build every pipeline for `size` (width, height).
    pub fn new(
        gpu: &Gpu,
        scene: &Scene,
        size: (u32, u32),
        settings: RenderSettings,
    ) -> Result<Renderer, RenderError> {
        let max = max_size(gpu);
        if size.0 == 0 || size.1 == 0 || size.0 > max || size.1 > max {
            return Err(RenderError::Size(size.0, size.1, max));
        }
        settings.validate().map_err(RenderError::Settings)?;
        scene.validate()?;
        let d = &gpu.device;
        let vf = wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT;
        let fs = wgpu::ShaderStages::FRAGMENT;
        let d2a = wgpu::TextureViewDimension::D2Array;
        let frame_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &[
                layout::uniform(0, vf, false),
                layout::depth_texture(1, fs, d2a),
                layout::sampler(2, fs, wgpu::SamplerBindingType::Comparison),
                layout::depth_texture(3, fs, d2a),
                layout::uniform(4, fs, false),
                layout::texture(5, fs, wgpu::TextureViewDimension::D2, true),
                layout::sampler(6, fs, wgpu::SamplerBindingType::Filtering),
                // Frozen surfaces: settings, droplet texture, glitter vectors.
                layout::uniform(7, fs, false),
                layout::texture(8, fs, wgpu::TextureViewDimension::D2, true),
                layout::texture(9, fs, wgpu::TextureViewDimension::D2, true),
            ],
        });
        let object_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object"),
            entries: &[layout::uniform(0, vf, true)],
        });
        let material_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("material"),
            entries: &[
                layout::uniform(0, fs, false),
                layout::texture(1, fs, wgpu::TextureViewDimension::D2, true),
                layout::texture(2, fs, wgpu::TextureViewDimension::D2, true),
                layout::sampler(3, fs, wgpu::SamplerBindingType::Filtering),
            ],
        });
        let batch_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("light_batch"),
            entries: &[layout::uniform(0, fs, true)],
        });
        let shadow_view_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow_view"),
            entries: &[layout::uniform(0, wgpu::ShaderStages::VERTEX, true)],
        });
        let sky_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("sky"),
            entries: &[
                layout::uniform(0, fs, false),
                layout::texture(1, fs, wgpu::TextureViewDimension::D2, true),
                layout::sampler(2, fs, wgpu::SamplerBindingType::Filtering),
            ],
        });
        let cs = wgpu::ShaderStages::COMPUTE;
        let skin_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("skin"),
            entries: &[
                layout::storage(0, cs, true),
                layout::storage(1, cs, true),
                layout::storage(2, cs, true),
                layout::storage(3, cs, true),
                layout::storage(4, cs, false),
                layout::uniform(5, cs, false),
            ],
        });

        let pipelines = Self::create_pipelines(
            gpu,
            &frame_layout,
            &object_layout,
            &material_layout,
            &batch_layout,
            &shadow_view_layout,
            &sky_layout,
            &skin_layout,
        );

        // Scene upload: meshes, materials (+ the sea's), drawables.
        let mut meshes: Vec<GpuMesh> = scene
            .meshes
            .iter()
            .map(|m| gpu_scene::upload_mesh(gpu, m))
            .collect();
        let mat_sampler = d.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("material"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            anisotropy_clamp: gpu.anisotropy(),
            ..Default::default()
        });
        let sea_material = Material {
            name: "sea".into(),
            model: ShadingModel::Ggx,
            base_color: [
                scene.sea.color[0],
                scene.sea.color[1],
                scene.sea.color[2],
                1.0,
            ],
            roughness: 0.12,
            f0: 0.02,
            ..Default::default()
        };
        let materials = gpu_scene::upload_materials(
            gpu,
            scene,
            std::slice::from_ref(&sea_material),
            &material_layout,
            &mat_sampler,
        );
        let mut drawables: Vec<Drawable> = scene
            .objects
            .iter()
            .enumerate()
            .map(|(i, o): (usize, &Object)| Drawable {
                mesh: o.mesh,
                material: o.material,
                cast_shadows: o.cast_shadows && o.in_reflection != InReflection::Only,
                first_person: o.first_person,
                skinned: None,
                object: Some(i),
                in_reflection: o.in_reflection,
                batched: false,
            })
            .collect();
        let water = if scene.sea.enabled && settings.water.enabled {
            Some(
                crate::water::Water::new(
                    gpu,
                    settings.water.clone(),
                    &frame_layout,
                    HDR_FORMAT,
                    DEPTH_FORMAT,
                )
                .map_err(RenderError::Settings)?,
            )
        } else {
            None
        };
        if scene.sea.enabled && water.is_none() {
            let mut sea = MeshData::plane("sea", 6000.0, 48);
            sea.transform(Mat4::from_translation(Vec3::Y * scene.sea.level));
            meshes.push(gpu_scene::upload_mesh(gpu, &sea));
            drawables.push(Drawable {
                mesh: meshes.len() - 1,
                material: materials.len() - 1,
                cast_shadows: false,
                first_person: false,
                skinned: None,
                object: None,
                in_reflection: InReflection::Drawn,
                batched: false,
            });
        }
        // Static reflection batches: the reflection's draw-call minimisation merges static
        // objects per material and spatial cell into one mesh each (static batching).
        if water.is_some() {
            for (mesh, material, members) in reflection_batches(scene) {
                meshes.push(gpu_scene::upload_mesh(gpu, &mesh));
                for &m in &members {
                    drawables[m].batched = true;
                }
                drawables.push(Drawable {
                    mesh: meshes.len() - 1,
                    material,
                    cast_shadows: false,
                    first_person: false,
                    skinned: None,
                    object: None,
                    in_reflection: InReflection::Only,
                    batched: false,
                });
            }
        }
        // Skinned instances: one pair of output buffers per skinned object.
        let mut skinned = Vec::new();
        for (di, dr) in drawables.iter_mut().enumerate() {
            let Some(oi) = dr.object else { continue };
            let Some(skin) = scene.objects[oi].skin else {
                continue;
            };
            let mesh = &meshes[dr.mesh];
            let Some((ids, weights)) = &mesh.skin_inputs else {
                continue;
            };
            let joint_count = scene.skins[skin].joints.len().max(1);
            let size = mesh.vertex_count as u64 * VERTEX_STRIDE;
            let out = |label| {
                d.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size,
                    // COPY_SRC: tests read the skinned vertices back (`skinned_vertices`).
                    usage: wgpu::BufferUsages::VERTEX
                        | wgpu::BufferUsages::STORAGE
                        | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                })
            };
            let joints = |label| {
                d.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size: joint_count as u64 * 64,
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            };
            let current = out("skin.current");
            let previous = out("skin.previous");
            let joints_current = joints("skin.joints_current");
            let joints_previous = joints("skin.joints_previous");
            let params = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("skin.params"),
                contents: bytemuck::cast_slice(&[mesh.vertex_count, 0, 0, 0]),
                usage: wgpu::BufferUsages::UNIFORM,
            });
            let bind = |j: &wgpu::Buffer, o: &wgpu::Buffer| {
                d.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("skin"),
                    layout: &skin_layout,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 0,
                            resource: mesh.vertices.as_entire_binding(),
                        },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: ids.as_entire_binding(),
                        },
                        wgpu::BindGroupEntry {
                            binding: 2,
                            resource: weights.as_entire_binding(),
                        },
                        wgpu::BindGroupEntry {
                            binding: 3,
                            resource: j.as_entire_binding(),
                        },
                        wgpu::BindGroupEntry {
                            binding: 4,
                            resource: o.as_entire_binding(),
                        },
                        wgpu::BindGroupEntry {
                            binding: 5,
                            resource: params.as_entire_binding(),
                        },
                    ],
                })
            };
            let bind_current = bind(&joints_current, &current);
            let bind_previous = bind(&joints_previous, &previous);
            dr.skinned = Some(skinned.len());
            skinned.push(SkinnedInstance {
                object: di,
                current,
                previous,
                joints_current,
                joints_previous,
                bind_current,
                bind_previous,
                joint_count,
            });
        }

        // Uniform arrays.
        let objects = UniformArray::new(gpu, "objects", drawables.len());
        let max_batches = scene.point_lights.len().div_ceil(LIGHTS_PER_PASS).max(1);
        let batches = UniformArray::new(gpu, "light_batches", max_batches);
        let shadow_views = UniformArray::new(gpu, "shadow_views", 4 + MAX_POINT_SHADOWS * 6);
        let frame_buf = util::uniform_buffer(gpu, "frame", std::mem::size_of::<FrameUniform>());
        let point_faces_buf = util::uniform_buffer(gpu, "point_faces", 48 * 64);

        // Shadow maps.
        let sres = settings.shadows.cascade_resolution;
        let sun_shadow = d.create_texture(&wgpu::TextureDescriptor {
            label: Some("shadow.sun"),
            size: wgpu::Extent3d {
                width: sres,
                height: sres,
                depth_or_array_layers: 4,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: SHADOW_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let layer_views = |t: &wgpu::Texture, n: u32| -> Vec<wgpu::TextureView> {
            (0..n)
                .map(|l| {
                    t.create_view(&wgpu::TextureViewDescriptor {
                        dimension: Some(wgpu::TextureViewDimension::D2),
                        base_array_layer: l,
                        array_layer_count: Some(1),
                        ..Default::default()
                    })
                })
                .collect()
        };
        let sun_layers = layer_views(&sun_shadow, 4);
        let pres = settings.shadows.point_resolution;
        // One spare layer: the GL backend guesses a cube array for layer counts divisible by 6.
        let point_layer_count = (MAX_POINT_SHADOWS * 6 + 1) as u32;
        let point_shadow = d.create_texture(&wgpu::TextureDescriptor {
            label: Some("shadow.points"),
            size: wgpu::Extent3d {
                width: pres,
                height: pres,
                depth_or_array_layers: point_layer_count,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: SHADOW_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let point_layers = layer_views(&point_shadow, point_layer_count);
        let array_view = |t: &wgpu::Texture| {
            t.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                ..Default::default()
            })
        };
        // COPY_SRC: tests read the table back (`sky_lut`).
        let sky_lut = util::render_target(
            gpu,
            "sky.lut",
            super::sky::LUT_SIZE,
            HDR_FORMAT,
            wgpu::TextureUsages::COPY_SRC,
        );
        let sky_lut_view = sky_lut.create_view(&wgpu::TextureViewDescriptor::default());
        let cmp_sampler = d.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let clamp_sampler = d.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("clamp"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            ..Default::default()
        });
        let frost = crate::frozen::FrostGpu::new(gpu);
        let frame_group = |frame_buf: &wgpu::Buffer| {
            d.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("frame"),
                layout: &frame_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: frame_buf.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(&array_view(&sun_shadow)),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::Sampler(&cmp_sampler),
                    },
                    wgpu::BindGroupEntry {
                        binding: 3,
                        resource: wgpu::BindingResource::TextureView(&array_view(&point_shadow)),
                    },
                    wgpu::BindGroupEntry {
                        binding: 4,
                        resource: point_faces_buf.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 5,
                        resource: wgpu::BindingResource::TextureView(&sky_lut_view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 6,
                        resource: wgpu::BindingResource::Sampler(&clamp_sampler),
                    },
                    wgpu::BindGroupEntry {
                        binding: 7,
                        resource: frost.uniform.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 8,
                        resource: wgpu::BindingResource::TextureView(&frost.droplets),
                    },
                    wgpu::BindGroupEntry {
                        binding: 9,
                        resource: wgpu::BindingResource::TextureView(&frost.glitter),
                    },
                ],
            })
        };
        let frame_bind = frame_group(&frame_buf);
        // The LUT pass reads only the frame uniform; bind a dummy texture for binding 1.
        let dummy = util::solid_texture(gpu, "dummy", [0; 4], HDR_FORMAT);
        let sky_group = |tex: &wgpu::TextureView, frame_buf: &wgpu::Buffer| {
            d.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("sky"),
                layout: &sky_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: frame_buf.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(tex),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::Sampler(&clamp_sampler),
                    },
                ],
            })
        };
        let sky_bind = sky_group(&sky_lut_view, &frame_buf);
        let lut_frame_bind = sky_group(&dummy, &frame_buf);
        let reflection = water.as_ref().map(|w| {
            let size =
                crate::water::reflection::Reflection::size_for(size, w.settings.reflection_scale);
            crate::water::reflection::Reflection::new(
                gpu,
                size,
                HDR_FORMAT,
                DEPTH_FORMAT,
                std::mem::size_of::<FrameUniform>() as u64,
            )
        });
        let refl_frame_bind = reflection.as_ref().map(|r| frame_group(&r.frame_buf));
        let refl_sky_bind = reflection
            .as_ref()
            .map(|r| sky_group(&sky_lut_view, &r.frame_buf));
        let dyn_bind = |l: &wgpu::BindGroupLayout, b: &wgpu::Buffer, size: usize, label| {
            d.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(label),
                layout: l,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: b,
                        offset: 0,
                        size: wgpu::BufferSize::new(size as u64),
                    }),
                }],
            })
        };
        let object_bind = dyn_bind(
            &object_layout,
            &objects.buffer,
            std::mem::size_of::<ObjectUniform>(),
            "object",
        );
        let batch_bind = dyn_bind(
            &batch_layout,
            &batches.buffer,
            std::mem::size_of::<LightBatchUniform>(),
            "light_batch",
        );
        let shadow_view_bind =
            dyn_bind(&shadow_view_layout, &shadow_views.buffer, 64, "shadow_view");

        let targets = Targets::new(gpu, size);
        let bloom = Bloom::new(gpu, size);
        let motion_blur =
            crate::post::motion_blur::MotionBlur::new(gpu, size, &frame_layout, &object_layout);
        let sun_shafts =
            crate::post::sun_shafts::SunShafts::new(gpu, size, settings.sun_shafts.downsample);
        let exposure = AutoExposure::new(gpu);
        let tonemap = TonemapPass::new(gpu, OUTPUT_FORMAT);
        let tonemap_ldr = TonemapPass::new(gpu, LDR_FORMAT);
        let grade = crate::post::grade::GradePass::new(gpu, OUTPUT_FORMAT);
        let profiler = wgpu_profiler::GpuProfiler::new(
            &gpu.device,
            wgpu_profiler::GpuProfilerSettings {
                enable_timer_queries: gpu.has_timestamps(),
                enable_debug_groups: false,
                max_num_pending_frames: 4,
            },
        )
        .map_err(|e| {
            RenderError::Gpu(GpuError::Device {
                adapter: gpu.info.name.clone(),
                message: e.to_string(),
            })
        })?;

        // Shader or pipeline errors are bugs; report them here rather than on the first frame.
        gpu.check_errors()?;
        Ok(Renderer {
            settings,
            targets,
            pipelines,
            frame_buf,
            frame_bind,
            sky_bind,
            lut_frame_bind,
            object_bind,
            batch_bind,
            shadow_view_bind,
            objects,
            batches,
            shadow_views,
            point_faces_buf,
            meshes,
            materials,
            skinned,
            drawables,
            sun_layers,
            point_layers,
            water,
            reflection,
            refl_frame_bind,
            refl_sky_bind,
            sky_lut_view,
            frost,
            bloom,
            motion_blur,
            sun_shafts,
            motion_reference: None,
            accumulating: false,
            exposure,
            tonemap,
            tonemap_ldr,
            grade,
            profiler,
            stats: FrameStats::default(),
            gpu_times: Vec::new(),
            frames_rendered: 0,
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn create_pipelines(
        gpu: &Gpu,
        frame: &wgpu::BindGroupLayout,
        object: &wgpu::BindGroupLayout,
        material: &wgpu::BindGroupLayout,
        batch: &wgpu::BindGroupLayout,
        shadow_view: &wgpu::BindGroupLayout,
        sky: &wgpu::BindGroupLayout,
        skin: &wgpu::BindGroupLayout,
    ) -> Pipelines {
        let d = &gpu.device;
        let scene_module = gpu.shader("scene", scene_wgsl());
        let pl = |label, layouts: &[Option<&wgpu::BindGroupLayout>]| {
            d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: layouts,
                immediate_size: 0,
            })
        };
        let prepass_layout = pl("prepass", &[Some(frame), Some(object), Some(material)]);
        let lit_layout = pl(
            "lit",
            &[Some(frame), Some(object), Some(material), Some(batch)],
        );
        let buffers = vertex_layouts();
        let bufs = [Some(buffers[0].clone()), Some(buffers[1].clone())];
        let make = |label: &str,
                    layout: &wgpu::PipelineLayout,
                    fs: &str,
                    targets: &[Option<wgpu::ColorTargetState>],
                    write: bool,
                    compare: wgpu::CompareFunction,
                    cull: Option<wgpu::Face>,
                    frost: bool,
                    mirrored: bool| {
            let constants = [("FROST_LAYER", if frost { 1.0 } else { 0.0 })];
            d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module: &scene_module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &bufs,
                },
                primitive: wgpu::PrimitiveState {
                    cull_mode: cull,
                    front_face: if mirrored {
                        wgpu::FrontFace::Cw
                    } else {
                        wgpu::FrontFace::Ccw
                    },
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(write),
                    depth_compare: Some(compare),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &scene_module,
                    entry_point: Some(fs),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        ..Default::default()
                    },
                    targets,
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let t = |format, blend| {
            Some(wgpu::ColorTargetState {
                format,
                blend,
                write_mask: wgpu::ColorWrites::ALL,
            })
        };
        let prepass_targets = [
            t(NORMAL_FORMAT, None),
            t(ID_FORMAT, None),
            t(VELOCITY_FORMAT, None),
        ];
        let add_blend = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent::REPLACE,
        };
        let culls = [Some(wgpu::Face::Back), None];
        let prepass = culls.map(|c| {
            make(
                "scene.prepass",
                &prepass_layout,
                "fs_prepass",
                &prepass_targets,
                true,
                wgpu::CompareFunction::Greater,
                c,
                false,
                false,
            )
        });
        let lit = |label, fs, blend, frost| {
            culls.map(|c| {
                make(
                    label,
                    &lit_layout,
                    fs,
                    &[t(HDR_FORMAT, blend)],
                    false,
                    wgpu::CompareFunction::Equal,
                    c,
                    frost,
                    false,
                )
            })
        };
        let base = lit("scene.opaque", "fs_base", None, false);
        let add = lit("scene.opaque.add", "fs_add", Some(add_blend), false);
        let base_frost = lit("scene.opaque.frozen", "fs_base", None, true);
        let add_frost = lit("scene.opaque.add.frozen", "fs_add", Some(add_blend), true);
        let reflect = culls.map(|c| {
            make(
                "water.reflection",
                &lit_layout,
                "fs_base",
                &[t(HDR_FORMAT, None)],
                true,
                wgpu::CompareFunction::Greater,
                c,
                false,
                true,
            )
        });

        let shadow_module = gpu.shader("shadow", shadow_wgsl());
        let shadow_layout = pl("shadow", &[Some(shadow_view), Some(object)]);
        let pos_only = [wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32x3,
            offset: 0,
            shader_location: 0,
        }];
        let shadow = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("shadow"),
            layout: Some(&shadow_layout),
            vertex: wgpu::VertexState {
                module: &shadow_module,
                entry_point: Some("vs_shadow"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: VERTEX_STRIDE,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &pos_only,
                })],
            },
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: SHADOW_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::LessEqual),
                stencil: Default::default(),
                bias: wgpu::DepthBiasState {
                    constant: 2,
                    slope_scale: 2.0,
                    clamp: 0.0,
                },
            }),
            multisample: Default::default(),
            fragment: None,
            multiview_mask: None,
            cache: None,
        });

        let sky_module = gpu.shader("sky", sky_wgsl());
        let sky_layout = pl("sky", &[Some(sky)]);
        let sky_lut = util::fullscreen_pipeline(
            gpu,
            "sky.lut",
            &sky_layout,
            &sky_module,
            "fs_lut",
            HDR_FORMAT,
            None,
        );
        let sky_pipe = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("sky"),
            layout: Some(&sky_layout),
            vertex: wgpu::VertexState {
                module: &sky_module,
                entry_point: Some("vs_sky"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::Equal),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &sky_module,
                entry_point: Some("fs_sky"),
                compilation_options: Default::default(),
                targets: &[t(HDR_FORMAT, None)],
            }),
            multiview_mask: None,
            cache: None,
        });

        let skin_module = gpu.shader("skin", skin_wgsl());
        let skin_pl = pl("skin", &[Some(skin)]);
        let skin = d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("skin"),
            layout: Some(&skin_pl),
            module: &skin_module,
            entry_point: Some("cs_skin"),
            compilation_options: Default::default(),
            cache: None,
        });
        Pipelines {
            prepass,
            base,
            add,
            base_frost,
            add_frost,
            reflect,
            shadow,
            sky_lut,
            sky: sky_pipe,
            skin,
        }
    }

    pub fn size(&self) -> (u32, u32) {
        self.targets.size
    }

    /// Resize the render targets. A zero size (a minimised window) is ignored.
    pub fn resize(&mut self, gpu: &Gpu, size: (u32, u32)) -> Result<(), RenderError> {
        if size.0 == 0 || size.1 == 0 || size == self.targets.size {
            return Ok(());
        }
        let max = max_size(gpu);
        if size.0 > max || size.1 > max {
            return Err(RenderError::Size(size.0, size.1, max));
        }
        self.targets = Targets::new(gpu, size);
        self.bloom = Bloom::new(gpu, size);
        self.motion_blur.resize(gpu, size);
        self.sun_shafts
            .resize(gpu, size, self.settings.sun_shafts.downsample);
        self.motion_reference = None;
        Ok(())
    }

    pub fn targets(&self) -> &Targets {
        &self.targets
    }

    /// The display-referred output of the last frame (`Rgba8Unorm`, sRGB-encoded values).
    pub fn output(&self) -> &wgpu::Texture {
        &self.targets.output
    }

    /// The HDR scene colour of the last frame, after exposure... (linear, before exposure).
    pub fn hdr(&self) -> &wgpu::Texture {
        &self.targets.hdr
    }

    /// The sky radiance table of the last frame (for tests against the CPU atmosphere).
    #[doc(hidden)]
    pub fn sky_lut(&self) -> &wgpu::Texture {
        self.sky_lut_view.texture()
    }

    /// The skinned vertices (12 floats each, as `gpu_scene::interleave`) of scene object
    /// `object` for the last frame and the one before, if it is skinned (for tests against
    /// the CPU skinning).
    #[doc(hidden)]
    pub fn skinned_vertices(&self, object: usize) -> Option<(&wgpu::Buffer, &wgpu::Buffer)> {
        self.skinned
            .iter()
            .find(|s| self.drawables[s.object].object == Some(object))
            .map(|s| (&s.current, &s.previous))
    }

    /// The exposure multiplier used by the last frame (reads the GPU state back when auto).
    pub fn current_exposure(&self, gpu: &Gpu) -> Result<f32, GpuError> {
        if !self.settings.exposure.auto {
            return Ok(ev100_to_exposure(self.settings.exposure.fixed_ev)
                * 2f32.powf(self.settings.exposure.compensation));
        }
        crate::gpu::readback::read_buffer_f32(gpu, self.exposure.buffer(), 1).map(|v| v[0])
    }

    /// Render one frame into [`Renderer::output`] and submit it.
    pub fn render(
        &mut self,
        gpu: &Gpu,
        scene: &Scene,
        input: &FrameInput,
    ) -> Result<(), RenderError> {
        let cpu_start = Instant::now();
        let mut stats = FrameStats::default();
        let s = self.settings.clone();
        s.validate().map_err(RenderError::Settings)?;
        let (w, h) = self.targets.size;
        let aspect = w as f32 / h as f32;
        let cam = &scene.camera;
        let t = input.time;
        let tp = t - input.dt;

        // ---- camera
        let view = input.camera.view();
        let prev_view = input.prev_camera.view();
        let proj = camera::projection(cam.fov_y_deg, aspect, cam.near);
        let view_proj = proj * view;
        let prev_view_proj = proj * prev_view;
        let inv_view = view.inverse();
        let prev_inv_view = prev_view.inverse();
        let frustum = Frustum::from_matrix(view_proj);
        let cam_pos = input.camera.position;
        let cam_fwd = (input.camera.target - input.camera.position).normalize_or(Vec3::NEG_Z);

        // ---- sun and sky
        let sun_dir = scene.sun.direction_at(t);
        let sky = &s.sky;
        let trans = super::sky::sun_transmittance(sun_dir, sky.rayleigh, sky.mie);
        let sun_color = trans * scene.sun.intensity;
        let amb = super::sky::ambient_hemisphere(
            sun_dir,
            sky.rayleigh,
            sky.mie,
            Vec3::new(0.25, 0.22, 0.18),
        );
        let amb = amb.map(|a| a * scene.sun.intensity + Vec3::new(0.002, 0.003, 0.006));

        // Live water settings (the viewer's panel); a change of simulation or grid needs a
        // new renderer (`WaterSettings::needs_rebuild`) and is left to the caller.
        if let Some(w) = &mut self.water {
            w.set_live_settings(&s.water);
        }

        // ---- planar reflection: whether to re-render it this frame (update tricks)
        let mut refl_update = None;
        let mut refl_available = false;
        if let (Some(water), Some(refl)) = (&self.water, &mut self.reflection) {
            let ws = &water.settings;
            refl.ensure_size(
                gpu,
                crate::water::reflection::Reflection::size_for((w, h), ws.reflection_scale),
                HDR_FORMAT,
                DEPTH_FORMAT,
            );
            // Deliver finished occlusion readbacks (never waits).
            let _ = gpu.device.poll(wgpu::PollType::Poll);
            let ratio = refl.water_ratio(w as u64 * h as u64);
            if ws.reflection && cam_pos.y > scene.sea.level {
                refl_update = ws.reflection_policy().decide(
                    refl.last.as_ref(),
                    t,
                    self.frames_rendered,
                    cam_pos,
                    cam_fwd,
                    ratio,
                );
                refl_available = refl_update.is_some() || refl.last.is_some();
            } else {
                // Switched off or under water: the next reflection starts afresh.
                refl.last = None;
            }
            stats.counter(
                "reflection_updates",
                if refl_update.is_some() { 1.0 } else { 0.0 },
            );
        }

        // ---- water simulation (before objects: floating objects sample it)
        if let (Some(water), Some(refl)) = (&mut self.water, &self.reflection) {
            let (refl_view, refl_size) = (refl.view(), refl.size());
            water.prepare(
                gpu,
                t,
                input.dt,
                scene.sea.level,
                cam_pos,
                cam_fwd,
                refl_available,
                refl_size,
            );
            water.ensure_size(
                gpu,
                (w, h),
                HDR_FORMAT,
                &self.targets.depth_view,
                refl_view,
                refl_size,
                &self.targets.normal_view,
            );
        }

        // ---- objects at t and t - dt (floating ones placed on the water first, so that
        // their children — a boat's cabin, its lantern — follow)
        let (worlds, prev_worlds) = {
            let now = self.water.as_ref().map(|w| w.surface_now());
            let before = self.water.as_ref().map(|w| w.surface_prev());
            (
                object_worlds(
                    scene,
                    t,
                    now.as_ref().map(|s| s as &dyn seafrost_ocean::WaterSurface),
                ),
                object_worlds(
                    scene,
                    tp,
                    before
                        .as_ref()
                        .map(|s| s as &dyn seafrost_ocean::WaterSurface),
                ),
            )
        };
        let mut states = Vec::with_capacity(self.drawables.len());
        for (i, dr) in self.drawables.iter().enumerate() {
            // Object motion blur: did the object's own transform change, and by how much.
            let mut motion = (false, 0.0);
            let (model, prev) = match dr.object {
                Some(o) => {
                    let m = worlds[o];
                    let p = prev_worlds[o];
                    let mesh = &self.meshes[dr.mesh];
                    motion = (
                        m != p,
                        crate::post::motion_blur::object::motion_bound(
                            m,
                            p,
                            mesh.center,
                            mesh.radius,
                        ),
                    );
                    if dr.first_person {
                        (inv_view * m, prev_inv_view * p)
                    } else {
                        (m, p)
                    }
                }
                None => (Mat4::IDENTITY, Mat4::IDENTITY),
            };
            let normal_matrix = Mat4::from_mat3(glam::Mat3::from_mat4(model).inverse().transpose());
            let mut flags = if dr.first_person { 1 } else { 0 };
            // Frozen surfaces: the frost amount now (f32 bits) and the snow space.
            let frost = match dr.object {
                Some(o) => {
                    let ob = &scene.objects[o];
                    if ob.frost.snow_space == crate::frozen::SnowSpace::Object {
                        flags |= crate::frozen::FLAG_SNOW_OBJECT_SPACE;
                    }
                    crate::frozen::object_amount(ob, &scene.materials[ob.material], t, &s.frost)
                }
                None => 0.0,
            };
            self.objects.set(
                i,
                &ObjectUniform {
                    model: model.to_cols_array_2d(),
                    prev_model: prev.to_cols_array_2d(),
                    normal_matrix: normal_matrix.to_cols_array_2d(),
                    params: [i as u32 + 1, flags, frost.to_bits(), 0],
                },
            );
            let mesh = &self.meshes[dr.mesh];
            let (center, radius) = camera::transform_sphere(model, mesh.center, mesh.radius);
            let in_reflection = dr.in_reflection;
            states.push(DrawState {
                center,
                radius,
                moving: motion.0,
                motion: motion.1,
                frozen: frost > 0.0,
                in_reflection,
            });
        }
        self.objects.upload(gpu, self.drawables.len());

        // ---- cascades
        let sh = &s.shadows;
        let ncasc = sh.cascades as usize;
        let splits = camera::cascade_splits(cam.near, sh.distance, ncasc, sh.split_lambda);
        let mut cascades = Vec::new();
        let mut prev_split = cam.near;
        let sun_up = sun_dir.y > -0.05;
        for &sp in &splits {
            cascades.push(camera::fit_cascade(
                cam_pos,
                cam_fwd,
                cam.fov_y_deg,
                aspect,
                prev_split,
                sp,
                sun_dir,
                sh.cascade_resolution,
                300.0,
            ));
            prev_split = sp;
        }
        let mut cascade_vp = [[[0.0f32; 4]; 4]; 4];
        let mut cascade_far = [f32::MAX; 4];
        let mut cascade_texel = [0.0f32; 4];
        for (i, c) in cascades.iter().enumerate() {
            cascade_vp[i] = c.view_proj.to_cols_array_2d();
            cascade_far[i] = c.far;
            cascade_texel[i] = c.texel;
            self.shadow_views.set(i, &c.view_proj.to_cols_array_2d());
        }

        // ---- point lights: positions, frustum culling, shadow slots
        struct LightNow {
            pos: Vec3,
            radius: f32,
            color: Vec3,
            shadow_slot: i32,
        }
        let mut lights: Vec<LightNow> = Vec::new();
        for (i, l) in scene.point_lights.iter().enumerate() {
            let pos = light_position(scene, i, t, &worlds);
            if l.intensity <= 0.0 || !frustum.intersects_sphere(pos, l.radius) {
                continue;
            }
            lights.push(LightNow {
                pos,
                radius: l.radius,
                color: Vec3::from(l.color) * l.intensity,
                shadow_slot: -1,
            });
        }
        // Shadow slots go to the shadow-casting lights nearest the camera.
        let mut order: Vec<usize> = (0..lights.len()).collect();
        order.sort_by(|&a, &b| {
            let da = lights[a].pos.distance_squared(cam_pos);
            let db = lights[b].pos.distance_squared(cam_pos);
            da.total_cmp(&db)
        });
        let mut face_mats = vec![[[0.0f32; 4]; 4]; 48];
        let mut slot_faces: Vec<(usize, [Mat4; 6])> = Vec::new();
        let casts: Vec<bool> = {
            let mut v = Vec::new();
            for (i, l) in scene.point_lights.iter().enumerate() {
                let pos = light_position(scene, i, t, &worlds);
                if l.intensity <= 0.0 || !frustum.intersects_sphere(pos, l.radius) {
                    continue;
                }
                v.push(l.cast_shadows);
            }
            v
        };
        for &li in &order {
            if slot_faces.len() >= (sh.max_point_shadows as usize).min(MAX_POINT_SHADOWS) {
                break;
            }
            if !casts[li] {
                continue;
            }
            let slot = slot_faces.len();
            let faces = camera::point_faces(lights[li].pos, lights[li].radius);
            for (f, m) in faces.iter().enumerate() {
                face_mats[slot * 6 + f] = m.to_cols_array_2d();
                self.shadow_views
                    .set(4 + slot * 6 + f, &m.to_cols_array_2d());
            }
            lights[li].shadow_slot = slot as i32;
            slot_faces.push((li, faces));
        }
        self.shadow_views.upload(gpu, 4 + slot_faces.len() * 6);
        gpu.queue
            .write_buffer(&self.point_faces_buf, 0, bytemuck::cast_slice(&face_mats));
        let nbatches = lights.len().div_ceil(LIGHTS_PER_PASS).max(1);
        for b in 0..nbatches {
            let mut u = LightBatchUniform::default();
            let chunk = lights
                .iter()
                .skip(b * LIGHTS_PER_PASS)
                .take(LIGHTS_PER_PASS);
            let mut n = 0;
            for (k, l) in chunk.enumerate() {
                u.lights[k] = PointLightGpu {
                    pos_radius: [l.pos.x, l.pos.y, l.pos.z, l.radius],
                    color_shadow: [l.color.x, l.color.y, l.color.z, l.shadow_slot as f32],
                };
                n += 1;
            }
            u.count = [n, 0, 0, 0];
            self.batches.set(b, &u);
        }
        self.batches.upload(gpu, nbatches);
        stats.counter("point_lights_visible", lights.len() as f64);
        stats.counter("light_passes", nbatches as f64);

        // ---- frame uniform
        let fu = FrameUniform {
            view: view.to_cols_array_2d(),
            proj: proj.to_cols_array_2d(),
            view_proj: view_proj.to_cols_array_2d(),
            inv_view_proj: view_proj.inverse().to_cols_array_2d(),
            prev_view_proj: prev_view_proj.to_cols_array_2d(),
            cascade_view_proj: cascade_vp,
            camera_pos: [cam_pos.x, cam_pos.y, cam_pos.z, t],
            prev_camera_pos: [
                input.prev_camera.position.x,
                input.prev_camera.position.y,
                input.prev_camera.position.z,
                input.dt,
            ],
            sun_dir: [
                sun_dir.x,
                sun_dir.y,
                sun_dir.z,
                if sun_up && sun_color.max_element() > 0.0 {
                    1.0
                } else {
                    0.0
                },
            ],
            sun_color: [sun_color.x, sun_color.y, sun_color.z, sky.ambient],
            viewport: [w as f32, h as f32, 1.0 / w as f32, 1.0 / h as f32],
            fog: [sky.fog_density, scene.sea.level, cam.near, 0.0],
            shadow: [
                ncasc as f32,
                sh.pcf_radius,
                sh.bias,
                1.0 / sh.cascade_resolution as f32,
            ],
            cascade_far,
            cascade_texel,
            point_shadow: [1.0 / sh.point_resolution as f32, sh.bias, 0.0, 0.0],
            sky: [sky.rayleigh, sky.mie, 1.0, scene.sun.intensity],
            ambient_up: amb[0].extend(0.0).to_array(),
            ambient_horizon: amb[1].extend(0.0).to_array(),
            ambient_down: amb[2].extend(0.0).to_array(),
        };
        gpu.queue
            .write_buffer(&self.frame_buf, 0, bytemuck::bytes_of(&fu));
        // The reflected camera's frame: mirrored view, oblique near plane at the water.
        let mut refl_frustum = None;
        if let (Some(_), Some(refl), Some(water)) = (refl_update, &mut self.reflection, &self.water)
        {
            use crate::water::reflection as wr;
            let ws = &water.settings;
            let rview = wr::mirror_view(view, scene.sea.level);
            let clip = glam::Vec4::new(
                0.0,
                1.0,
                0.0,
                -(scene.sea.level - ws.reflection_clip_offset),
            );
            let (rw, rh) = refl.size();
            let raspect = rw as f32 / rh as f32;
            let plain = camera::projection(cam.fov_y_deg, raspect, cam.near);
            let rproj = wr::oblique_projection(
                plain,
                wr::plane_to_view(rview, clip),
                cam.fov_y_deg,
                raspect,
            );
            let rvp = rproj * rview;
            let rcam = wr::mirror(scene.sea.level).transform_point3(cam_pos);
            let mut ru = fu;
            ru.view = rview.to_cols_array_2d();
            ru.proj = rproj.to_cols_array_2d();
            ru.view_proj = rvp.to_cols_array_2d();
            // Full-screen passes (the sky) rebuild rays from this: the plain projection's, as
            // the oblique one's far plane is no longer at infinity.
            ru.inv_view_proj = (plain * rview).inverse().to_cols_array_2d();
            ru.prev_view_proj = ru.view_proj;
            ru.camera_pos = [rcam.x, rcam.y, rcam.z, t];
            ru.prev_camera_pos = [rcam.x, rcam.y, rcam.z, input.dt];
            ru.viewport = [rw as f32, rh as f32, 1.0 / rw as f32, 1.0 / rh as f32];
            gpu.queue
                .write_buffer(&refl.frame_buf, 0, bytemuck::bytes_of(&ru));
            refl.last = Some(wr::LastUpdate {
                time: t,
                frame: self.frames_rendered,
                position: cam_pos,
                forward: cam_fwd,
            });
            refl_frustum = Some((Frustum::from_matrix(rvp), rcam));
        }
        self.frost.write(gpu, &s.frost);

        // Skin matrices at t and t - dt.
        for sk in &self.skinned {
            let o = self.drawables[sk.object]
                .object
                .expect("skinned drawables are scene objects");
            let skin = scene.objects[o].skin.expect("skinned");
            let cur = scene.skin_matrices(skin, t);
            let prev = scene.skin_matrices(skin, tp);
            let delta = crate::post::motion_blur::object::skin_delta(&cur, &prev);
            if delta > 0.0 {
                let mesh = &self.meshes[self.drawables[sk.object].mesh];
                let st = &mut states[sk.object];
                st.moving = true;
                st.motion += crate::post::motion_blur::object::skin_motion_bound(
                    delta,
                    mesh.center,
                    mesh.radius,
                    st.radius,
                );
            }
            let pad = |m: Vec<Mat4>| -> Vec<[[f32; 4]; 4]> {
                let mut v: Vec<_> = m.iter().map(|m| m.to_cols_array_2d()).collect();
                v.resize(sk.joint_count, Mat4::IDENTITY.to_cols_array_2d());
                v
            };
            gpu.queue
                .write_buffer(&sk.joints_current, 0, bytemuck::cast_slice(&pad(cur)));
            gpu.queue
                .write_buffer(&sk.joints_previous, 0, bytemuck::cast_slice(&pad(prev)));
        }
        stats.cpu("cpu.prepare", cpu_start.elapsed().as_secs_f64() * 1e3);

        // The sun shafts' resolution divisor is a setting that may change between frames.
        self.sun_shafts.resize(gpu, (w, h), s.sun_shafts.downsample);

        // ---- record
        if let Some(r) = &mut self.reflection {
            r.begin_occlusion();
        }
        let record_start = Instant::now();
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        self.pass_skinning(&mut encoder, &mut stats);
        self.pass_sky_lut(&mut encoder, &mut stats);
        if sun_up {
            self.pass_sun_shadows(&mut encoder, &mut stats, &states, &cascades);
        }
        self.pass_point_shadows(
            &mut encoder,
            &mut stats,
            &states,
            &slot_faces,
            &lights.iter().map(|l| (l.pos, l.radius)).collect::<Vec<_>>(),
        );
        self.pass_prepass(&mut encoder, &mut stats, &states, &frustum);
        let light_spheres: Vec<(Vec3, f32)> = lights.iter().map(|l| (l.pos, l.radius)).collect();
        self.pass_opaque(
            &mut encoder,
            &mut stats,
            &states,
            &frustum,
            &light_spheres,
            nbatches,
        );
        self.pass_sky(&mut encoder, &mut stats);
        if let Some((rf, rcam)) = &refl_frustum {
            self.pass_reflection(
                gpu,
                &mut encoder,
                &mut stats,
                &states,
                rf,
                *rcam,
                scene.sea.level,
                cam.fov_y_deg,
                view_proj,
            );
        }
        self.pass_water(&mut encoder, &mut stats);
        // Where the water is visible (the reflection's draw cuts use it a frame or two later).
        if let (Some(r), Some(wt)) = (&mut self.reflection, &self.water)
            && let Some(before) = wt.depth_copy_view()
        {
            let scope = self.profiler.scope("water.visibility", &mut encoder);
            r.record_visibility(
                gpu,
                scope.recorder,
                &self.targets.depth_view,
                before,
                (w, h),
            );
            stats.ran("water.visibility");
        }
        // HDR post: object and camera motion blur, sun shafts (post/motion_blur, post/sun_shafts),
        // then bloom, exposure and tonemapping.
        self.pass_blur_and_shafts(
            gpu,
            &mut encoder,
            &mut stats,
            &s,
            &states,
            &frustum,
            &HdrPostView {
                view,
                prev_view,
                proj,
                cam_fwd,
                sun_dir,
                sun_up: fu.sun_dir[3] > 0.0,
                near: cam.near,
            },
        );
        if self.accumulating {
            // A `--motion-reference` sub-frame: sum its HDR image, no post.
            let acc = self
                .motion_reference
                .as_mut()
                .expect("render_motion_reference creates the accumulator");
            acc.add(gpu, &mut encoder, &self.targets.hdr_view);
        } else {
            let look = s
                .grade
                .effective(scene.looks.as_ref(), scene.sun.hour_at(t));
            self.record_post(gpu, &mut encoder, &mut stats, &s, input.dt, look.as_ref());
            self.frames_rendered += 1;
        }
        self.submit(gpu, encoder, stats, record_start);
        if let Some(r) = &mut self.reflection {
            r.after_submit();
        }
        Ok(())
    }

    /// Bloom, exposure and tonemapping of the HDR target into the output, then the grade
    /// (`look`: None skips it and tonemaps straight into the output).
    fn record_post(
        &mut self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        stats: &mut FrameStats,
        s: &RenderSettings,
        dt: f32,
        look: Option<&crate::post::grade::Look>,
    ) {
        let (w, h) = self.targets.size;
        let bloom_view = if s.bloom.enabled {
            let scope = self.profiler.scope("post.bloom", encoder);
            let v = self
                .bloom
                .record(gpu, scope.recorder, &self.targets.hdr_view, s.bloom.radius);
            drop(scope);
            stats.ran("post.bloom");
            stats.pass("post.bloom").draw_calls += self.bloom.passes();
            Some(v)
        } else {
            None
        };
        let exposure = if s.exposure.auto {
            let scope = self.profiler.scope("post.exposure", encoder);
            self.exposure.record(
                gpu,
                scope.recorder,
                &self.targets.hdr_view,
                (w, h),
                &s.exposure,
                dt,
                self.frames_rendered == 0,
            );
            drop(scope);
            stats.ran("post.exposure");
            Exposure::Auto
        } else {
            Exposure::Fixed(
                ev100_to_exposure(s.exposure.fixed_ev) * 2f32.powf(s.exposure.compensation),
            )
        };
        {
            let scope = self.profiler.scope("post.tonemap", encoder);
            let (pass, target) = match look {
                Some(_) => (&self.tonemap_ldr, &self.targets.ldr_view),
                None => (&self.tonemap, &self.targets.output_view),
            };
            pass.record(
                gpu,
                scope.recorder,
                &self.targets.hdr_view,
                bloom_view.map(|v| {
                    (
                        self.bloom.view(v),
                        s.bloom.intensity,
                        1.0 / self.bloom.levels() as f32,
                    )
                }),
                exposure,
                Some(self.exposure.buffer()),
                s.tonemapper,
                target,
            );
            stats.draw("post.tonemap", 1);
        }
        if let Some(look) = look {
            let scope = self
                .profiler
                .scope(crate::post::grade::GradePass::TIMING_SCOPE, encoder);
            let size = self.targets.size;
            if self.grade.record(
                gpu,
                scope.recorder,
                &self.targets.ldr_view,
                &self.targets.output_view,
                size,
                look,
                self.frames_rendered as u32,
            ) {
                stats.draw(crate::post::grade::GradePass::TIMING_SCOPE, 1);
                stats.ran(crate::post::grade::GradePass::TIMING_SCOPE);
            }
        }
    }

    /// Resolve the timing queries, submit, and keep the frame's statistics.
    fn submit(
        &mut self,
        gpu: &Gpu,
        mut encoder: wgpu::CommandEncoder,
        mut stats: FrameStats,
        record_start: Instant,
    ) {
        self.profiler.resolve_queries(&mut encoder);
        stats.cpu("cpu.record", record_start.elapsed().as_secs_f64() * 1e3);
        let submit_start = Instant::now();
        gpu.queue.submit([encoder.finish()]);
        let _ = self.profiler.end_frame();
        stats.cpu("cpu.submit", submit_start.elapsed().as_secs_f64() * 1e3);
        if let Some(results) = self
            .profiler
            .process_finished_frame(gpu.queue.get_timestamp_period())
        {
            self.gpu_times = flatten_times(&results);
        }
        self.stats = stats;
    }

    /// The HDR passes between the scene and bloom: the object velocity pass, camera blur,
    /// object blur, sun shafts. Each records nothing when off or when nothing moves / the sun
    /// is off screen.
    #[allow(clippy::too_many_arguments)]
    fn pass_blur_and_shafts(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        stats: &mut FrameStats,
        s: &RenderSettings,
        states: &[DrawState],
        frustum: &Frustum,
        v: &HdrPostView,
    ) {
        use crate::post::{motion_blur as mb, sun_shafts};
        let (w, h) = self.targets.size;
        let shutter = s.camera_blur.shutter;
        // Object blur: the visible objects whose transform or bones changed.
        let moving: Vec<usize> = if s.object_blur.enabled && shutter > 0.0 {
            (0..states.len())
                .filter(|&i| {
                    states[i].moving
                        && states[i].main()
                        && frustum.intersects_sphere(states[i].center, states[i].radius)
                })
                .collect()
        } else {
            Vec::new()
        };
        let obj_plan = (!moving.is_empty()).then(|| {
            let f_px = v.proj.y_axis.y * h as f32 * 0.5;
            let eff = mb::camera::effective_previous_view(v.view, v.prev_view, shutter);
            let est = moving
                .iter()
                .map(|&i| {
                    let st = &states[i];
                    let depth = -v.view.transform_point3(st.center).z;
                    let near_side = (depth - st.radius).max(v.near);
                    let cam_px = if self.drawables[i].first_person {
                        0.0
                    } else {
                        mb::camera::motion_px(v.view, eff, v.proj, h as f32, near_side)
                    };
                    mb::object::estimate_px(
                        st.motion, depth, st.radius, v.near, f_px, shutter, cam_px,
                    )
                })
                .fold(0.0, f32::max);
            mb::object::plan(&s.object_blur, est, h)
        });
        if obj_plan.is_some() {
            let scope = self.profiler.scope("post.object_blur.velocity", encoder);
            let mut pass = self.motion_blur.object.begin_velocity_pass(
                gpu,
                scope.recorder,
                &self.targets.depth_view,
                shutter,
                &s.object_blur,
            );
            pass.set_bind_group(0, &self.frame_bind, &[]);
            for &di in &moving {
                self.draw_drawable(&mut pass, di, stats, "post.object_blur.velocity");
            }
            stats.ran("post.object_blur.velocity");
        }
        let cam_plan =
            mb::camera::plan(&s.camera_blur, v.view, v.prev_view, v.proj, v.near, (w, h));
        let targets = mb::BlurTargets {
            hdr: &self.targets.hdr,
            hdr_view: &self.targets.hdr_view,
            depth: &self.targets.depth_view,
            id: &self.targets.id_view,
            near: v.near,
        };
        self.motion_blur.record(
            gpu,
            &self.profiler,
            encoder,
            stats,
            &s.camera_blur,
            &s.object_blur,
            cam_plan.as_ref(),
            obj_plan.as_ref(),
            &targets,
        );
        if let Some(sp) = sun_shafts::plan(
            &s.sun_shafts,
            v.proj * v.view,
            v.cam_fwd,
            v.sun_dir,
            v.sun_up,
            v.near,
        ) {
            let scope = self.profiler.scope("post.sun_shafts", encoder);
            let n = self.sun_shafts.record(
                gpu,
                scope.recorder,
                &s.sun_shafts,
                &sp,
                &self.targets.hdr_view,
                &self.targets.depth_view,
            );
            stats.ran("post.sun_shafts");
            stats.pass("post.sun_shafts").draw_calls += n;
        }
    }

    /// The ground truth of motion blur (`seafrost render --motion-reference K`): render each of
    /// `subframes` (see [`crate::post::motion_blur::reference::subframes`]) sharp, with camera
    /// and object blur off, sum their HDR images, and bloom, expose and tonemap the mean as
    /// one frame. The result is in [`Renderer::output`] and [`Renderer::hdr`].
    pub fn render_motion_reference(
        &mut self,
        gpu: &Gpu,
        scene: &Scene,
        subframes: &[FrameInput],
    ) -> Result<(), RenderError> {
        let Some(last) = subframes.last() else {
            return Err(RenderError::Settings(
                "--motion-reference needs at least one sub-frame".into(),
            ));
        };
        let dt = last.dt;
        if self
            .motion_reference
            .as_ref()
            .is_none_or(|a| a.size() != self.targets.size)
        {
            self.motion_reference = Some(
                crate::post::motion_blur::reference::Accumulator::new(gpu, self.targets.size)
                    .map_err(RenderError::Settings)?,
            );
        }
        if let Some(acc) = self.motion_reference.as_mut() {
            acc.reset();
        }
        let saved = self.settings.clone();
        self.settings.camera_blur.enabled = false;
        self.settings.object_blur.enabled = false;
        self.accumulating = true;
        let mut result = Ok(());
        for f in subframes {
            result = self.render(gpu, scene, f);
            if result.is_err() {
                break;
            }
        }
        self.accumulating = false;
        self.settings = saved;
        result?;
        let record_start = Instant::now();
        let mut stats = std::mem::take(&mut self.stats);
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("motion_reference"),
            });
        if let Some(acc) = &self.motion_reference {
            acc.resolve(gpu, &mut encoder, &self.targets.hdr_view);
            stats.counter("motion_reference.subframes", acc.count() as f64);
        }
        let s = self.settings.clone();
        let look = s
            .grade
            .effective(scene.looks.as_ref(), scene.sun.hour_at(last.time));
        self.record_post(gpu, &mut encoder, &mut stats, &s, dt, look.as_ref());
        self.frames_rendered += 1;
        self.submit(gpu, encoder, stats, record_start);
        Ok(())
    }

    /// Wait for the GPU and collect the timings of every frame still in flight.
    pub fn finish_timings(&mut self, gpu: &Gpu) {
        gpu.wait();
        while let Some(results) = self
            .profiler
            .process_finished_frame(gpu.queue.get_timestamp_period())
        {
            self.gpu_times = flatten_times(&results);
        }
    }

    fn draw_drawable(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        di: usize,
        stats: &mut FrameStats,
        name: &str,
    ) {
        let dr = &self.drawables[di];
        let mesh = &self.meshes[dr.mesh];
        pass.set_bind_group(1, &self.object_bind, &[UniformArray::offset(di)]);
        match dr.skinned {
            Some(k) => {
                pass.set_vertex_buffer(0, self.skinned[k].current.slice(..));
                pass.set_vertex_buffer(1, self.skinned[k].previous.slice(..));
            }
            None => {
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_vertex_buffer(1, mesh.vertices.slice(..));
            }
        }
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.index_count, 0, 0..1);
        stats.draw(name, mesh.index_count as u64 / 3);
    }

    fn pass_skinning(&self, encoder: &mut wgpu::CommandEncoder, stats: &mut FrameStats) {
        if self.skinned.is_empty() {
            return;
        }
        let scope = self.profiler.scope("scene.skinning", encoder);
        let mut pass = scope
            .recorder
            .begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("scene.skinning"),
                timestamp_writes: None,
            });
        pass.set_pipeline(&self.pipelines.skin);
        for sk in &self.skinned {
            let n = self.meshes[self.drawables[sk.object].mesh].vertex_count;
            for bg in [&sk.bind_previous, &sk.bind_current] {
                pass.set_bind_group(0, bg, &[]);
                pass.dispatch_workgroups(n.div_ceil(64), 1, 1);
                stats.ran("scene.skinning");
                stats.pass("scene.skinning").draw_calls += 1;
            }
        }
    }

    fn pass_sky_lut(&self, encoder: &mut wgpu::CommandEncoder, stats: &mut FrameStats) {
        let scope = self.profiler.scope("sky.lut", encoder);
        // The LUT pipeline reads the frame uniform only.
        let mut pass = scope
            .recorder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("sky.lut"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.sky_lut_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
        pass.set_pipeline(&self.pipelines.sky_lut);
        pass.set_bind_group(0, &self.lut_frame_bind, &[]);
        pass.draw(0..3, 0..1);
        stats.draw("sky.lut", 1);
    }

    fn depth_only_pass<'e>(
        encoder: &'e mut wgpu::CommandEncoder,
        label: &str,
        view: &wgpu::TextureView,
    ) -> wgpu::RenderPass<'e> {
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }

    fn shadow_draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        di: usize,
        stats: &mut FrameStats,
        name: &str,
    ) {
        let dr = &self.drawables[di];
        let mesh = &self.meshes[dr.mesh];
        pass.set_bind_group(1, &self.object_bind, &[UniformArray::offset(di)]);
        let vb = match dr.skinned {
            Some(k) => &self.skinned[k].current,
            None => &mesh.vertices,
        };
        pass.set_vertex_buffer(0, vb.slice(..));
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.index_count, 0, 0..1);
        stats.draw(name, mesh.index_count as u64 / 3);
    }

    fn pass_sun_shadows(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        stats: &mut FrameStats,
        states: &[DrawState],
        cascades: &[camera::Cascade],
    ) {
        let scope = self.profiler.scope("shadow.sun", encoder);
        for (ci, c) in cascades.iter().enumerate() {
            let mut pass =
                Self::depth_only_pass(scope.recorder, "shadow.sun", &self.sun_layers[ci]);
            pass.set_pipeline(&self.pipelines.shadow);
            pass.set_bind_group(0, &self.shadow_view_bind, &[UniformArray::offset(ci)]);
            for (di, st) in states.iter().enumerate() {
                let dr = &self.drawables[di];
                if !dr.cast_shadows || dr.first_person {
                    continue;
                }
                // Cull against the cascade's light-space box (extended toward the sun).
                let p = c.light_view.transform_point3(st.center);
                let box_c = (c.view_proj * st.center.extend(1.0)).truncate();
                let r_ndc = st.radius / c.half;
                if box_c.x.abs() > 1.0 + r_ndc || box_c.y.abs() > 1.0 + r_ndc {
                    continue;
                }
                let depth = -p.z;
                if depth + st.radius < c.depth_range.0 || depth - st.radius > c.depth_range.1 {
                    continue;
                }
                self.shadow_draw(&mut pass, di, stats, "shadow.sun");
            }
            stats.ran("shadow.sun");
        }
    }

    fn pass_point_shadows(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        stats: &mut FrameStats,
        states: &[DrawState],
        slots: &[(usize, [Mat4; 6])],
        lights: &[(Vec3, f32)],
    ) {
        if slots.is_empty() {
            return;
        }
        let scope = self.profiler.scope("shadow.points", encoder);
        for (slot, (li, faces)) in slots.iter().enumerate() {
            let (lpos, lrad) = lights[*li];
            for (f, m) in faces.iter().enumerate() {
                let layer = slot * 6 + f;
                let fr = Frustum::from_matrix(*m);
                let mut pass = Self::depth_only_pass(
                    scope.recorder,
                    "shadow.points",
                    &self.point_layers[layer],
                );
                pass.set_pipeline(&self.pipelines.shadow);
                pass.set_bind_group(
                    0,
                    &self.shadow_view_bind,
                    &[UniformArray::offset(4 + layer)],
                );
                for (di, st) in states.iter().enumerate() {
                    let dr = &self.drawables[di];
                    if !dr.cast_shadows || dr.first_person {
                        continue;
                    }
                    if st.center.distance(lpos) > st.radius + lrad
                        || !fr.intersects_sphere(st.center, st.radius)
                    {
                        continue;
                    }
                    self.shadow_draw(&mut pass, di, stats, "shadow.points");
                }
                stats.ran("shadow.points");
            }
        }
    }

    fn pass_prepass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        stats: &mut FrameStats,
        states: &[DrawState],
        frustum: &Frustum,
    ) {
        let tg = &self.targets;
        let scope = self.profiler.scope("scene.prepass", encoder);
        let clear = |v| {
            Some(wgpu::RenderPassColorAttachment {
                view: v,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        let mut pass = scope
            .recorder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene.prepass"),
                color_attachments: &[
                    clear(&tg.normal_view),
                    clear(&tg.id_view),
                    clear(&tg.velocity_view),
                ],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &tg.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(0.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
        pass.set_bind_group(0, &self.frame_bind, &[]);
        for (di, st) in states.iter().enumerate() {
            if !st.main() || !frustum.intersects_sphere(st.center, st.radius) {
                continue;
            }
            let dr = &self.drawables[di];
            let m = &self.materials[dr.material];
            pass.set_pipeline(&self.pipelines.prepass[m.double_sided as usize]);
            pass.set_bind_group(2, &m.bind_group, &[]);
            self.draw_drawable(&mut pass, di, stats, "scene.prepass");
        }
        stats.ran("scene.prepass");
    }

    fn pass_opaque(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        stats: &mut FrameStats,
        states: &[DrawState],
        frustum: &Frustum,
        lights: &[(Vec3, f32)],
        nbatches: usize,
    ) {
        let tg = &self.targets;
        let scope = self.profiler.scope("scene.opaque", encoder);
        let mut pass = scope
            .recorder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene.opaque"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &tg.hdr_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &tg.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
        pass.set_bind_group(0, &self.frame_bind, &[]);
        let visible: Vec<usize> = (0..states.len())
            .filter(|&i| {
                states[i].main() && frustum.intersects_sphere(states[i].center, states[i].radius)
            })
            .collect();
        for b in 0..nbatches {
            pass.set_bind_group(3, &self.batch_bind, &[UniformArray::offset(b)]);
            let batch_lights = &lights[(b * LIGHTS_PER_PASS).min(lights.len())
                ..((b + 1) * LIGHTS_PER_PASS).min(lights.len())];
            for &di in &visible {
                let st = &states[di];
                // Additive passes draw only what their lights can reach.
                if b > 0
                    && !batch_lights
                        .iter()
                        .any(|(p, r)| p.distance(st.center) < r + st.radius)
                {
                    continue;
                }
                let dr = &self.drawables[di];
                let m = &self.materials[dr.material];
                let pl = &self.pipelines;
                let pipes = match (b == 0, st.frozen) {
                    (true, false) => &pl.base,
                    (false, false) => &pl.add,
                    (true, true) => &pl.base_frost,
                    (false, true) => &pl.add_frost,
                };
                pass.set_pipeline(&pipes[m.double_sided as usize]);
                pass.set_bind_group(2, &m.bind_group, &[]);
                self.draw_drawable(&mut pass, di, stats, "scene.opaque");
            }
        }
        stats.ran("scene.opaque");
    }

    /// `water.reflection`: the scene from the mirrored camera into the reflection target, with
    /// the seed's draw-call cuts (see `water::reflection`), then the sky and the vertical blur.
    #[allow(clippy::too_many_arguments)]
    fn pass_reflection(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        stats: &mut FrameStats,
        states: &[DrawState],
        frustum: &Frustum,
        refl_cam: Vec3,
        level: f32,
        fov_y_deg: f32,
        view_proj: Mat4,
    ) {
        let (Some(refl), Some(water), Some(frame_bind), Some(sky_bind)) = (
            &self.reflection,
            &self.water,
            &self.refl_frame_bind,
            &self.refl_sky_bind,
        ) else {
            return;
        };
        let ws = &water.settings;
        let scope = self.profiler.scope("water.reflection", encoder);
        {
            let mut pass = scope
                .recorder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("water.reflection"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: refl.color_view(),
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                        view: refl.depth_view(),
                        depth_ops: Some(wgpu::Operations {
                            load: wgpu::LoadOp::Clear(0.0),
                            store: wgpu::StoreOp::Discard,
                        }),
                        stencil_ops: None,
                    }),
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
            pass.set_bind_group(0, frame_bind, &[]);
            pass.set_bind_group(3, &self.batch_bind, &[UniformArray::offset(0)]);
            // Projected radius as a fraction of the screen height: (r / d) / (2 tan(fov / 2)).
            let k = 0.5 / (fov_y_deg.to_radians() * 0.5).tan();
            let bottom = level - ws.reflection_clip_offset;
            let mut skipped = 0;
            for (di, st) in states.iter().enumerate() {
                let dr = &self.drawables[di];
                // Only the part above the clip plane is drawn: size it by that cap's height.
                let above = (st.radius.min(st.center.y + st.radius - bottom)).max(0.0);
                let tiny =
                    above / st.center.distance(refl_cam).max(1e-3) * k < ws.reflection_min_size;
                // Its mirror image must land where water was visible (a frame or two ago; the
                // rectangle grows by the bump distortion and a tile for the camera's motion).
                let unseen = || {
                    let Some(mask) = refl.mask() else {
                        return false;
                    };
                    let Some((lo, hi)) = crate::water::reflection::mirrored_sphere_rect(
                        view_proj, st.center, st.radius, level,
                    ) else {
                        return false;
                    };
                    let pad = glam::Vec2::splat(ws.reflection_distortion)
                        + glam::Vec2::new(1.0 / mask.tiles.0 as f32, 1.0 / mask.tiles.1 as f32);
                    !mask.any_in(lo - pad, hi + pad)
                };
                if dr.first_person
                    || dr.batched
                    || st.in_reflection == InReflection::Hidden
                    || st.center.y + st.radius < bottom
                    || tiny
                    || !frustum.intersects_sphere(st.center, st.radius)
                    || unseen()
                {
                    skipped += 1;
                    continue;
                }
                let m = &self.materials[dr.material];
                pass.set_pipeline(&self.pipelines.reflect[m.double_sided as usize]);
                pass.set_bind_group(2, &m.bind_group, &[]);
                self.draw_drawable(&mut pass, di, stats, "water.reflection");
            }
            stats.counter("reflection_skipped_objects", skipped as f64);
            pass.set_pipeline(&self.pipelines.sky);
            pass.set_bind_group(0, sky_bind, &[]);
            pass.draw(0..3, 0..1);
            stats.draw("water.reflection", 1);
        }
        refl.record_blur(gpu, scope.recorder, ws.reflection_blur);
        stats.draw("water.reflection", 1);
        stats.ran("water.reflection");
    }

    fn pass_water(&self, encoder: &mut wgpu::CommandEncoder, stats: &mut FrameStats) {
        let Some(water) = &self.water else { return };
        {
            let scope = self.profiler.scope("water.refraction_copy", encoder);
            water.record_depth_copy(scope.recorder);
        }
        {
            let scope = self.profiler.scope("water.caustics", encoder);
            if water.record_caustics(scope.recorder, &self.frame_bind, &self.targets.hdr_view) {
                stats.draw("water.caustics", 1);
            }
        }
        {
            let scope = self.profiler.scope("water.refraction_copy", encoder);
            water.record_refraction_copy(scope.recorder, &self.targets.hdr);
            stats.ran("water.refraction_copy");
        }
        let tg = &self.targets;
        let scope = self.profiler.scope("water.surface", encoder);
        let query = self.reflection.as_ref().and_then(|r| r.query_set());
        let mut pass = scope
            .recorder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("water.surface"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &tg.hdr_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &tg.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: query,
                multiview_mask: None,
            });
        // The water's visible pixels, for the reflection's update tricks.
        if query.is_some() {
            pass.begin_occlusion_query(0);
        }
        let tris = water.draw_surface(&mut pass, &self.frame_bind);
        if query.is_some() {
            pass.end_occlusion_query();
        }
        drop(pass);
        if let Some(r) = &self.reflection {
            r.resolve_occlusion(scope.recorder);
        }
        stats.draw("water.surface", tris);
    }

    fn pass_sky(&self, encoder: &mut wgpu::CommandEncoder, stats: &mut FrameStats) {
        let tg = &self.targets;
        let scope = self.profiler.scope("sky", encoder);
        let mut pass = scope
            .recorder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("sky"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &tg.hdr_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &tg.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Load,
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
        pass.set_pipeline(&self.pipelines.sky);
        pass.set_bind_group(0, &self.sky_bind, &[]);
        pass.draw(0..3, 0..1);
        stats.draw("sky", 1);
    }
}

/// Side of the spatial cells of the static reflection batches, metres.
const BATCH_CELL: f32 = 64.0;

/// The static reflection batches of `scene`: (merged world-space mesh, material, member
/// objects). Static: no animation, skin, floating or camera attachment on the object or its
/// ancestors, not hidden from the reflection, a positive-determinant transform (winding kept),
/// and a mesh with every vertex attribute. Objects are grouped by material and by the cell of
/// their bounds' centre, so that each batch stays small enough to cull.
fn reflection_batches(scene: &Scene) -> Vec<(MeshData, usize, Vec<usize>)> {
    fn is_static(scene: &Scene, i: usize) -> bool {
        let o = &scene.objects[i];
        matches!(o.animation, crate::scene::Animation::None)
            && o.skin.is_none()
            && o.floating.is_none()
            && !o.first_person
            && o.parent.is_none_or(|p| is_static(scene, p))
    }
    let mut groups: std::collections::BTreeMap<(usize, i32, i32), (MeshData, Vec<usize>)> =
        Default::default();
    for (i, o) in scene.objects.iter().enumerate() {
        let mesh = &scene.meshes[o.mesh];
        let n = mesh.positions.len();
        let complete = mesh.normals.len() == n
            && mesh.uvs.len() == n
            && mesh.tangents.len() == n
            && mesh.joints.is_none();
        let m = scene.object_transform(i, 0.0);
        if !is_static(scene, i)
            || o.in_reflection == InReflection::Hidden
            || !complete
            || m.determinant() <= 0.0
        {
            continue;
        }
        let b = mesh.bounds();
        let c = m.transform_point3((b.min + b.max) * 0.5);
        let key = (
            o.material,
            (c.x / BATCH_CELL).floor() as i32,
            (c.z / BATCH_CELL).floor() as i32,
        );
        let mut part = mesh.clone();
        part.transform(m);
        let e = groups.entry(key).or_insert_with(|| {
            (
                MeshData {
                    name: format!("reflection.batch.{}.{}.{}", key.0, key.1, key.2),
                    ..Default::default()
                },
                Vec::new(),
            )
        });
        e.0.append(&part);
        e.1.push(i);
    }
    // A batch of one object gains nothing.
    groups
        .into_iter()
        .filter(|(_, (_, members))| members.len() > 1)
        .map(|((mat, _, _), (mesh, members))| (mesh, mat, members))
        .collect()
}

/// World matrices of every scene object at `t`, with floating objects placed on the water
/// `frame` (parents come before children, so one pass suffices).
fn object_worlds(
    scene: &Scene,
    t: f32,
    frame: Option<&dyn seafrost_ocean::WaterSurface>,
) -> Vec<Mat4> {
    let mut out: Vec<Mat4> = Vec::with_capacity(scene.objects.len());
    for (i, o) in scene.objects.iter().enumerate() {
        let mut own = o.animation.apply(o.transform.matrix(), t);
        if let (Some(f), Some(frame)) = (&o.floating, frame) {
            let parent = o.parent.map(|p| out[p]).unwrap_or(Mat4::IDENTITY);
            let world = crate::water::float_pose(frame, parent * own, f, scene.sea.level);
            own = parent.inverse() * world;
        }
        let m = match o.parent {
            Some(p) if p < i => out[p] * own,
            _ => own,
        };
        out.push(m);
    }
    out
}

/// World position of point light `i` at `t`, following its (possibly floating) parent.
fn light_position(scene: &Scene, i: usize, t: f32, worlds: &[Mat4]) -> Vec3 {
    let l = &scene.point_lights[i];
    let m = l.animation.apply(Mat4::from_translation(l.position), t);
    let m = match l.parent {
        Some(p) if p < worlds.len() => worlds[p] * m,
        _ => m,
    };
    m.w_axis.truncate()
}

/// EV100 to the exposure multiplier of a saturation-based sensor (Lagarde & de Rousiers 2014,
/// "Moving Frostbite to PBR"): 1 / (1.2 · 2^EV100).
pub fn ev100_to_exposure(ev100: f32) -> f32 {
    1.0 / (1.2 * 2f32.powf(ev100))
}

fn flatten_times(results: &[wgpu_profiler::GpuTimerQueryResult]) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for r in results {
        if let Some(t) = &r.time {
            out.push((r.label.clone(), (t.end - t.start) * 1e3));
        }
        out.extend(flatten_times(&r.nested_queries));
    }
    out
}
