//! Spatial anti-aliasing: FXAA 3.11, the "quality" algorithm (Timothy Lottes, "FXAA",
//! NVIDIA whitepaper, February 2009, and the FXAA 3.11 source, `Fxaa3_11.h`, 2011), with the
//! search steps of `FXAA_QUALITY__PRESET` 29 (12 steps: 1, 1.5, 2 ×8, 4, 8 pixels).
//!
//! Per pixel: the local contrast of luma over the 4-neighbourhood; below
//! `max(edge_threshold_min, edge_threshold × the brightest luma)` the pixel is kept. Otherwise
//! the 3×3 neighbourhood decides whether the edge is horizontal or vertical and on which side
//! it lies; the pass walks along the edge in both directions until the luma pair at the edge
//! changes, and moves the pixel's bilinear tap across the edge by how near the pixel is to
//! the nearer end of the edge (a long, shallow stair gets a ramp). A sub-pixel term
//! (`subpix`) blends toward the 3×3 low-pass where a pixel stands out from all its neighbours
//! (single-pixel features, which the edge walk cannot fix).
//!
//! **Where it runs:** `post.fxaa`, after `post.tonemap` and `post.grade`, on the display
//! output: tonemapped, graded, sRGB-encoded values. That is where FXAA belongs: its thresholds
//! and luma steps are perceptual (tuned for gamma-encoded 8-bit images), and in linear HDR a
//! sun glint of luminance 50 next to a pixel of 0.1 would make every threshold meaningless.
//! Grain from a look's `[grain]` is filtered too (where it crosses the thresholds).
//!
//! [`cpu::fxaa`] is the CPU twin of `fxaa.wgsl`; a test compares the two.
//!
//! **Settings:** `[render] antialiasing = "fxaa"` (or the table `[render.antialiasing]` with
//! `mode` and the FXAA parameters). "taa" is `crate::post::taa` (its parameters in
//! `[render.taa]`); "smaa" is a planned name: the scene file's reader refuses it, saying it is
//! not built yet.
//!
//! **Formats** ([`FxaaPass`]): the input any colour format read as float that is not sRGB
//! (display-encoded values, `textureLoad`), the output any renderable float colour format that
//! is not sRGB (it writes the encoded values it read); both of the size given. Others are a
//! [`TextureError`].

pub mod cpu;

use crate::frame::{FrameContext, Recorder, Slot, names};
use crate::gpu::Gpu;
use crate::gpu::formats::{Accepts, Check, OUTPUT_FORMAT, TextureError};
use crate::gpu::util;

pub const WGSL: &str = include_str!("fxaa.wgsl");

/// The search steps of FXAA 3.11 preset 29, pixels (keep in sync with `STEPS` in fxaa.wgsl).
pub const STEPS: [f32; 12] = [1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0];

/// Which anti-aliasing the frame gets. SMAA is planned (its name is refused as not built yet
/// by the scene file and `--aa`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Antialiasing {
    /// None: the image as rendered, one sample per pixel.
    #[default]
    Off,
    /// FXAA 3.11 quality on the display image (`post.fxaa`).
    Fxaa,
    /// Temporal anti-aliasing on the HDR colour (`post.taa`, `crate::post::taa`): jittered
    /// projection, reprojected history, YCoCg variance clipping.
    Taa,
}

/// Names that are planned but not built yet.
pub const PLANNED: [&str; 1] = ["smaa"];

crate::settings_choice!(Antialiasing { Off = "off", Fxaa = "fxaa", Taa = "taa" } planned ["smaa"]);

