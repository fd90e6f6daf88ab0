//! Planar reflection of the scene in the water (seed: "Reflection", "Reflection update
//! tricks").
//!
//! * **Camera.** The scene is drawn again from the camera mirrored in the mean water plane
//!   ([`mirror_view`]), at a fraction of the screen's resolution (half by default), into an
//!   HDR target that the water shader samples at its own screen position (plus a bump
//!   offset). An **oblique near plane** ([`oblique_projection`], after Lengyel, "Oblique View
//!   Frustum Depth Projection and Clipping", JGT 2005, here for a reversed-z, infinite-far
//!   projection) clips everything below the water: no user clip planes, no `discard`.
//! * **Draw-call minimisation** (the seed cut 1500 reflection draws to 300 against 2000 for the
//!   main view): objects are culled against the reflected frustum, objects entirely under the
//!   water and first-person objects are skipped, objects smaller on screen than
//!   `reflection_min_size` are skipped, and only the first light batch is drawn (no additive
//!   light passes), with the cheap, frost-free shader.
//! * **Update tricks** ([`UpdatePolicy`]): the reflection is re-rendered only when needed: when
//!   the camera moved or turned past a threshold since the last update, or when the image is
//!   older than `reflection_max_age` — an age that stretches to 4× when little water is on
//!   screen — and never more often than 1 frame in [`MIN_INTERVAL_FRAMES`] for the age
//!   trigger alone. The water's visible screen ratio comes from a GPU occlusion query around
//!   the water surface's draw, read back a frame or two later without stalling; with no water
//!   on screen the reflection is not updated at all.
//! * **Vertical blur** of the result (a 9-tap Gaussian along y): the stretched, anisotropic look
//!   of reflections on a rough sea, and less aliasing of the half-resolution image.

use crate::gpu::Gpu;
use crate::gpu::util::{self, layout};
use glam::{Mat4, Vec3, Vec4};
use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};

pub const BLUR_WGSL: &str = include_str!("reflection_blur.wgsl");
pub const VISIBILITY_WGSL: &str = include_str!("visibility.wgsl");

/// The age trigger alone never re-renders more often than once in this many frames.
pub const MIN_INTERVAL_FRAMES: u64 = 4;

/// The view matrix of the camera mirrored in the plane y = `level`: `view · R`, where R
/// reflects world points in the plane. Handedness flips: draw with the opposite front face.
pub fn mirror_view(view: Mat4, level: f32) -> Mat4 {
    view * mirror(level)
}

/// Reflection in the plane y = `level`.
pub fn mirror(level: f32) -> Mat4 {
    Mat4::from_translation(Vec3::Y * level)
        * Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0))
        * Mat4::from_translation(Vec3::Y * -level)
}

/// `proj` (reversed z, infinite far: `perspective_infinite_reverse_rh`) with its near plane
/// replaced by `plane`, given in view space as (n, w) with n·p + w ≥ 0 on the kept side.
///
/// With reversed z the near plane is z_clip = w_clip and the far plane z_clip = 0. Row 2
/// becomes row 3 − a·C, so that w_clip − z_clip = a·(C·p): points with C·p < 0 are clipped at
/// the near plane. Depth along a ray through the camera is z_ndc = 1 − a·C·p/(−z_view), which
/// still decreases with distance when the camera is on the clipped side (C·p at the camera < 0,
/// as for a mirrored camera below the water), so reversed-z depth testing holds. The scale
/// `a` is the largest that keeps z_ndc ≥ 0 at infinity along every ray of the frustum
/// (Lengyel's choice of the far plane through the frustum's corner): `1 / max(n·d)` over the
/// corner directions d = (±tan·aspect, ±tan, −1).
pub fn oblique_projection(proj: Mat4, plane: Vec4, fov_y_deg: f32, aspect: f32) -> Mat4 {
    let n = plane.truncate();
    let len = n.length().max(1e-12);
    let c = plane / len;
    let ty = (fov_y_deg.to_radians() * 0.5).tan();
    let tx = ty * aspect;
    let mut m: f32 = 0.0;
    for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
        let d = Vec3::new(sx * tx, sy * ty, -1.0);
        m = m.max(c.truncate().dot(d));
    }
    let a = if m > 1e-6 { 1.0 / m } else { 1.0 };
    let row3 = proj.row(3);
    let row2 = row3 - c * a;
    let mut out = proj;
    out.x_axis.z = row2.x;
    out.y_axis.z = row2.y;
    out.z_axis.z = row2.z;
    out.w_axis.z = row2.w;
    out
}

