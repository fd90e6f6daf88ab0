//! Dynamic shadows: the sun's cascades (`shadow.sun`, 3–4 stable, texel-snapped orthographic
//! boxes fitted by `camera::fit_cascade`) and the cube faces of up to
//! [`MAX_POINT_SHADOWS`] point lights (`shadow.points`), depth only, drawn from the frame
//! context's cascades and shadow slots. The seed: "Completely dynamic lighting and shadows".
//!
//! The point-shadow array has one spare layer: the GL backend guesses a cube-array view for
//! layer counts divisible by 6.

use crate::camera::Frustum;
use crate::frame::gpu_scene::{UniformArray, VERTEX_STRIDE};
use crate::frame::{FrameContext, Recorder, names};
use crate::gpu::Gpu;
use crate::gpu::formats::SHADOW_FORMAT;

crate::settings_struct! {
    /// `[render.shadows]`: sun cascades and point-light cube shadows.
    #[derive(Clone, Debug, PartialEq)]
    pub struct ShadowSettings in "shadows" {
        /// Number of sun cascades, 3..=4.
        pub cascades: u32 = 4 => "sun cascades", range(3, 4);
        /// Resolution of each cascade, 256..=4096.
        pub cascade_resolution: u32 = 1024 => "cascade resolution", range(256, 4096);
        /// Distance covered by the cascades, metres, > near.
        pub distance: f32 = 250.0 => "distance (m)", range(1.0, 10000.0), log(1e-6);
        /// Split blend between uniform (0) and logarithmic (1) cascade splits.
        pub split_lambda: f32 = 0.8 => "split λ (uniform → log)", range(0.0, 1.0);
        /// Shadow-casting point lights, 0..=8 (the first lights flagged `cast_shadows`).
        pub max_point_shadows: u32 = 4 => "point-light shadows", range(0, 8);
        /// Resolution of each cube face, 64..=2048.
        pub point_resolution: u32 = 256 => "cube face resolution", range(64, 2048);
        /// PCF kernel radius in texels, 0..=4.
        pub pcf_radius: f32 = 1.5 => "PCF radius (texels)", range(0.0, 4.0);
        /// Depth bias in texels.
        pub bias: f32 = 1.0 => "depth bias (texels)", range(0.0, 10.0);
    }
}

/// The viewer's section (`seafrost view`), drawn from the schema.
impl crate::schema::Panel for ShadowSettings {
    const TITLE: &'static str = "Shadows";
    const ROWS: &'static [crate::schema::Row] = &[
        crate::schema::Row::Radio("cascades"),
        crate::schema::Row::PowerOfTwo("cascade_resolution"),
        crate::schema::Row::Keys(&["distance", "split_lambda", "max_point_shadows"]),
        crate::schema::Row::PowerOfTwo("point_resolution"),
        crate::schema::Row::Keys(&["pcf_radius", "bias"]),
    ];
}

pub use crate::frame::draw::MAX_POINT_SHADOWS;
pub const WGSL: &str = include_str!("shadow.wgsl");

/// The WGSL of the shadow pass.
pub fn shadow_wgsl() -> &'static str {
    WGSL
}

pub struct Shadows {
    pipeline: wgpu::RenderPipeline,
    /// For `blend = "mask"` casters: the alpha test in a fragment stage (group 2: the
    /// material).
    masked: wgpu::RenderPipeline,
    sun_layers: Vec<wgpu::TextureView>,
    point_layers: Vec<wgpu::TextureView>,
    /// Array views, for frame group 0.
    pub sun_view: wgpu::TextureView,
    pub point_view: wgpu::TextureView,
    /// What each point-shadow layer holds ([`LayerKey`]); None: unknown, draw it.
    point_cache: Vec<Option<LayerKey>>,
    /// What each cascade holds.
    sun_cache: Vec<Option<LayerKey>>,
}

/// What a shadow layer was drawn from: what places it (a cube face's light position and
/// radius, as bits: the face matrices follow from them; a cascade's light matrix) and every
/// caster drawn, with its world matrix. A layer whose key is the same as the one it holds
/// would be drawn to the same depths, so it is kept instead (static lights over still
/// casters: every frame of a paused viewer, and most point-light faces of a playing one).
/// Skinned casters are never cached (their vertices come from this frame's skinning).
#[derive(Clone, Debug, PartialEq)]
struct LayerKey {
    /// What places the layer: a cube face's light (position, radius), a cascade's matrix.
    view: Vec<u32>,
    casters: Vec<(usize, [u32; 16])>,
}

impl LayerKey {
    /// Whether a layer holding `held` can be kept for `key` (both known and equal); else it is
    /// to be drawn and will hold `key`.
    fn keep(held: &mut Option<LayerKey>, key: Option<LayerKey>) -> bool {
        if key.is_some() && *held == key {
            return true;
        }
        *held = key;
        false
    }

