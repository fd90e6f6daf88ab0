//! The scene on the GPU as every pass that draws geometry sees it: the shared bind-group
//! layouts (frame, object, material, light batch, shadow view), meshes and materials, the
//! drawables (scene objects, the flat sea, the reflection's static batches), skinned vertex
//! buffers, the per-object and per-batch uniform arrays, and the helpers that draw one
//! drawable.

use super::FrameStats;
use super::gpu_scene::{self, GpuMaterial, GpuMesh, SkinnedInstance, UniformArray, VERTEX_STRIDE};
use super::uniforms::{FrameUniform, LIGHTS_PER_PASS, LightBatchUniform, ObjectUniform};
use crate::gpu::Gpu;
use crate::gpu::util::{self, layout};
use crate::scene::{InReflection, Material, MeshData, Object, Scene, ShadingModel};
use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

/// Most point lights with a cube shadow in one frame.
pub const MAX_POINT_SHADOWS: usize = 8;

/// A drawable: a scene object or the renderer's own sea plane.
pub struct Drawable {
    pub mesh: usize,
    pub material: usize,
    pub cast_shadows: bool,
    pub first_person: bool,
    /// Index into `skinned` when the mesh is skinned.
    pub skinned: Option<usize>,
    /// Scene object index (None for the sea and the reflection batches).
    pub object: Option<usize>,
    pub in_reflection: InReflection,
    /// A static object merged into a reflection batch: the reflection draws the batch.
    pub batched: bool,
}

/// The bind-group layouts that passes drawing the scene share.
pub struct FrameLayouts {
    /// Group 0 of lit passes: frame uniform, shadow maps and their sampler, point-shadow
    /// faces, sky table and sampler, and bindings 7–9 for a surface layer evaluated in the
    /// material (the frost layer: its settings and two textures).
    pub frame: wgpu::BindGroupLayout,
    pub object: wgpu::BindGroupLayout,
    pub material: wgpu::BindGroupLayout,
    pub batch: wgpu::BindGroupLayout,
    pub shadow_view: wgpu::BindGroupLayout,
}

impl FrameLayouts {
    pub fn new(d: &wgpu::Device) -> FrameLayouts {
        let vf = wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT;
        let fs = wgpu::ShaderStages::FRAGMENT;
        let d2 = wgpu::TextureViewDimension::D2;
        let d2a = wgpu::TextureViewDimension::D2Array;
        let mk = |label, entries: &[wgpu::BindGroupLayoutEntry]| {
            d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries,
            })
        };
        FrameLayouts {
            frame: mk(
                "frame",
                &[
                    layout::uniform(0, vf, false),
                    layout::depth_texture(1, fs, d2a),
                    layout::sampler(2, fs, wgpu::SamplerBindingType::Comparison),
                    layout::depth_texture(3, fs, d2a),
                    layout::uniform(4, fs, false),
                    layout::texture(5, fs, d2, true),
                    layout::sampler(6, fs, wgpu::SamplerBindingType::Filtering),
                    layout::uniform(7, fs, false),
                    layout::texture(8, fs, d2, true),
                    layout::texture(9, fs, d2, true),
                ],
            ),
            object: mk("object", &[layout::uniform(0, vf, true)]),
            material: mk(
                "material",
                &[
                    // A storage buffer, not a uniform one: see `material` in scene.wgsl.
                    layout::storage(0, fs, true),
                    layout::texture(1, fs, d2, true),
                    layout::texture(2, fs, d2, true),
                    layout::sampler(3, fs, wgpu::SamplerBindingType::Filtering),
                ],
            ),
            // A storage buffer, not a uniform one: see `batch` in scene.wgsl.
            batch: mk("light_batch", &[layout::storage_dynamic(0, fs)]),
            shadow_view: mk(
                "shadow_view",
                &[layout::uniform(0, wgpu::ShaderStages::VERTEX, true)],
            ),
        }
    }
}