/// A world-space plane (n, w), n·p + w ≥ 0 kept, in the space of `view`.
pub fn plane_to_view(view: Mat4, plane: Vec4) -> Vec4 {
    view.inverse().transpose() * plane
}

/// Why the reflection was re-rendered this frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UpdateReason {
    /// Nothing to reuse (first frame, resize, or the reflection was off).
    First,
    /// The camera moved farther than `move_threshold` since the last update.
    Moved,
    /// The camera turned more than `turn_threshold` since the last update.
    Turned,
    /// The image is older than the age limit.
    Age,
}

/// When to re-render the reflection. Pure CPU logic, unit-tested.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UpdatePolicy {
    /// Seconds after which a reflection is re-rendered with plenty of water on screen.
    pub max_age: f32,
    /// Camera translation (m) since the last update that forces an update.
    pub move_threshold: f32,
    /// Camera rotation (degrees) since the last update that forces an update.
    pub turn_threshold: f32,
}

/// The last update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LastUpdate {
    pub time: f32,
    pub frame: u64,
    pub position: Vec3,
    pub forward: Vec3,
}

impl UpdatePolicy {
    /// The age limit for a visible water screen ratio `ratio` (None: unknown): `max_age` from
    /// a quarter of the screen up, up to 4× longer with less water.
    pub fn age_limit(&self, ratio: Option<f32>) -> f32 {
        let r = ratio.unwrap_or(1.0);
        self.max_age / (r / 0.25).clamp(0.25, 1.0)
    }

    /// Whether to re-render now (and why). `ratio` is the water's latest measured screen
    /// ratio: 0 means no water pixel passed the depth test, and the reflection is kept.
    pub fn decide(
        &self,
        last: Option<&LastUpdate>,
        time: f32,
        frame: u64,
        position: Vec3,
        forward: Vec3,
        ratio: Option<f32>,
    ) -> Option<UpdateReason> {
        let Some(last) = last else {
            return Some(UpdateReason::First);
        };
        if ratio == Some(0.0) {
            return None;
        }
        if position.distance(last.position) > self.move_threshold {
            return Some(UpdateReason::Moved);
        }
        let cos = forward
            .normalize_or_zero()
            .dot(last.forward.normalize_or_zero())
            .clamp(-1.0, 1.0);
        if cos.acos().to_degrees() > self.turn_threshold {
            return Some(UpdateReason::Turned);
        }
        if frame.saturating_sub(last.frame) < MIN_INTERVAL_FRAMES {
            return None;
        }
        // Time can run backwards (a scrubbed viewer timeline): that is a change too.
        let age = time - last.time;
        if age >= self.age_limit(ratio) || age < 0.0 {
            return Some(UpdateReason::Age);
        }
        None
    }
}

/// The vertical blur's CPU reference: `src` (w × h, row-major RGBA) blurred along y by the
/// 9-tap kernel of `reflection_blur.wgsl` — taps at i·σ/2 texels, i = −4..4, weights
/// exp(−i²/8), read with bilinear filtering and clamped to the edge — at texel centres.
pub fn blur_reference(src: &[[f32; 4]], w: usize, h: usize, sigma: f32) -> Vec<[f32; 4]> {
    let at = |x: usize, y: f32| -> [f32; 4] {
        // Bilinear along y at texel-space coordinate y (centres at k + 0.5), clamped.
        let yc = (y - 0.5).clamp(0.0, (h - 1) as f32);
        let y0 = yc.floor() as usize;
        let y1 = (y0 + 1).min(h - 1);
        let f = yc - y0 as f32;
        let a = src[y0 * w + x];
        let b = src[y1 * w + x];
        [0, 1, 2, 3].map(|c| a[c] + (b[c] - a[c]) * f)
    };
    let mut out = vec![[0.0; 4]; w * h];
    let step = sigma.max(0.0) * 0.5;
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0.0f32; 4];
            let mut wsum = 0.0;
            for i in -4i32..=4 {
                let wt = (-(i * i) as f32 / 8.0).exp();
                let s = at(x, y as f32 + 0.5 + i as f32 * step);
                for c in 0..4 {
                    sum[c] += s[c] * wt;
                }
                wsum += wt;
            }
            out[y * w + x] = sum.map(|v| v / wsum);
        }
    }
    out
}

