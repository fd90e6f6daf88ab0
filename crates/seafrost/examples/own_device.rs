//! seafrost's passes in a program that owns its wgpu device: it makes its own instance,
//! adapter and device (with its own error and device-lost callbacks), draws a scene of its own
//! — a sky with a bright sun behind a row of posts and a beam — into its own `Rgba16Float` HDR
//! texture, then runs seafrost's sun shafts, tonemap and grade (a warm `.cube` LUT, written
//! below) on it and writes a PNG.
//!
//! ```sh
//! cargo run --release -p seafrost --example own_device -- own_device.png [W H]
//! ```
//!
//! `WGPU_BACKEND` (vulkan, gl, …) picks the backend, as it does for seafrost's own device.
//! `tests/post/own_device.rs` runs [`caller_device`] and [`draw_and_post`] on both software
//! backends and checks the image.

use glam::{Mat4, Vec3};
use seafrost::gpu::Gpu;
use seafrost::post::grade::{Cube, GradePass, Look, LookLut};
use seafrost::post::sun_shafts::{self, SunShafts, SunShaftsSettings};
use seafrost::post::tonemap::{Exposure, TonemapPass, Tonemapper};
use std::error::Error;
use std::sync::{Arc, Mutex};

/// The program's own device, and the errors its own callbacks saw.
pub struct CallerDevice {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    /// What the program's uncaptured-error callback received.
    pub errors: Arc<Mutex<Vec<String>>>,
}

/// An instance from the environment (`WGPU_BACKEND`), its adapter, and a device with every
/// limit the adapter has, with the program's own uncaptured-error callback.
pub fn caller_device() -> Result<CallerDevice, Box<dyn Error>> {
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter = pollster::block_on(wgpu::util::initialize_adapter_from_env_or_default(
        &instance, None,
    ))?;
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("own_device"),
        required_limits: adapter.limits(),
        ..Default::default()
    }))?;
    let errors: Arc<Mutex<Vec<String>>> = Arc::default();
    let sink = errors.clone();
    device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
        eprintln!("own_device: wgpu error: {e}");
        sink.lock().unwrap().push(e.to_string());
    }));
    Ok(CallerDevice {
        instance,
        adapter,
        device,
        queue,
        errors,
    })
}

/// What [`draw_and_post`] made, read back for the caller (and the test).
pub struct Frames {
    pub size: (u32, u32),
    /// The sun's centre on screen, pixels.
    pub sun_px: (f32, f32),
    /// Linear HDR colour (RGBA f32) before and after the sun shafts.
    pub hdr: Vec<[f32; 4]>,
    pub hdr_shafts: Vec<[f32; 4]>,
    /// The tonemapped image (display-encoded, 16-bit float) before the grade.
    pub tonemapped: Vec<[f32; 4]>,
    /// The graded image, RGBA8 (display-encoded): what the PNG holds.
    pub graded: Vec<u8>,
    /// The look the grade applied (its LUT parsed from [`warm_cube`]).
    pub look: Look,
}

const FOV_Y: f32 = 60.0;
const NEAR: f32 = 0.1;
const EXPOSURE: f32 = 0.45;

/// Camera and sun of the program's own scene, as its shader reads them.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Camera {
    view_proj: [[f32; 4]; 4],
    inv_view_proj: [[f32; 4]; 4],
    /// Direction to the sun (xyz) and the cosine of its angular radius.
    sun: [f32; 4],
}

const SCENE_WGSL: &str = r#"
struct Camera { view_proj: mat4x4<f32>, inv_view_proj: mat4x4<f32>, sun: vec4<f32> };
@group(0) @binding(0) var<uniform> cam: Camera;

struct SkyOut { @builtin(position) pos: vec4<f32>, @location(0) ndc: vec2<f32> };

@vertex
fn vs_sky(@builtin(vertex_index) i: u32) -> SkyOut {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    let ndc = uv * 2.0 - 1.0;
    return SkyOut(vec4<f32>(ndc, 0.0, 1.0), ndc);
}