/// The resources of frame group 0 besides the frame uniform, owned by the effects that make
/// them (shadow maps, sky table, surface layer).
pub struct FrameResources<'a> {
    pub sun_shadows: &'a wgpu::TextureView,
    pub point_shadows: &'a wgpu::TextureView,
    pub sky_lut: &'a wgpu::TextureView,
    pub layer_uniform: &'a wgpu::Buffer,
    pub layer_textures: [&'a wgpu::TextureView; 2],
}

/// The scene on the GPU.
pub struct SceneGpu {
    pub layouts: FrameLayouts,
    pub meshes: Vec<GpuMesh>,
    pub materials: Vec<GpuMaterial>,
    pub skinned: Vec<SkinnedInstance>,
    pub drawables: Vec<Drawable>,
    /// One [`ObjectUniform`] per drawable, at dynamic offsets.
    pub objects: UniformArray,
    /// One [`LightBatchUniform`] per batch of [`LIGHTS_PER_PASS`] point lights.
    pub batches: UniformArray,
    /// Sun cascades (0..4) and point-light faces (4..) view-projections.
    pub shadow_views: UniformArray,
    pub frame_buf: wgpu::Buffer,
    pub point_faces_buf: wgpu::Buffer,
    pub object_bind: wgpu::BindGroup,
    pub batch_bind: wgpu::BindGroup,
    pub shadow_view_bind: wgpu::BindGroup,
    /// Frame group 0 of the main view; set by [`SceneGpu::bind_frame`].
    pub frame_bind: Option<wgpu::BindGroup>,
    samplers: (wgpu::Sampler, wgpu::Sampler),
}