const FREE: u8 = 0;
const PENDING: u8 = 1;
const MAPPED: u8 = 2;

/// A GPU → CPU readback that never stalls: two staging buffers, each copied into on a frame
/// when it is free and mapped asynchronously after the submission; a result arrives a frame
/// or two late.
struct AsyncReadback {
    staging: [wgpu::Buffer; 2],
    state: [Arc<AtomicU8>; 2],
    /// The staging buffer this frame copies into, if one was free.
    recording: Option<usize>,
    next: usize,
    latest: Option<Vec<u8>>,
}

impl AsyncReadback {
    fn new(gpu: &Gpu, label: &str, size: u64) -> AsyncReadback {
        let staging = [0, 1].map(|_| {
            gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        });
        AsyncReadback {
            staging,
            state: [Arc::new(AtomicU8::new(FREE)), Arc::new(AtomicU8::new(FREE))],
            recording: None,
            next: 0,
            latest: None,
        }
    }

    /// Collect finished readbacks (call before recording a frame).
    fn collect(&mut self) {
        for i in 0..2 {
            if self.state[i].load(Ordering::Acquire) == MAPPED {
                if let Ok(view) = self.staging[i].get_mapped_range(..) {
                    self.latest = Some(view.to_vec());
                }
                self.staging[i].unmap();
                self.state[i].store(FREE, Ordering::Release);
            }
        }
    }

    /// Whether this frame reads back (a staging buffer is free).
    fn begin_frame(&mut self) -> bool {
        self.recording =
            (self.state[self.next].load(Ordering::Acquire) == FREE).then_some(self.next);
        self.recording.is_some()
    }

    fn copy_from(&self, encoder: &mut wgpu::CommandEncoder, src: &wgpu::Buffer) {
        if let Some(i) = self.recording {
            encoder.copy_buffer_to_buffer(src, 0, &self.staging[i], 0, self.staging[i].size());
        }
    }

    /// After the frame's submission: start mapping the buffer copied into.
    fn after_submit(&mut self) {
        if let Some(i) = self.recording.take() {
            self.state[i].store(PENDING, Ordering::Release);
            let st = self.state[i].clone();
            self.staging[i].map_async(wgpu::MapMode::Read, .., move |r| {
                st.store(if r.is_ok() { MAPPED } else { FREE }, Ordering::Release);
            });
            self.next = 1 - i;
        }
    }
}

/// The water's visible pixel count from an occlusion query around its draw.
struct Occlusion {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: AsyncReadback,
}

impl Occlusion {
    fn new(gpu: &Gpu) -> Occlusion {
        let d = &gpu.device;
        let set = d.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("water.visible"),
            ty: wgpu::QueryType::Occlusion,
            count: 1,
        });
        let resolve = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("water.visible.resolve"),
            size: 8,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        Occlusion {
            set,
            resolve,
            readback: AsyncReadback::new(gpu, "water.visible.staging", 8),
        }
    }

    fn latest(&self) -> Option<u64> {
        self.readback
            .latest
            .as_ref()
            .map(|b| u64::from_le_bytes(b[..8].try_into().unwrap_or([0; 8])))
    }

    fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        if self.readback.recording.is_some() {
            encoder.resolve_query_set(&self.set, 0..1, &self.resolve, 0);
            self.readback.copy_from(encoder, &self.resolve);
        }
    }
}

/// Tiles of the screen (in pixels) for the water visibility mask.
pub const TILE: u32 = 16;

/// Where on screen the water was visible: a tile grid of visible-water pixel counts, from the
/// depth written by the water surface (`water.visibility`, compute), read back asynchronously.
/// The reflection draws only objects whose mirror image lands on such tiles.
#[derive(Clone, Debug, PartialEq)]
pub struct WaterMask {
    pub tiles: (u32, u32),
    pub counts: Vec<u32>,
}