@fragment
fn fs_sky(in: SkyOut) -> @location(0) vec4<f32> {
    // A point on the near plane; the camera is at the origin.
    let p = cam.inv_view_proj * vec4<f32>(in.ndc, 1.0, 1.0);
    let dir = normalize(p.xyz / p.w);
    let up = clamp(dir.y, 0.0, 1.0);
    var c = mix(vec3<f32>(1.0, 0.8, 0.6), vec3<f32>(0.12, 0.25, 0.6), sqrt(up));
    let s = dot(dir, cam.sun.xyz);
    c += vec3<f32>(2.0, 1.6, 1.1) * pow(max(s, 0.0), 300.0);
    if s > cam.sun.w {
        c = vec3<f32>(60.0, 56.0, 48.0);
    }
    return vec4<f32>(c, 1.0);
}

struct GeoOut { @builtin(position) pos: vec4<f32>, @location(0) colour: vec3<f32> };

@vertex
fn vs_geo(@location(0) pos: vec3<f32>, @location(1) colour: vec3<f32>) -> GeoOut {
    return GeoOut(cam.view_proj * vec4<f32>(pos, 1.0), colour);
}

@fragment
fn fs_geo(in: GeoOut) -> @location(0) vec4<f32> {
    return vec4<f32>(in.colour, 1.0);
}
"#;

/// The direction to the sun: low, ahead and a little to the right.
pub fn sun_dir() -> Vec3 {
    Vec3::new(0.08, 0.16, -1.0).normalize()
}

/// A quad facing the camera (+z), as two triangles of (position, colour).
fn quad(out: &mut Vec<[f32; 6]>, (x0, x1): (f32, f32), (y0, y1): (f32, f32), z: f32, c: [f32; 3]) {
    let v = |x: f32, y: f32| [x, y, z, c[0], c[1], c[2]];
    out.extend([
        v(x0, y0),
        v(x1, y0),
        v(x1, y1),
        v(x0, y0),
        v(x1, y1),
        v(x0, y1),
    ]);
}

/// The program's geometry: a dark ground and a row of posts under a beam, 25 m away, between
/// the camera and the sun.
fn geometry() -> Vec<[f32; 6]> {
    let mut v = Vec::new();
    let ground = [0.05, 0.06, 0.04];
    let (a, b) = ([-400.0, -1.5, -1.0], [400.0, -1.5, -600.0]);
    let g = |x: f32, z: f32| [x, a[1], z, ground[0], ground[1], ground[2]];
    v.extend([
        g(a[0], a[2]),
        g(b[0], b[2]),
        g(b[0], a[2]),
        g(a[0], a[2]),
        g(a[0], b[2]),
        g(b[0], b[2]),
    ]);
    let wood = [0.04, 0.03, 0.02];
    for k in 0..12 {
        let x = -9.5 + k as f32 * 1.9;
        quad(&mut v, (x, x + 0.4), (-1.5, 6.5), -25.0, wood);
    }
    quad(&mut v, (-11.0, 13.0), (3.6, 3.9), -24.9, wood);
    quad(&mut v, (-11.0, 13.0), (6.1, 6.5), -24.9, wood);
    v
}

/// A warm `.cube` LUT (17³): reds lifted, blues lowered, a little contrast.
pub fn warm_cube() -> String {
    let n = 17;
    let mut s = String::from("TITLE \"warm\"\nLUT_3D_SIZE 17\n");
    for b in 0..n {
        for g in 0..n {
            for r in 0..n {
                let f = |i: usize| i as f32 / (n - 1) as f32;
                let s_curve = |x: f32| x * x * (3.0 - 2.0 * x) * 0.3 + x * 0.7;
                let (r, g, b) = (f(r), f(g), f(b));
                let out = [s_curve(r.powf(0.9)), s_curve(g), s_curve(b * 0.88 + 0.02)];
                s.push_str(&format!("{:.6} {:.6} {:.6}\n", out[0], out[1], out[2]));
            }
        }
    }
    s
}