impl Antialiasing {
    /// Every built mode's name (the scene file's and `--aa`'s spelling).
    pub const NAMES: [&'static str; 3] = ["off", "fxaa", "taa"];

    /// A mode from its name; a planned or unknown name is an error that says which names are
    /// built.
    pub fn parse(name: &str) -> Result<Antialiasing, String> {
        match name {
            "off" => Ok(Antialiasing::Off),
            "fxaa" => Ok(Antialiasing::Fxaa),
            "taa" => Ok(Antialiasing::Taa),
            n if PLANNED.contains(&n) => Err(format!(
                "\"{n}\" is not built yet; one of \"off\", \"fxaa\", \"taa\""
            )),
            n => Err(format!(
                "unknown mode \"{n}\"; one of \"off\", \"fxaa\", \"taa\""
            )),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Antialiasing::Off => "off",
            Antialiasing::Fxaa => "fxaa",
            Antialiasing::Taa => "taa",
        }
    }
}

crate::settings_struct! {
    /// Anti-aliasing (`[render] antialiasing = "fxaa"`, or `[render.antialiasing]` with the
    /// FXAA parameters). The parameters are FXAA 3.11's, with its defaults and its ranges.
    #[derive(Clone, Debug, PartialEq)]
    pub struct AntialiasingSettings in "antialiasing" shorthand "mode" {
        /// "off", "fxaa" or "taa" ("smaa" is planned, not built; TAA's own parameters are
        /// `[render.taa]`).
        pub mode: Antialiasing = Antialiasing::Off => "mode";
        /// FXAA's sub-pixel aliasing removal, [0, 1]: 0 off, 0.75 the default, 1 softest.
        pub subpix: f32 = 0.75 => "sub-pixel removal", range(0.0, 1.0);
        /// FXAA's edge threshold: the least local contrast, × the brightest luma, that is
        /// filtered, [0.063, 0.333] (0.166 the default; lower: more edges, slower).
        pub edge_threshold: f32 = 0.166 => "edge threshold (× max luma)", range(0.063, 0.333);
        /// FXAA's absolute floor of the threshold, for dark regions, [0, 0.0833] (0.0833 the
        /// default; 0.0312 the lowest FXAA suggests).
        pub edge_threshold_min: f32 = 0.0833 => "dark threshold", range(0.0, 0.0833);
        /// Geometric specular anti-aliasing in every mode, [0, 1]: the normal's variance
        /// within the pixel widens the water glitter's specular lobe (Tokuyoshi & Kaplanyan
        /// 2019, `lighting::filtered_roughness`); 1 a box pixel's variance, 0 off.
        pub specular: f32 = 1.0 => "specular anti-aliasing", range(0.0, 1.0);
        /// The same filter on the materials' lobes too. Off by default: it helps the island's
        /// normal-mapped wood and rails but widens the highlights of smooth curved objects at
        /// low resolution past the supersampled reference's (docs/QUALITY.md).
        pub specular_materials: bool = false => "specular AA on materials";
    }
}

/// The viewer's section (`seafrost view`), drawn from the schema.
impl crate::schema::Panel for AntialiasingSettings {
    const TITLE: &'static str = "Anti-aliasing";
    const ROWS: &'static [crate::schema::Row] = &[
        crate::schema::Row::Keys(&["mode"]),
        crate::schema::Row::Heading("FXAA"),
        crate::schema::Row::Keys(&["subpix", "edge_threshold", "edge_threshold_min"]),
        crate::schema::Row::Heading("At the source"),
        crate::schema::Row::Keys(&["specular", "specular_materials"]),
    ];
}

/// `[render.antialiasing]` of a scene file, see [`AntialiasingSettings`].
pub type AntialiasingDesc = crate::schema::Overrides<AntialiasingSettings>;

/// The uniform block of `fxaa.wgsl`. Keep in sync with fxaa.wgsl (`struct Fxaa`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FxaaUniform {
    /// Image size (pixels), subpix, edge threshold.
    pub params: [f32; 4],
    /// Edge threshold min, then unused.
    pub params2: [f32; 4],
}

impl FxaaUniform {
    pub fn new(size: (u32, u32), s: &AntialiasingSettings) -> FxaaUniform {
        FxaaUniform {
            params: [size.0 as f32, size.1 as f32, s.subpix, s.edge_threshold],
            params2: [s.edge_threshold_min, 0.0, 0.0, 0.0],
        }
    }
}

/// The FXAA pass: one full-screen triangle from one image into another of `format`.
pub struct FxaaPass {
    format: wgpu::TextureFormat,
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
}

impl FxaaPass {
    /// Display-encoded values read with `textureLoad`: not an sRGB format.
    const INPUT: Accepts = Accepts::Float {
        filtered: false,
        srgb: false,
    };
    /// The values it read, filtered: not an sRGB format either.
    const OUTPUT: Accepts = Accepts::Target { srgb: false };

    /// A pass that writes `format` (the renderer's: [`OUTPUT_FORMAT`]), a renderable float
    /// colour format that is not sRGB, else [`TextureError::Format`]. The input is read with
    /// `textureLoad` (any float format that is not sRGB, display-encoded values).
    pub fn new(gpu: &Gpu, format: wgpu::TextureFormat) -> Result<FxaaPass, TextureError> {
        Check::new(gpu, names::FXAA).format("output", format, Self::OUTPUT)?;
        Ok(gpu.scoped(|| Self::build(gpu, format)))
    }