impl WaterMask {
    /// Whether any tile touching the screen rectangle `min`..`max` (uv, 0..1, y down) had water.
    pub fn any_in(&self, min: glam::Vec2, max: glam::Vec2) -> bool {
        let (tx, ty) = self.tiles;
        if max.x < 0.0 || max.y < 0.0 || min.x > 1.0 || min.y > 1.0 {
            return false;
        }
        let x0 = ((min.x.max(0.0) * tx as f32) as u32).min(tx - 1);
        let x1 = ((max.x.min(1.0) * tx as f32) as u32).min(tx - 1);
        let y0 = ((min.y.max(0.0) * ty as f32) as u32).min(ty - 1);
        let y1 = ((max.y.min(1.0) * ty as f32) as u32).min(ty - 1);
        (y0..=y1).any(|y| (x0..=x1).any(|x| self.counts[(y * tx + x) as usize] > 0))
    }

    pub fn total(&self) -> u64 {
        self.counts.iter().map(|&c| c as u64).sum()
    }
}

/// The screen rectangle (uv, y down) covered by the mirror image of the sphere (`center`,
/// `radius`) in the plane y = `level`, seen through `view_proj`; None when the image reaches
/// behind the camera (then it may cover anything).
pub fn mirrored_sphere_rect(
    view_proj: Mat4,
    center: Vec3,
    radius: f32,
    level: f32,
) -> Option<(glam::Vec2, glam::Vec2)> {
    let c = mirror(level).transform_point3(center);
    let mut lo = glam::Vec2::splat(f32::MAX);
    let mut hi = glam::Vec2::splat(f32::MIN);
    for i in 0..8 {
        let o = Vec3::new(
            if i & 1 == 0 { -radius } else { radius },
            if i & 2 == 0 { -radius } else { radius },
            if i & 4 == 0 { -radius } else { radius },
        );
        let p = view_proj * (c + o).extend(1.0);
        if p.w <= 1e-4 {
            return None;
        }
        let uv = glam::Vec2::new(p.x / p.w * 0.5 + 0.5, 0.5 - p.y / p.w * 0.5);
        lo = lo.min(uv);
        hi = hi.max(uv);
    }
    Some((lo, hi))
}

/// The tile grid for a screen of `size` pixels.
pub fn tile_grid(size: (u32, u32)) -> (u32, u32) {
    (size.0.div_ceil(TILE), size.1.div_ceil(TILE))
}

/// CPU twin of `visibility.wgsl`: per tile, the pixels whose depth after the water differs from
/// the depth before it (`before` as the bits of the f32 depth).
pub fn visibility_reference(after: &[f32], before: &[u32], size: (u32, u32)) -> Vec<u32> {
    let (tx, ty) = tile_grid(size);
    let mut out = vec![0u32; (tx * ty) as usize];
    for y in 0..size.1 {
        for x in 0..size.0 {
            let i = (y * size.0 + x) as usize;
            if after[i] != f32::from_bits(before[i]) {
                out[((y / TILE) * tx + x / TILE) as usize] += 1;
            }
        }
    }
    out
}

/// Keep in sync with `struct Params` in visibility.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct VisibilityUniform {
    size: [u32; 4],
}

/// The `water.visibility` compute pass (public so that tests can run it on their own data).
pub struct VisibilityPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
    uniform: wgpu::Buffer,
    /// Tile counts for the current size, and its size.
    tiles: wgpu::Buffer,
    size: (u32, u32),
    /// The bind group of the last (after, before) views, rebuilt only when they change.
    bind: Option<(wgpu::TextureView, wgpu::TextureView, wgpu::BindGroup)>,
}