    /// The key of a layer placed by `view` drawing `casters`; None (always draw) with a
    /// skinned caster.
    fn new(ctx: &FrameContext, casters: &[usize], view: Vec<u32>) -> Option<LayerKey> {
        let g = ctx.gpu_scene;
        casters
            .iter()
            .all(|&di| g.drawables[di].skinned.is_none())
            .then(|| LayerKey {
                view,
                casters: casters
                    .iter()
                    .map(|&di| (di, ctx.draws[di].model.to_cols_array().map(f32::to_bits)))
                    .collect(),
            })
    }
}

/// Counters of `shadow.points`: cube faces drawn this frame, and kept from an earlier one.
pub const POINT_FACES_DRAWN: &str = "shadow_point_faces_drawn";
pub const POINT_FACES_KEPT: &str = "shadow_point_faces_kept";
/// Counter of `shadow.sun`: cascades kept from an earlier frame.
pub const SUN_CASCADES_KEPT: &str = "shadow_sun_cascades_kept";

impl Shadows {
    /// Shadow maps of `cascade_resolution`² (4 layers) and `point_resolution`² (6 per light).
    pub fn new(
        gpu: &Gpu,
        cascade_resolution: u32,
        point_resolution: u32,
        shadow_view_layout: &wgpu::BindGroupLayout,
        object_layout: &wgpu::BindGroupLayout,
        material_layout: &wgpu::BindGroupLayout,
    ) -> Shadows {
        let d = &gpu.device;
        let array = |label, res: u32, layers: u32| {
            let t = d.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width: res,
                    height: res,
                    depth_or_array_layers: layers,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: SHADOW_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            });
            let layer_views: Vec<wgpu::TextureView> = (0..layers)
                .map(|l| {
                    t.create_view(&wgpu::TextureViewDescriptor {
                        dimension: Some(wgpu::TextureViewDimension::D2),
                        base_array_layer: l,
                        array_layer_count: Some(1),
                        ..Default::default()
                    })
                })
                .collect();
            let view = t.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                ..Default::default()
            });
            (layer_views, view)
        };
        let (sun_layers, sun_view) = array(names::SHADOW_SUN, cascade_resolution, 4);
        let point_count = (MAX_POINT_SHADOWS * 6 + 1) as u32;
        let (point_layers, point_view) = array(names::SHADOW_POINTS, point_resolution, point_count);

        let module = gpu.shader("shadow", shadow_wgsl());
        let layout = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadow"),
            bind_group_layouts: &[Some(shadow_view_layout), Some(object_layout)],
            immediate_size: 0,
        });
        let pos_only = [wgpu::VertexAttribute {
            format: wgpu::VertexFormat::Float32x3,
            offset: 0,
            shader_location: 0,
        }];
        let masked_layout = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadow.masked"),
            bind_group_layouts: &[
                Some(shadow_view_layout),
                Some(object_layout),
                Some(material_layout),
            ],
            immediate_size: 0,
        });
        let pos_uv = [
            pos_only[0],
            wgpu::VertexAttribute {
                format: wgpu::VertexFormat::Float32x2,
                offset: 24,
                shader_location: 2,
            },
        ];
        let masked = Self::pipeline(
            gpu,
            "shadow.masked",
            &masked_layout,
            &module,
            ("vs_shadow_masked", Some("fs_shadow_masked")),
            &pos_uv,
        );
        let pipeline = Self::pipeline(
            gpu,
            "shadow",
            &layout,
            &module,
            ("vs_shadow", None),
            &pos_only,
        );
        Shadows {
            pipeline,
            masked,
            sun_cache: vec![None; sun_layers.len()],
            sun_layers,
            point_cache: vec![None; point_layers.len()],
            point_layers,
            sun_view,
            point_view,
        }
    }

    /// A depth-only pipeline of the shadow shader (`entries`: vertex, optional fragment).
    fn pipeline(
        gpu: &Gpu,
        label: &str,
        layout: &wgpu::PipelineLayout,
        module: &wgpu::ShaderModule,
        entries: (&str, Option<&str>),
        attributes: &[wgpu::VertexAttribute],
    ) -> wgpu::RenderPipeline {
        gpu.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some(entries.0),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: VERTEX_STRIDE,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes,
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
                fragment: entries.1.map(|fs| wgpu::FragmentState {
                    module,
                    entry_point: Some(fs),
                    compilation_options: Default::default(),
                    targets: &[],
                }),
                multiview_mask: None,
                cache: None,
            })
    }

    fn depth_pass<'e>(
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

    /// Draw caster `di` into a shadow pass: positions only, or with its material's alpha
    /// test when it is cut out (`blend = "mask"`).
    fn draw_caster(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        g: &crate::frame::draw::SceneGpu,
        di: usize,
        stats: &mut crate::frame::FrameStats,
        name: &str,
    ) {
        let m = &g.materials[g.drawables[di].material];
        if m.blend == crate::scene::Blend::Mask {
            pass.set_pipeline(&self.masked);
            pass.set_bind_group(2, &m.bind_group, &[]);
            g.draw(pass, di, stats, name);
        } else {
            pass.set_pipeline(&self.pipeline);
            g.draw_positions(pass, di, stats, name);
        }
    }

    /// `shadow.sun`: each cascade, drawing the casters inside its light-space box (extended
    /// toward the sun); a cascade whose box and casters are those it holds is kept (a paused
    /// scene while a setting moves). Skipped when the sun is down.
    pub fn record_sun(&mut self, ctx: &FrameContext, rec: &mut Recorder) -> bool {
        if !ctx.sun.up {
            return false;
        }
        let g = ctx.gpu_scene;
        let mut todo: Vec<(usize, Vec<usize>)> = Vec::new();
        let mut kept = 0;
        for (ci, c) in ctx.cascades.iter().enumerate() {
            let casters: Vec<usize> = ctx
                .draws
                .iter()
                .enumerate()
                .filter(|(di, st)| {
                    let dr = &g.drawables[*di];
                    if !dr.cast_shadows || dr.first_person {
                        return false;
                    }
                    let p = c.light_view.transform_point3(st.center);
                    let box_c = (c.view_proj * st.center.extend(1.0)).truncate();
                    let r_ndc = st.radius / c.half;
                    if box_c.x.abs() > 1.0 + r_ndc || box_c.y.abs() > 1.0 + r_ndc {
                        return false;
                    }
                    let depth = -p.z;
                    !(depth + st.radius < c.depth_range.0 || depth - st.radius > c.depth_range.1)
                })
                .map(|(di, _)| di)
                .collect();
            let m = c.view_proj.to_cols_array().map(f32::to_bits);
            let key = LayerKey::new(ctx, &casters, m.to_vec());
            if LayerKey::keep(&mut self.sun_cache[ci], key) {
                kept += 1;
            } else {
                todo.push((ci, casters));
            }
        }
        let this = &*self;
        rec.scope(names::SHADOW_SUN, |enc, stats, _| {
            for (ci, casters) in &todo {
                let mut pass = Self::depth_pass(enc, names::SHADOW_SUN, &this.sun_layers[*ci]);
                pass.set_bind_group(0, &g.shadow_view_bind, &[UniformArray::offset(*ci)]);
                for &di in casters {
                    this.draw_caster(&mut pass, g, di, stats, names::SHADOW_SUN);
                }
                stats.ran(names::SHADOW_SUN);
            }
            stats.counter(SUN_CASCADES_KEPT, kept as f64);
        });
        true
    }

    /// `shadow.points`: six faces per shadow slot, drawing the casters within the light's
    /// radius and the face's frustum; a face whose light and casters are those it was last
    /// drawn with is kept ([`LayerKey`]).
    pub fn record_points(&mut self, ctx: &FrameContext, rec: &mut Recorder) -> bool {
        if ctx.shadow_slots.is_empty() {
            return false;
        }
        let g = ctx.gpu_scene;
        // each face's casters and key, then the faces to draw
        let mut todo: Vec<(usize, Vec<usize>)> = Vec::new();
        let mut kept = 0;
        for (slot, (li, faces)) in ctx.shadow_slots.iter().enumerate() {
            let light = ctx.lights[*li];
            for (f, m) in faces.iter().enumerate() {
                let layer = slot * 6 + f;
                let fr = Frustum::from_matrix(*m);
                let casters: Vec<usize> = ctx
                    .draws
                    .iter()
                    .enumerate()
                    .filter(|(di, st)| {
                        let dr = &g.drawables[*di];
                        dr.cast_shadows
                            && !dr.first_person
                            && st.center.distance(light.pos) <= st.radius + light.radius
                            && fr.intersects_sphere(st.center, st.radius)
                    })
                    .map(|(di, _)| di)
                    .collect();
                let light_bits = [light.pos.x, light.pos.y, light.pos.z, light.radius];
                let key = LayerKey::new(ctx, &casters, light_bits.map(f32::to_bits).to_vec());
                if LayerKey::keep(&mut self.point_cache[layer], key) {
                    kept += 1;
                } else {
                    todo.push((layer, casters));
                }
            }
        }
        let this = &*self;
        rec.scope(names::SHADOW_POINTS, |enc, stats, _| {
            for (layer, casters) in &todo {
                let mut pass =
                    Self::depth_pass(enc, names::SHADOW_POINTS, &this.point_layers[*layer]);
                let offset = UniformArray::offset(4 + layer);
                pass.set_bind_group(0, &g.shadow_view_bind, &[offset]);
                for &di in casters {
                    this.draw_caster(&mut pass, g, di, stats, names::SHADOW_POINTS);
                }
                stats.ran(names::SHADOW_POINTS);
            }
            stats.counter(POINT_FACES_DRAWN, todo.len() as f64);
            stats.counter(POINT_FACES_KEPT, kept as f64);
        });
        true
    }
}