    fn build(gpu: &Gpu, format: wgpu::TextureFormat) -> FxaaPass {
        let fs = wgpu::ShaderStages::FRAGMENT;
        let layout = gpu
            .device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("post.fxaa"),
                entries: &[
                    util::layout::uniform(0, fs, false),
                    util::layout::texture(1, fs, wgpu::TextureViewDimension::D2, false),
                ],
            });
        let pl = gpu
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("post.fxaa"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
        let module = gpu.shader("post.fxaa", WGSL);
        let pipeline =
            util::fullscreen_pipeline(gpu, "post.fxaa", &pl, &module, "fs_main", format, None);
        let uniform = util::uniform_buffer(gpu, "post.fxaa", std::mem::size_of::<FxaaUniform>());
        FxaaPass {
            format,
            pipeline,
            layout,
            uniform,
        }
    }

    /// A pass for the renderer's output.
    pub fn for_output(gpu: &Gpu) -> FxaaPass {
        Self::build(gpu, OUTPUT_FORMAT)
    }

    /// Record FXAA of `input` (`size` pixels) into `output` (the same size, the pass's
    /// format), else [`TextureError`]. Writes the uniform with `queue.write_buffer`: record at
    /// most once per submission.
    pub fn record_into(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        input: &wgpu::TextureView,
        output: &wgpu::TextureView,
        size: (u32, u32),
        s: &AntialiasingSettings,
    ) -> Result<(), TextureError> {
        let check = Check::new(gpu, names::FXAA);
        check.input("input", input, Self::INPUT)?;
        check.size("input", input, size)?;
        check.target("output", output, self.format)?;
        check.size("output", output, size)?;
        gpu.scoped(|| self.encode(gpu, encoder, input, output, size, s));
        Ok(())
    }

    fn encode(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        input: &wgpu::TextureView,
        output: &wgpu::TextureView,
        size: (u32, u32),
        s: &AntialiasingSettings,
    ) {
        let u = FxaaUniform::new(size, s);
        gpu.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&u));
        let group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("post.fxaa"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: self.uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(input),
                },
            ],
        });
        util::fullscreen_pass(encoder, names::FXAA, output, &self.pipeline, &group);
    }

    /// `post.fxaa` (skipped when the mode is not FXAA): the output is copied into the output
    /// pair's other texture and filtered back from there, so the output stays the texture it
    /// was ([`crate::render::Renderer::output`] before the frame: the viewer binds it once).
    /// The copy is in the pass's time.
    pub fn record(&self, ctx: &FrameContext, rec: &mut Recorder, s: &AntialiasingSettings) -> bool {
        if s.mode != Antialiasing::Fxaa {
            return false;
        }
        rec.targets.ensure_pair(ctx.gpu, Slot::Output);
        rec.scope(names::FXAA, |enc, stats, tg| {
            let (output, copy) = tg.pair_views(Slot::Output).expect("the output pair");
            let size = output.texture().size();
            enc.copy_texture_to_texture(
                output.texture().as_image_copy(),
                copy.texture().as_image_copy(),
                size,
            );
            self.encode(ctx.gpu, enc, copy, output, ctx.size, s);
            stats.draw(names::FXAA, 1);
        });
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_matches_wgsl() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("post.fxaa", WGSL).unwrap();
        let rust = rust_layout!(FxaaUniform { params, params2 });
        if let Err(e) = check_layout(&m, "Fxaa", rust) {
            panic!("{e}");
        }
    }

    #[test]
    fn names_parse_and_planned_ones_say_so() {
        assert_eq!(Antialiasing::parse("fxaa"), Ok(Antialiasing::Fxaa));
        assert_eq!(Antialiasing::parse("off"), Ok(Antialiasing::Off));
        for n in Antialiasing::NAMES {
            assert_eq!(Antialiasing::parse(n).unwrap().name(), n);
        }
        assert_eq!(Antialiasing::parse("taa"), Ok(Antialiasing::Taa));
        let e = Antialiasing::parse("smaa").unwrap_err();
        assert!(e.contains("not built yet"), "{e}");
        let e = Antialiasing::parse("msaa").unwrap_err();
        assert!(e.contains("unknown mode"), "{e}");
    }

    /// `antialiasing = "fxaa"` is the table's `mode`; the table form takes the parameters;
    /// planned names are refused as not built.
    #[test]
    fn the_scene_file_takes_a_mode_or_a_table() {
        #[derive(serde::Deserialize)]
        struct R {
            antialiasing: AntialiasingDesc,
        }
        let mut s = AntialiasingSettings::default();
        let r: R = toml::from_str("antialiasing = \"fxaa\"\n").unwrap();
        r.antialiasing.apply(&mut s);
        assert_eq!(s.mode, Antialiasing::Fxaa);
        let r: R = toml::from_str("[antialiasing]\nmode = \"off\"\nsubpix = 0.5\n").unwrap();
        r.antialiasing.apply(&mut s);
        assert_eq!((s.mode, s.subpix), (Antialiasing::Off, 0.5));
        let r: R = toml::from_str("antialiasing = \"taa\"\n").unwrap();
        r.antialiasing.apply(&mut s);
        assert_eq!(s.mode, Antialiasing::Taa);
        for bad in [
            "antialiasing = \"smaa\"\n",
            "[antialiasing]\nmode = \"smaa\"\n",
        ] {
            let e = toml::from_str::<R>(bad).err().unwrap();
            assert!(e.message().contains("is not built yet"), "{e}");
            assert!(e.span().is_some(), "{e}");
        }
        let e = toml::from_str::<R>("antialiasing = \"msaa\"\n")
            .err()
            .unwrap();
        assert!(e.message().contains("unknown variant `msaa`"), "{e}");
        let e = toml::from_str::<R>("antialiasing = 3\n").err().unwrap();
        assert!(e.message().contains("invalid type"), "{e}");
    }
}
