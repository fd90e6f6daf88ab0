//! # seafrost
//!
//! The real-time effects of Crytek's "Crysis Next-Gen Effects" (GDC 2008) on wgpu: a fully
//! dynamic HDR renderer, water and underwater, frozen surfaces, GPU particles, and
//! post-effects.
//!
//! Layers, bottom up (a module uses only the ones below it; see `docs/ARCHITECTURE.md`):
//! 1. [`gpu`] (device, formats, helpers), [`shaders`], [`camera`] (projection and culling math),
//!    [`schema`] (how settings declare their keys, ranges and defaults);
//! 2. [`scene`]: what is drawn;
//! 3. [`frame`]: what every pass of a frame reads (context, targets, the scene on the GPU);
//! 4. the effects: [`noise`], [`frozen`], [`sky`], [`skin`], [`shadow`], [`scene_pass`],
//!    [`water`], [`particles`], [`post`];
//! 5. [`render`]: the renderer, its prepare step and its schedule;
//! 6. [`scene_file`]: the scene file format (a scene and its render settings) and the
//!    embedded default scene.
//!
//! ## Entry points
//!
//! | to | use |
//! |---|---|
//! | get a device | [`gpu::Gpu::headless`] (adapter from `WGPU_BACKEND`), or [`gpu::Gpu::from_parts`] around your own |
//! | render a scene | [`render::Renderer`]: `new` once, `render` per frame, [`render::Renderer::output`] |
//! | load a scene | [`scene_file::load_scene`] / [`scene_file::parse_scene`] (TOML), [`testbed`] (small built-in scenes) |
//! | post-process your own textures | [`post::sun_shafts::SunShafts`], [`post::tonemap::TonemapPass`], [`post::grade::GradePass`], [`post::bloom::Bloom`], [`post::fxaa::FxaaPass`], … (formats: [`gpu::formats::TextureError`], `docs/ARCHITECTURE.md`) |
//! | grade on the CPU, or a `.cube` LUT | [`post::grade::Look`], [`post::grade::Cube`], [`post::grade::cpu`] |
//! | add a pass to the renderer's frame | [`frame::CustomPass`], [`render::Renderer::insert_pass`] |
//! | read results back | [`gpu::readback`] |
//!
//! The GPU examples below return early on a machine without an adapter (so that the
//! documentation's tests pass there); the test suites never skip.
//!
//! **A frame of a built-in scene**, read back as RGBA8:
//!
//! ```
//! use seafrost::gpu::{Gpu, readback};
//! use seafrost::render::{FrameInput, RenderSettings, Renderer};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! # if Gpu::headless().is_err() { return Ok(()); }
//! let gpu = Gpu::headless()?;
//! let scene = seafrost::testbed::courtyard(4);
//! let mut renderer = Renderer::new(&gpu, &scene, (64, 36), RenderSettings::default())?;
//! let input = FrameInput::from_scene(&scene, 2.0, 0, 30.0, false);
//! renderer.render(&gpu, &scene, &input)?;
//! gpu.check_errors()?;
//! let rgba = readback::read_rgba8(&gpu, renderer.output())?;
//! assert_eq!(rgba.len(), 64 * 36 * 4);
//! # Ok(()) }
//! ```
//!
//! **Your own device**: seafrost checks it ([`gpu::requirements`]) and leaves its callbacks to
//! you; forward a loss from your device-lost callback.
//!
//! ```
//! use seafrost::gpu::Gpu;
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! # if Gpu::headless().is_err() { return Ok(()); }
//! let desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
//! let instance = wgpu::Instance::new(desc);
//! let adapter = pollster::block_on(wgpu::util::initialize_adapter_from_env_or_default(
//!     &instance, None,
//! ))?;
//! let (device, queue) =
//!     pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor::default()))?;
//! device.on_uncaptured_error(std::sync::Arc::new(|e| eprintln!("my program: {e}")));
//! let gpu = Gpu::from_parts(instance, adapter, device.clone(), queue)?;
//! let tell_seafrost = gpu.loss_handler();
//! device.set_device_lost_callback(move |reason, message| tell_seafrost(reason, message));
//! assert!(gpu.is_callers_device());
//! # Ok(()) }
//! ```
//!
//! **Passes on your own textures**: tonemap an HDR texture, then grade it. A format a pass
//! cannot take is an error, not a panic.
//!
//! ```
//! use seafrost::gpu::Gpu;
//! use seafrost::post::grade::{GradePass, Look};
//! use seafrost::post::tonemap::{Exposure, TonemapPass, Tonemapper};
//! use wgpu::{TextureFormat as F, TextureUsages as U};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! # if Gpu::headless().is_err() { return Ok(()); }
//! let gpu = Gpu::headless()?;
//! let view = |format: F| {
//!     let size = wgpu::Extent3d { width: 64, height: 64, depth_or_array_layers: 1 };
//!     gpu.device
//!         .create_texture(&wgpu::TextureDescriptor {
//!             label: None,
//!             size,
//!             mip_level_count: 1,
//!             sample_count: 1,
//!             dimension: wgpu::TextureDimension::D2,
//!             format,
//!             usage: U::TEXTURE_BINDING | U::RENDER_ATTACHMENT,
//!             view_formats: &[],
//!         })
//!         .create_view(&Default::default())
//! };
//! let (hdr, ldr, out) = (view(F::Rgba16Float), view(F::Rgba16Float), view(F::Rgba8UnormSrgb));
//! let tonemap = TonemapPass::new(&gpu, F::Rgba16Float)?;
//! let mut grade = GradePass::new(&gpu, F::Rgba8UnormSrgb)?;
//! let mut look = Look::default();
//! look.adjust.saturation = 1.2;
//! let mut enc = gpu.device.create_command_encoder(&Default::default());
//! let exposure = Exposure::Fixed(1.0);
//! tonemap.record(&gpu, &mut enc, &hdr, None, exposure, None, Tonemapper::AcesFitted, &ldr)?;
//! grade.record(&gpu, &mut enc, &ldr, &out, (64, 64), &look, 0)?;
//! gpu.queue.submit([enc.finish()]);
//! gpu.check_errors()?;
//! assert!(TonemapPass::new(&gpu, F::Depth32Float).is_err());
//! # Ok(()) }
//! ```
//!
//! **Grading on the CPU**, no GPU needed (the same arithmetic as [`post::grade::GradePass`]):
//!
//! ```
//! use seafrost::post::grade::{Look, cpu};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let look = Look::from_toml_str("[adjust]\nsaturation = 0.0\n", std::path::Path::new("."))?;
//! let image = cpu::Image::new(1, 1, vec![[0.9, 0.2, 0.1, 1.0]]);
//! let grey = cpu::grade_image(&image, &look, 0).pixels[0];
//! assert!((grey[0] - grey[1]).abs() < 1e-6 && (grey[1] - grey[2]).abs() < 1e-6);
//! # Ok(()) }
//! ```
//!
//! **A scene file**, parsed and built (its paths would resolve inside `base_dir`):
//!
//! ```
//! let text = r#"
//! [camera]
//! keys = [{ position = [0.0, 2.0, 8.0], target = [0.0, 1.0, 0.0] }]
//!
//! [[meshes]]
//! name = "post"
//! cylinder = { radius = 0.15, height = 3.0, segments = 10 }
//!
//! [[materials]]
//! name = "paint"
//! base_color = [0.03, 0.12, 0.08]
//!
//! [[objects]]
//! name = "post"
//! mesh = "post"
//! material = "paint"
//! translation = [0.0, 1.5, 0.0]
//! "#;
//! let loaded = seafrost::scene_file::parse_scene(text, "inline.toml", std::path::Path::new("."))?;
//! assert_eq!(loaded.scene.objects.len(), 1);
//! # Ok::<(), seafrost::scene::SceneError>(())
//! ```
//!
//! **A pass of your own in the renderer's frame**: implement [`frame::CustomPass`] and insert
//! it after a node (`examples/custom_pass.rs` is a complete vignette, tested against its CPU
//! twin):
//!
//! ```
//! use seafrost::frame::{CustomPass, FrameContext, PassIo};
//!
//! /// Copies the image unchanged.
//! struct Copy;
//!
//! impl CustomPass for Copy {
//!     fn name(&self) -> &str {
//!         "my.copy"
//!     }
//!     fn record(&mut self, _: &FrameContext, enc: &mut wgpu::CommandEncoder, io: &PassIo) -> bool {
//!         let (from, to) = (io.input.texture(), io.output.texture());
//!         enc.copy_texture_to_texture(from.as_image_copy(), to.as_image_copy(), from.size());
//!         true
//!     }
//! }
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! # use seafrost::{gpu::Gpu, render::{FrameInput, RenderSettings, Renderer}};
//! # if Gpu::headless().is_err() { return Ok(()); }
//! # let gpu = Gpu::headless()?;
//! # let scene = seafrost::testbed::courtyard(4);
//! # let mut renderer = Renderer::new(&gpu, &scene, (32, 18), RenderSettings::default())?;
//! renderer.insert_pass(seafrost::frame::names::TONEMAP, Box::new(Copy))?;
//! # renderer.render(&gpu, &scene, &FrameInput::from_scene(&scene, 0.0, 0, 30.0, false))?;
//! # gpu.check_errors()?;
//! # Ok(()) }
//! ```

pub mod camera;
pub mod frame;
pub mod frozen;
pub mod gpu;
pub mod limits;
pub mod noise;
pub mod particles;
pub mod post;
pub mod render;
pub mod scene;
pub mod scene_file;
pub mod scene_pass;
pub mod schema;
pub mod settings;
pub mod shaders;
pub mod shadow;
pub mod skin;
pub mod sky;
pub mod testbed;
pub mod water;