fn texture(
    gpu: &Gpu,
    label: &str,
    size: (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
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
        usage,
        view_formats: &[],
    })
}

/// Draw the program's scene into its own HDR and depth textures, then run seafrost's sun
/// shafts, tonemap and grade on them. `gpu` wraps the program's device
/// ([`Gpu::from_parts`]).
pub fn draw_and_post(gpu: &Gpu, size: (u32, u32)) -> Result<Frames, Box<dyn Error>> {
    use wgpu::TextureUsages as U;
    let device = &gpu.device;
    let (w, h) = size;
    // The program's own targets. seafrost's sun shafts read the depth as seafrost writes it:
    // reversed, with an infinite far plane (0 = the sky), which `camera::projection` gives.
    let hdr_format = wgpu::TextureFormat::Rgba16Float;
    let hdr = texture(
        gpu,
        "own.hdr",
        size,
        hdr_format,
        U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC,
    );
    let depth = texture(
        gpu,
        "own.depth",
        size,
        wgpu::TextureFormat::Depth32Float,
        U::RENDER_ATTACHMENT | U::TEXTURE_BINDING,
    );
    let ldr = texture(
        gpu,
        "own.tonemapped",
        size,
        wgpu::TextureFormat::Rgba16Float,
        U::RENDER_ATTACHMENT | U::TEXTURE_BINDING | U::COPY_SRC,
    );
    let out = texture(
        gpu,
        "own.graded",
        size,
        wgpu::TextureFormat::Rgba8Unorm,
        U::RENDER_ATTACHMENT | U::COPY_SRC,
    );
    let view = |t: &wgpu::Texture| t.create_view(&Default::default());
    let (hdr_v, depth_v, ldr_v, out_v) = (view(&hdr), view(&depth), view(&ldr), view(&out));

    let proj = seafrost::camera::projection(FOV_Y, w as f32 / h as f32, NEAR);
    let view_m = Mat4::look_at_rh(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y);
    let view_proj = proj * view_m;
    let cam = Camera {
        view_proj: view_proj.to_cols_array_2d(),
        inv_view_proj: view_proj.inverse().to_cols_array_2d(),
        sun: [
            sun_dir().x,
            sun_dir().y,
            sun_dir().z,
            1.2f32.to_radians().cos(),
        ],
    };
    let cam_buf = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("own.camera"),
        size: std::mem::size_of::<Camera>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    gpu.queue
        .write_buffer(&cam_buf, 0, bytemuck::bytes_of(&cam));
    let verts = geometry();
    let vbuf = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("own.geometry"),
        size: std::mem::size_of_val(verts.as_slice()) as u64,
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    gpu.queue
        .write_buffer(&vbuf, 0, bytemuck::cast_slice(&verts));
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("own.scene"),
        source: wgpu::ShaderSource::Wgsl(SCENE_WGSL.into()),
    });
    let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("own.camera"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    });
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("own.camera"),
        layout: &bgl,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: cam_buf.as_entire_binding(),
        }],
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("own.scene"),
        bind_group_layouts: &[Some(&bgl)],
        immediate_size: 0,
    });
    let attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
    let pipeline = |vs: &str, fs: &str, geo: bool| {
        let buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: 24,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &attrs,
        })];
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(fs),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some(vs),
                compilation_options: Default::default(),
                buffers: if geo { &buffers } else { &[] },
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: wgpu::TextureFormat::Depth32Float,
                // Reversed depth: nearer is greater. The sky leaves the depth at 0.
                depth_write_enabled: Some(geo),
                depth_compare: Some(if geo {
                    wgpu::CompareFunction::Greater
                } else {
                    wgpu::CompareFunction::Always
                }),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(fs),
                compilation_options: Default::default(),
                targets: &[Some(hdr_format.into())],
            }),
            multiview_mask: None,
            cache: None,
        })
    };
    let sky = pipeline("vs_sky", "fs_sky", false);
    let geo = pipeline("vs_geo", "fs_geo", true);

    let mut enc = device.create_command_encoder(&Default::default());
    {
        let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("own.scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &hdr_v,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth_v,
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
        pass.set_bind_group(0, &bind, &[]);
        pass.set_pipeline(&sky);
        pass.draw(0..3, 0..1);
        pass.set_pipeline(&geo);
        pass.set_vertex_buffer(0, vbuf.slice(..));
        pass.draw(0..verts.len() as u32, 0..1);
    }
    gpu.queue.submit([enc.finish()]);
    let hdr_before = seafrost::gpu::readback::read_rgba_f32(gpu, &hdr)?;

    // seafrost's passes, recorded into the program's encoder, on the program's textures.
    let settings = SunShaftsSettings {
        intensity: 1.0,
        ..SunShaftsSettings::default()
    };
    let shafts = SunShafts::new(gpu, size, settings.downsample);
    let plan = sun_shafts::plan(&settings, view_proj, Vec3::NEG_Z, sun_dir(), true, NEAR)
        .ok_or("the sun is not on screen")?;
    let tonemap = TonemapPass::new(gpu, ldr.format())?;
    let mut grade = GradePass::new(gpu, out.format())?;
    let look = Look {
        lut: Some(LookLut::from_cube(Cube::parse(&warm_cube())?)),
        ..Look::default()
    };
    look.validate().map_err(|i| i.to_string())?;
    let mut enc = device.create_command_encoder(&Default::default());
    shafts.record(gpu, &mut enc, &settings, &plan, &hdr_v, &depth_v)?;
    let fixed = Exposure::Fixed(EXPOSURE);
    tonemap.record(
        gpu,
        &mut enc,
        &hdr_v,
        None,
        fixed,
        None,
        Tonemapper::AcesFitted,
        &ldr_v,
    )?;
    if !grade.record(gpu, &mut enc, &ldr_v, &out_v, size, &look, 0)? {
        return Err("the look is the identity".into());
    }
    gpu.queue.submit([enc.finish()]);
    gpu.check_errors()?;
    let uv = plan.sun.uv;
    Ok(Frames {
        size,
        sun_px: (uv.x * w as f32, uv.y * h as f32),
        hdr: hdr_before,
        hdr_shafts: seafrost::gpu::readback::read_rgba_f32(gpu, &hdr)?,
        tonemapped: seafrost::gpu::readback::read_rgba_f32(gpu, &ldr)?,
        graded: seafrost::gpu::readback::read_rgba8(gpu, &out)?,
        look,
    })
}