impl VisibilityPass {
    pub fn new(gpu: &Gpu, size: (u32, u32)) -> VisibilityPass {
        let d = &gpu.device;
        let cs = wgpu::ShaderStages::COMPUTE;
        let layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("water.visibility"),
            entries: &[
                layout::texture(0, cs, wgpu::TextureViewDimension::D2, false),
                layout::utexture(1, cs),
                layout::storage(2, cs, false),
                layout::uniform(3, cs, false),
            ],
        });
        let module = gpu.shader("water.visibility", VISIBILITY_WGSL);
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("water.visibility"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("water.visibility"),
            layout: Some(&pl),
            module: &module,
            entry_point: Some("cs_visibility"),
            compilation_options: Default::default(),
            cache: None,
        });
        let uniform = util::uniform_buffer(
            gpu,
            "water.visibility",
            std::mem::size_of::<VisibilityUniform>(),
        );
        let tiles = Self::tiles_buffer(gpu, size);
        let mut v = VisibilityPass {
            layout,
            pipeline,
            uniform,
            tiles,
            size: (0, 0),
            bind: None,
        };
        v.resize(gpu, size);
        v
    }

    fn tiles_buffer(gpu: &Gpu, size: (u32, u32)) -> wgpu::Buffer {
        let (tx, ty) = tile_grid(size);
        gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("water.visibility.tiles"),
            size: (tx * ty) as u64 * 4,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        })
    }

    /// A new size: the tile buffer, its uniform, and (as the buffer changed) the bind group.
    fn resize(&mut self, gpu: &Gpu, size: (u32, u32)) {
        self.tiles = Self::tiles_buffer(gpu, size);
        self.size = size;
        self.bind = None;
        let (tx, ty) = tile_grid(size);
        gpu.queue.write_buffer(
            &self.uniform,
            0,
            bytemuck::bytes_of(&VisibilityUniform {
                size: [size.0, size.1, tx, ty],
            }),
        );
    }

    /// The tile counts written by the last [`VisibilityPass::record`].
    pub fn tiles(&self) -> &wgpu::Buffer {
        &self.tiles
    }

    /// Count, per tile, the pixels where `after` (a depth or R32Float texture) differs from
    /// `before` (R32Uint: the bits of the depth before the water), over `size` pixels.
    pub fn record(
        &mut self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        after: &wgpu::TextureView,
        before: &wgpu::TextureView,
        size: (u32, u32),
    ) {
        if size != self.size {
            self.resize(gpu, size);
        }
        let (tx, ty) = tile_grid(size);
        let fresh = self
            .bind
            .as_ref()
            .is_some_and(|(a, b, _)| a == after && b == before);
        if !fresh {
            let bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("water.visibility"),
                layout: &self.layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(after),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(before),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: self.tiles.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 3,
                        resource: self.uniform.as_entire_binding(),
                    },
                ],
            });
            self.bind = Some((after.clone(), before.clone(), bind));
        }
        let Some((_, _, bind)) = &self.bind else {
            return;
        };
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("water.visibility"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, bind, &[]);
        pass.dispatch_workgroups(tx, ty, 1);
    }
}

/// Keep in sync with `struct Blur` in reflection_blur.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct BlurUniform {
    params: [f32; 4], // 1/width, 1/height, sigma (texels), unused
}

/// GPU state of the planar reflection: its targets at reduced size, the reflected camera's
/// frame uniform, the vertical blur and the occlusion query. The renderer draws the scene into
/// [`Reflection::color_view`] / [`Reflection::depth_view`] with its own pipelines, then calls
/// [`Reflection::record_blur`]; the water samples [`Reflection::view`].
pub struct Reflection {
    pub frame_buf: wgpu::Buffer,
    size: (u32, u32),
    color_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    blurred_view: wgpu::TextureView,
    blur_layout: wgpu::BindGroupLayout,
    blur_pipeline: wgpu::RenderPipeline,
    blur_bind: wgpu::BindGroup,
    blur_uniform: wgpu::Buffer,
    sampler: wgpu::Sampler,
    occlusion: Occlusion,
    visibility: VisibilityPass,
    mask_readback: Option<(AsyncReadback, (u32, u32))>,
    mask: Option<WaterMask>,
    /// Whether occlusion results are sample counts (Vulkan, Metal, DX12) or only 0/1 (GL:
    /// `ANY_SAMPLES_PASSED_CONSERVATIVE`).
    counts_samples: bool,
    pub last: Option<LastUpdate>,
}