impl SceneGpu {
    /// Upload `scene`: meshes, materials (and the flat sea's, drawn when `flat_sea`), the
    /// reflection's static batches when `reflection_batches`, skinned output buffers with
    /// bind groups of `skin_layout`.
    pub fn new(
        gpu: &Gpu,
        scene: &Scene,
        flat_sea: bool,
        reflection_batches: bool,
        skin_layout: &wgpu::BindGroupLayout,
    ) -> SceneGpu {
        let d = &gpu.device;
        let layouts = FrameLayouts::new(d);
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
        let materials = gpu_scene::upload_materials(
            gpu,
            scene,
            std::slice::from_ref(&sea_material(scene)),
            &layouts.material,
            &mat_sampler,
        );
        let mut drawables: Vec<Drawable> = scene
            .objects
            .iter()
            .enumerate()
            .map(|(i, o): (usize, &Object)| Drawable {
                mesh: o.mesh,
                material: o.material,
                // Blended surfaces cast no shadow (docs/TRANSPARENCY.md says why).
                cast_shadows: o.cast_shadows
                    && o.in_reflection != InReflection::Only
                    && !scene.materials[o.material].blend.is_blended(),
                first_person: o.first_person,
                skinned: None,
                object: Some(i),
                in_reflection: o.in_reflection,
                batched: false,
            })
            .collect();
        let extra = |meshes: &mut Vec<GpuMesh>, mesh: &MeshData, material, refl| {
            meshes.push(gpu_scene::upload_mesh(gpu, mesh));
            Drawable {
                mesh: meshes.len() - 1,
                material,
                cast_shadows: false,
                first_person: false,
                skinned: None,
                object: None,
                in_reflection: refl,
                batched: false,
            }
        };
        if flat_sea {
            let mut sea = MeshData::plane("sea", 6000.0, 48);
            sea.transform(Mat4::from_translation(Vec3::Y * scene.sea.level));
            let dr = extra(&mut meshes, &sea, materials.len() - 1, InReflection::Drawn);
            drawables.push(dr);
        }
        // The reflection's draw-call minimisation merges static objects per material and
        // spatial cell into one mesh each (static batching).
        if reflection_batches {
            for (mesh, material, members) in static_batches(scene) {
                for &m in &members {
                    drawables[m].batched = true;
                }
                let dr = extra(&mut meshes, &mesh, material, InReflection::Only);
                drawables.push(dr);
            }
        }
        let skinned = skinned_instances(gpu, scene, &mut drawables, &meshes, skin_layout);

        let objects = UniformArray::new(gpu, "objects", drawables.len());
        // The main view's batches and the reflection's one.
        let max_batches = scene.point_lights.len().div_ceil(LIGHTS_PER_PASS).max(1) + 1;
        let batches = UniformArray::storage(gpu, "light_batches", max_batches);
        let shadow_views = UniformArray::new(gpu, "shadow_views", 4 + MAX_POINT_SHADOWS * 6);
        let frame_buf = util::uniform_buffer(gpu, "frame", std::mem::size_of::<FrameUniform>());
        let point_faces_buf = util::uniform_buffer(gpu, "point_faces", 48 * 64);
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
            &layouts.object,
            &objects.buffer,
            std::mem::size_of::<ObjectUniform>(),
            "object",
        );
        let batch_bind = dyn_bind(
            &layouts.batch,
            &batches.buffer,
            std::mem::size_of::<LightBatchUniform>(),
            "light_batch",
        );
        let shadow_view_bind = dyn_bind(
            &layouts.shadow_view,
            &shadow_views.buffer,
            64,
            "shadow_view",
        );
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
        SceneGpu {
            layouts,
            meshes,
            materials,
            skinned,
            drawables,
            objects,
            batches,
            shadow_views,
            frame_buf,
            point_faces_buf,
            object_bind,
            batch_bind,
            shadow_view_bind,
            frame_bind: None,
            samplers: (cmp_sampler, clamp_sampler),
        }
    }

    /// The sampler of sky-table lookups (repeat in longitude, clamp in latitude).
    pub fn clamp_sampler(&self) -> &wgpu::Sampler {
        &self.samplers.1
    }

    /// A frame group 0 over `frame_buf` (the main view's, or a mirrored camera's).
    pub fn frame_group(
        &self,
        gpu: &Gpu,
        frame_buf: &wgpu::Buffer,
        r: &FrameResources,
    ) -> wgpu::BindGroup {
        let tv = wgpu::BindingResource::TextureView;
        let entries = [
            frame_buf.as_entire_binding(),
            tv(r.sun_shadows),
            wgpu::BindingResource::Sampler(&self.samplers.0),
            tv(r.point_shadows),
            self.point_faces_buf.as_entire_binding(),
            tv(r.sky_lut),
            wgpu::BindingResource::Sampler(&self.samplers.1),
            r.layer_uniform.as_entire_binding(),
            tv(r.layer_textures[0]),
            tv(r.layer_textures[1]),
        ];
        let entries: Vec<wgpu::BindGroupEntry> = entries
            .into_iter()
            .enumerate()
            .map(|(i, resource)| wgpu::BindGroupEntry {
                binding: i as u32,
                resource,
            })
            .collect();
        gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &self.layouts.frame,
            entries: &entries,
        })
    }

    /// Make the main view's frame group 0.
    pub fn bind_frame(&mut self, gpu: &Gpu, r: &FrameResources) {
        self.frame_bind = Some(self.frame_group(gpu, &self.frame_buf, r));
    }

    /// The main view's frame group 0.
    pub fn frame_bind(&self) -> &wgpu::BindGroup {
        self.frame_bind
            .as_ref()
            .expect("the renderer binds the frame group before any pass")
    }

    /// Draw drawable `di` with its current and previous vertices (slots 0 and 1) and its
    /// object uniform (group 1); the caller has set the pipeline and the other groups.
    pub fn draw(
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

    /// Draw drawable `di` with positions only (slot 0, current vertices), for depth-only passes.
    pub fn draw_positions(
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
}

/// The vertex buffers of scene pipelines: slot 0 the interleaved vertex (position, normal,
/// uv, tangent), slot 1 the previous frame's position (motion vectors).
pub fn vertex_layouts() -> [wgpu::VertexBufferLayout<'static>; 2] {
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

/// The material of the flat sea drawn when the water is off.
fn sea_material(scene: &Scene) -> Material {
    Material {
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
    }
}

/// One pair of skinned output buffers (this frame and the previous one) per skinned object,
/// with the skinning pass's bind groups.
fn skinned_instances(
    gpu: &Gpu,
    scene: &Scene,
    drawables: &mut [Drawable],
    meshes: &[GpuMesh],
    skin_layout: &wgpu::BindGroupLayout,
) -> Vec<SkinnedInstance> {
    let d = &gpu.device;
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
            let res = [
                mesh.vertices.as_entire_binding(),
                ids.as_entire_binding(),
                weights.as_entire_binding(),
                j.as_entire_binding(),
                o.as_entire_binding(),
                params.as_entire_binding(),
            ];
            let entries: Vec<wgpu::BindGroupEntry> = res
                .into_iter()
                .enumerate()
                .map(|(i, resource)| wgpu::BindGroupEntry {
                    binding: i as u32,
                    resource,
                })
                .collect();
            d.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("skin"),
                layout: skin_layout,
                entries: &entries,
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
    skinned
}

/// Side of the spatial cells of the static reflection batches, metres.
const BATCH_CELL: f32 = 64.0;

/// The static reflection batches of `scene`: (merged world-space mesh, material, member
/// objects). Static: no animation, skin, floating or camera attachment on the object or its
/// ancestors, not hidden from the reflection, a positive-determinant transform (winding kept),
/// and a mesh with every vertex attribute. Objects are grouped by material and by the cell of
/// their bounds' centre, so that each batch stays small enough to cull.
pub fn static_batches(scene: &Scene) -> Vec<(MeshData, usize, Vec<usize>)> {
    fn is_static(scene: &Scene, i: usize) -> bool {
        let o = &scene.objects[i];
        matches!(o.animation, crate::scene::Animation::None)
            && o.skin.is_none()
            && o.floating.is_none()
            && !o.first_person
            && o.parent.is_none_or(|p| is_static(scene, p))
    }
    // (material, cell x, cell z, part): a cell's batch that would pass
    // [`crate::limits::MAX_BATCH_VERTICES`] goes on in a new part, so that no batch outgrows
    // a vertex buffer (100 objects of a 66 k-vertex sphere would make one of 320 MiB).
    let mut groups: std::collections::BTreeMap<(usize, i32, i32, u32), (MeshData, Vec<usize>)> =
        Default::default();
    let mut parts: std::collections::HashMap<(usize, i32, i32), u32> = Default::default();
    let max = crate::limits::MAX_BATCH_VERTICES as usize;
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
            || n > max
            || scene.materials[o.material].blend.is_blended()
        {
            continue;
        }
        let b = mesh.bounds();
        let c = m.transform_point3((b.min + b.max) * 0.5);
        let cell = (
            o.material,
            (c.x / BATCH_CELL).floor() as i32,
            (c.z / BATCH_CELL).floor() as i32,
        );
        let part_no = parts.entry(cell).or_default();
        let full = groups
            .get(&(cell.0, cell.1, cell.2, *part_no))
            .is_some_and(|g| g.0.positions.len() + n > max);
        if full {
            *part_no += 1;
        }
        let key = (cell.0, cell.1, cell.2, *part_no);
        let mut part = mesh.clone();
        part.transform(m);
        let e = groups.entry(key).or_insert_with(|| {
            (
                MeshData {
                    name: format!(
                        "reflection.batch.{}.{}.{}{}",
                        key.0,
                        key.1,
                        key.2,
                        if key.3 > 0 {
                            format!(".{}", key.3)
                        } else {
                            String::new()
                        }
                    ),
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
        .map(|((mat, ..), (mesh, members))| (mesh, mat, members))
        .collect()
}