/// Write RGBA8 pixels as a PNG.
pub fn write_png(
    path: &std::path::Path,
    size: (u32, u32),
    rgba: &[u8],
) -> Result<(), Box<dyn Error>> {
    image::save_buffer(path, rgba, size.0, size.1, image::ExtendedColorType::Rgba8)?;
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = args.first().map_or("own_device.png", String::as_str);
    let size = match (args.get(1), args.get(2)) {
        (Some(w), Some(h)) => (w.parse()?, h.parse()?),
        _ => (640, 360),
    };
    let own = caller_device()?;
    // The program keeps its device (wgpu handles are shared references) and gives seafrost
    // a copy of each part.
    let gpu = Gpu::from_parts(
        own.instance.clone(),
        own.adapter.clone(),
        own.device.clone(),
        own.queue.clone(),
    )?;
    // seafrost knows of a lost device only through the program's own callback.
    let tell_seafrost = gpu.loss_handler();
    own.device.set_device_lost_callback(move |reason, message| {
        eprintln!("own_device: the device is lost: {message}");
        tell_seafrost(reason, message);
    });
    let frames = draw_and_post(&gpu, size)?;
    write_png(std::path::Path::new(out), size, &frames.graded)?;
    let caller_errors = own.errors.lock().map(|e| e.len()).unwrap_or(0);
    println!(
        "{out}: {}x{} on {} ({:?}); the sun at ({:.0}, {:.0}) px; errors seen by the program's callback: {caller_errors}",
        size.0, size.1, gpu.info.name, gpu.info.backend, frames.sun_px.0, frames.sun_px.1
    );
    Ok(())
}