impl Reflection {
    pub fn new(
        gpu: &Gpu,
        size: (u32, u32),
        hdr: wgpu::TextureFormat,
        depth: wgpu::TextureFormat,
        frame_size: u64,
    ) -> Reflection {
        let d = &gpu.device;
        let frame_buf = util::uniform_buffer(gpu, "water.reflection.frame", frame_size as usize);
        let fs = wgpu::ShaderStages::FRAGMENT;
        let blur_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("water.reflection.blur"),
            entries: &[
                layout::texture(0, fs, wgpu::TextureViewDimension::D2, true),
                layout::sampler(1, fs, wgpu::SamplerBindingType::Filtering),
                layout::uniform(2, fs, false),
            ],
        });
        let module = gpu.shader("water.reflection.blur", BLUR_WGSL);
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("water.reflection.blur"),
            bind_group_layouts: &[Some(&blur_layout)],
            immediate_size: 0,
        });
        let blur_pipeline = util::fullscreen_pipeline(
            gpu,
            "water.reflection.blur",
            &pl,
            &module,
            "fs_blur_v",
            hdr,
            None,
        );
        let blur_uniform = util::uniform_buffer(
            gpu,
            "water.reflection.blur",
            std::mem::size_of::<BlurUniform>(),
        );
        let sampler = d.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("water.reflection"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let (color_view, depth_view, blurred_view, blur_bind) =
            Self::targets(gpu, size, hdr, depth, &blur_layout, &sampler, &blur_uniform);
        Reflection {
            frame_buf,
            size,
            color_view,
            depth_view,
            blurred_view,
            blur_layout,
            blur_pipeline,
            blur_bind,
            blur_uniform,
            sampler,
            occlusion: Occlusion::new(gpu),
            visibility: VisibilityPass::new(gpu, (1, 1)),
            mask_readback: None,
            mask: None,
            counts_samples: gpu.info.backend != wgpu::Backend::Gl,
            last: None,
        }
    }

    #[allow(clippy::type_complexity)]
    fn targets(
        gpu: &Gpu,
        size: (u32, u32),
        hdr: wgpu::TextureFormat,
        depth: wgpu::TextureFormat,
        blur_layout: &wgpu::BindGroupLayout,
        sampler: &wgpu::Sampler,
        blur_uniform: &wgpu::Buffer,
    ) -> (
        wgpu::TextureView,
        wgpu::TextureView,
        wgpu::TextureView,
        wgpu::BindGroup,
    ) {
        let v = |t: wgpu::Texture| t.create_view(&wgpu::TextureViewDescriptor::default());
        // COPY_DST / COPY_SRC: tests fill the target and read the blur back.
        let color = v(util::render_target(
            gpu,
            "water.reflection",
            size,
            hdr,
            wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::COPY_DST,
        ));
        let depth = v(util::render_target(
            gpu,
            "water.reflection.depth",
            size,
            depth,
            wgpu::TextureUsages::empty(),
        ));
        let blurred = v(util::render_target(
            gpu,
            "water.reflection.blurred",
            size,
            hdr,
            wgpu::TextureUsages::COPY_SRC,
        ));
        let bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("water.reflection.blur"),
            layout: blur_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&color),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: blur_uniform.as_entire_binding(),
                },
            ],
        });
        (color, depth, blurred, bind)
    }

    /// The reflection's size for a screen of `screen` pixels at `scale`.
    pub fn size_for(screen: (u32, u32), scale: f32) -> (u32, u32) {
        (
            ((screen.0 as f32 * scale).round() as u32).max(1),
            ((screen.1 as f32 * scale).round() as u32).max(1),
        )
    }

    /// Reallocate for a new size (the image must then be re-rendered).
    pub fn ensure_size(
        &mut self,
        gpu: &Gpu,
        size: (u32, u32),
        hdr: wgpu::TextureFormat,
        depth: wgpu::TextureFormat,
    ) {
        if size == self.size {
            return;
        }
        let (c, d, b, bind) = Self::targets(
            gpu,
            size,
            hdr,
            depth,
            &self.blur_layout,
            &self.sampler,
            &self.blur_uniform,
        );
        self.color_view = c;
        self.depth_view = d;
        self.blurred_view = b;
        self.blur_bind = bind;
        self.size = size;
        self.last = None;
    }

    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// What the scene is drawn into.
    pub fn color_view(&self) -> &wgpu::TextureView {
        &self.color_view
    }

    pub fn depth_view(&self) -> &wgpu::TextureView {
        &self.depth_view
    }

    /// What the water samples: the blurred reflection.
    pub fn view(&self) -> &wgpu::TextureView {
        &self.blurred_view
    }

    /// The unblurred target (tests write a pattern into it).
    #[doc(hidden)]
    pub fn color_texture(&self) -> &wgpu::Texture {
        self.color_view.texture()
    }

    /// The blurred result (tests read it back).
    #[doc(hidden)]
    pub fn blurred_texture(&self) -> &wgpu::Texture {
        self.blurred_view.texture()
    }

    /// Collect finished readbacks; then the water's latest visible screen ratio in [0, 1] for
    /// a screen of `pixels` (None before the first result), from the occlusion query. Where
    /// queries only say "any sample passed" (GL), a non-zero result takes its count from the
    /// visibility tile mask.
    pub fn water_ratio(&mut self, pixels: u64) -> Option<f32> {
        self.occlusion.readback.collect();
        if let Some((rb, tiles)) = &mut self.mask_readback {
            rb.collect();
            if let Some(bytes) = rb.latest.take() {
                self.mask = Some(WaterMask {
                    tiles: *tiles,
                    counts: bytemuck::cast_slice(&bytes).to_vec(),
                });
            }
        }
        let ratio = |n: u64| (n as f64 / pixels.max(1) as f64).min(1.0) as f32;
        match (self.occlusion.latest(), &self.mask) {
            (Some(n), _) if self.counts_samples => Some(ratio(n)),
            // GL: the query only says whether any sample passed; the tile mask counts them.
            (Some(0), _) => Some(0.0),
            (Some(_), Some(mask)) => Some(ratio(mask.total())),
            (Some(_), None) => Some(1.0),
            (None, _) => None,
        }
    }

    /// The latest water visibility mask (a frame or two old), if any.
    pub fn mask(&self) -> Option<&WaterMask> {
        self.mask.as_ref()
    }

    /// Before recording a frame: whether it measures the water's visible pixels (a staging
    /// buffer is free).
    pub fn begin_occlusion(&mut self) -> bool {
        if let Some((rb, _)) = &mut self.mask_readback {
            rb.begin_frame();
        }
        self.occlusion.readback.begin_frame()
    }

    /// The query set to attach to the water surface's render pass this frame, if measuring
    /// (wrap the surface's draw in `begin_occlusion_query(0)`).
    pub fn query_set(&self) -> Option<&wgpu::QuerySet> {
        self.occlusion
            .readback
            .recording
            .map(|_| &self.occlusion.set)
    }

    /// After the water pass: resolve this frame's query into its staging buffer.
    pub fn resolve_occlusion(&self, encoder: &mut wgpu::CommandEncoder) {
        self.occlusion.resolve(encoder);
    }

    /// After the water pass: `water.visibility`, the tile mask of visible water, from the depth
    /// after the water (`depth`) and the copy before it (`depth_before`, R32Uint), read back.
    pub fn record_visibility(
        &mut self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        depth: &wgpu::TextureView,
        depth_before: &wgpu::TextureView,
        size: (u32, u32),
    ) {
        let tiles = tile_grid(size);
        if self.mask_readback.as_ref().is_none_or(|(_, t)| *t != tiles) {
            let mut rb = AsyncReadback::new(
                gpu,
                "water.visibility.staging",
                (tiles.0 * tiles.1) as u64 * 4,
            );
            rb.begin_frame();
            self.mask_readback = Some((rb, tiles));
            self.mask = None;
        }
        let Some((rb, _)) = &self.mask_readback else {
            return;
        };
        if rb.recording.is_none() {
            return;
        }
        self.visibility
            .record(gpu, encoder, depth, depth_before, size);
        rb.copy_from(encoder, self.visibility.tiles());
    }

    /// After submitting the frame: start the asynchronous readbacks.
    pub fn after_submit(&mut self) {
        self.occlusion.readback.after_submit();
        if let Some((rb, _)) = &mut self.mask_readback {
            rb.after_submit();
        }
    }

    /// The vertical blur (`sigma` in reflection texels; 0 copies).
    pub fn record_blur(&self, gpu: &Gpu, encoder: &mut wgpu::CommandEncoder, sigma: f32) {
        let u = BlurUniform {
            params: [
                1.0 / self.size.0 as f32,
                1.0 / self.size.1 as f32,
                sigma,
                0.0,
            ],
        };
        gpu.queue
            .write_buffer(&self.blur_uniform, 0, bytemuck::bytes_of(&u));
        util::fullscreen_pass(
            encoder,
            "water.reflection.blur",
            &self.blurred_view,
            &self.blur_pipeline,
            &self.blur_bind,
        );
    }
}

#[cfg(test)]
#[path = "reflection_tests.rs"]
mod tests;
