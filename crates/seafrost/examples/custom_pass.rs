//! A pass from outside the crate: a vignette inserted into the renderer's schedule after
//! `post.tonemap`, rendering the embedded island to a PNG.
//!
//! ```sh
//! cargo run --release -p seafrost --example custom_pass -- island_vignette.png [W H]
//! ```
//!
//! The pass implements [`seafrost::frame::CustomPass`]: the schedule hands it the image as
//! `post.tonemap` left it (the LDR image before the grade, or the output when no grade
//! follows) and a second texture of the same format to write; the grade then reads the
//! vignetted image. Nothing in the crate changes to add it.

use seafrost::frame::{CustomPass, FrameContext, PassIo, names};
use seafrost::gpu::Gpu;
use seafrost::gpu::util::{self, layout};

/// Darkens the image toward its corners: `c · (1 − strength · smoothstep(inner, outer, r))`
/// with `r` the distance from the centre in units of the half-diagonal.
pub struct Vignette {
    pub strength: f32,
    pub inner: f32,
    pub outer: f32,
    /// Pipelines per target format (built on first use).
    pipelines: Vec<(wgpu::TextureFormat, wgpu::RenderPipeline)>,
    layout: Option<wgpu::BindGroupLayout>,
    uniform: Option<wgpu::Buffer>,
}

const WGSL: &str = r#"
struct Params { strength: f32, inner: f32, outer: f32, _pad: f32 };
@group(0) @binding(0) var src: texture_2d<f32>;
@group(0) @binding(1) var<uniform> params: Params;

@vertex
fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    let size = vec2<f32>(textureDimensions(src));
    let c = textureLoad(src, vec2<i32>(p.xy), 0);
    let d = (p.xy - 0.5 * size) / (0.5 * size);
    let r = length(d) / sqrt(2.0);
    let k = 1.0 - params.strength * smoothstep(params.inner, params.outer, r);
    return vec4<f32>(c.rgb * k, c.a);
}
"#;

impl Vignette {
    pub fn new(strength: f32, inner: f32, outer: f32) -> Vignette {
        Vignette {
            strength,
            inner,
            outer,
            pipelines: Vec::new(),
            layout: None,
            uniform: None,
        }
    }

    /// The CPU twin: the factor at pixel centre (x + ½, y + ½) of a w × h image.
    pub fn factor(&self, x: u32, y: u32, (w, h): (u32, u32)) -> f32 {
        let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
        let dx = (px - 0.5 * w as f32) / (0.5 * w as f32);
        let dy = (py - 0.5 * h as f32) / (0.5 * h as f32);
        let r = (dx * dx + dy * dy).sqrt() / 2f32.sqrt();
        let t = ((r - self.inner) / (self.outer - self.inner)).clamp(0.0, 1.0);
        1.0 - self.strength * t * t * (3.0 - 2.0 * t)
    }

    fn pipeline(&mut self, gpu: &Gpu, format: wgpu::TextureFormat) -> usize {
        if let Some(i) = self.pipelines.iter().position(|(f, _)| *f == format) {
            return i;
        }
        let d = &gpu.device;
        let fs = wgpu::ShaderStages::FRAGMENT;
        let bgl = self.layout.get_or_insert_with(|| {
            d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("vignette"),
                entries: &[
                    layout::texture(0, fs, wgpu::TextureViewDimension::D2, false),
                    layout::uniform(1, fs, false),
                ],
            })
        });
        let module = gpu.shader("vignette", WGSL);
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("vignette"),
            bind_group_layouts: &[Some(bgl)],
            immediate_size: 0,
        });
        let pipeline = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("vignette"),
            layout: Some(&pl),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs"),
                compilation_options: Default::default(),
                targets: &[Some(format.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        self.pipelines.push((format, pipeline));
        self.pipelines.len() - 1
    }
}

impl CustomPass for Vignette {
    fn name(&self) -> &str {
        "example.vignette"
    }

    fn record(
        &mut self,
        ctx: &FrameContext,
        encoder: &mut wgpu::CommandEncoder,
        io: &PassIo,
    ) -> bool {
        if self.strength <= 0.0 {
            return false;
        }
        let gpu = ctx.gpu;
        let i = self.pipeline(gpu, io.format);
        let uniform = self
            .uniform
            .get_or_insert_with(|| util::uniform_buffer(gpu, "vignette", 16));
        let params = [self.strength, self.inner, self.outer, 0.0];
        gpu.queue
            .write_buffer(uniform, 0, bytemuck::cast_slice(&params));
        let bind = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("vignette"),
            layout: self.layout.as_ref().expect("made with the pipeline"),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(io.input),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: uniform.as_entire_binding(),
                },
            ],
        });
        util::fullscreen_pass(
            encoder,
            "example.vignette",
            io.output,
            &self.pipelines[i].1,
            &bind,
        );
        true
    }
}

#[allow(dead_code)]
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let out = args
        .get(1)
        .map(String::as_str)
        .unwrap_or("island_vignette.png");
    let w: u32 = args.get(2).and_then(|v| v.parse().ok()).unwrap_or(1280);
    let h: u32 = args.get(3).and_then(|v| v.parse().ok()).unwrap_or(720);
    if let Err(e) = run(out, (w, h)) {
        eprintln!("custom_pass: {e}");
        std::process::exit(1);
    }
}

fn run(out: &str, size: (u32, u32)) -> Result<(), Box<dyn std::error::Error>> {
    use seafrost::render::{FrameInput, Renderer};
    let gpu = Gpu::headless()?;
    let seafrost::scene_file::Loaded { scene, settings } = seafrost::scene_file::island::island();
    let mut renderer = Renderer::new(&gpu, &scene, size, settings)?;
    renderer.insert_pass(names::TONEMAP, Box::new(Vignette::new(0.6, 0.35, 1.0)))?;
    let input = FrameInput::from_scene(&scene, 0.0, 0, 30.0, false);
    renderer.render(&gpu, &scene, &input)?;
    gpu.check_errors()?;
    let rgba = seafrost::gpu::readback::read_rgba8(&gpu, renderer.output())?;
    image::save_buffer(out, &rgba, size.0, size.1, image::ExtendedColorType::Rgba8)?;
    println!("{out}");
    Ok(())
}
