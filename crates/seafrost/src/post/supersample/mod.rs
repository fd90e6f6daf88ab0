//! The filter of the supersampled ground truth (`seafrost render --supersample N`): the frame is
//! rendered at N× the width and height and each output pixel is the **box** mean of the N×N
//! pixels it covers.
//!
//! Why a box: the N×N samples of a pixel are its regular sub-samples, and their plain mean is
//! the integral of the image over the pixel's square — what an ideal one-sample-per-pixel
//! renderer would show, and what an anti-aliasing method should approach. It has no
//! negative lobes to ring at the sun's glints and no reach into the neighbours, so it adds no
//! blur the 1× image would not have; a wider filter (tent, Gaussian, Lanczos) would make the
//! reference softer or ring, and every method would be measured against that choice.
//!
//! The display image is averaged in linear display light (sRGB decoded, averaged, encoded):
//! the mean of the light the sub-pixels would emit, as a camera's sensor would see it. HDR
//! (`.exr`) is averaged as it is (linear already) by [`downsample_cpu`].
//!
//! [`DownsamplePass`] is the GPU filter; [`downsample_cpu`] its CPU reference, compared in a
//! test. **Formats:** the input any colour format read as float that is not sRGB, N times
//! the output's size; the output any renderable float colour format that is not sRGB (the
//! pass writes encoded values itself when asked to average in linear light). Others are a
//! [`TextureError`].

use crate::gpu::Gpu;
use crate::gpu::formats::{Accepts, Check, TextureError};
use crate::gpu::util;

pub const WGSL: &str = include_str!("downsample.wgsl");

/// The uniform block of `downsample.wgsl`. Keep in sync with downsample.wgsl
/// (`struct Downsample`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct DownsampleUniform {
    /// N, 1 when the values are sRGB-encoded, then unused.
    pub params: [u32; 4],
}

/// The box filter on the GPU: from an image of N·w × N·h pixels into one of w × h.
pub struct DownsamplePass {
    format: wgpu::TextureFormat,
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
}

impl DownsamplePass {
    const NAME: &'static str = "supersample.downsample";
    const INPUT: Accepts = Accepts::Float {
        filtered: false,
        srgb: false,
    };
    const OUTPUT: Accepts = Accepts::Target { srgb: false };

    /// A pass that writes `format` (a renderable float colour format, not sRGB), else
    /// [`TextureError::Format`].
    pub fn new(gpu: &Gpu, format: wgpu::TextureFormat) -> Result<DownsamplePass, TextureError> {
        Check::new(gpu, Self::NAME).format("output", format, Self::OUTPUT)?;
        Ok(gpu.scoped(|| Self::build(gpu, format)))
    }

    /// [`DownsamplePass::new`] for a format known to be accepted (the renderer's own).
    pub(crate) fn build(gpu: &Gpu, format: wgpu::TextureFormat) -> DownsamplePass {
        let fs = wgpu::ShaderStages::FRAGMENT;
        let layout = gpu
            .device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("supersample.downsample"),
                entries: &[
                    util::layout::uniform(0, fs, false),
                    util::layout::texture(1, fs, wgpu::TextureViewDimension::D2, false),
                ],
            });
        let pl = gpu
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("supersample.downsample"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
        let module = gpu.shader("supersample.downsample", WGSL);
        let pipeline = util::fullscreen_pipeline(
            gpu,
            "supersample.downsample",
            &pl,
            &module,
            "fs_main",
            format,
            None,
        );
        let uniform = util::uniform_buffer(
            gpu,
            "supersample.downsample",
            std::mem::size_of::<DownsampleUniform>(),
        );
        DownsamplePass {
            format,
            pipeline,
            layout,
            uniform,
        }
    }

    /// Record the box filter of `input` by `n` into `output` (whose size is the input's / n).
    /// `srgb`: the values are sRGB-encoded (averaged in linear light). Writes the uniform with
    /// `queue.write_buffer`: record at most once per submission. [`TextureError`] (recording
    /// nothing) for a texture it cannot use or an input that is not `n` times the output.
    pub fn record(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        input: &wgpu::TextureView,
        output: &wgpu::TextureView,
        n: u32,
        srgb: bool,
    ) -> Result<(), TextureError> {
        let check = Check::new(gpu, Self::NAME);
        check.input("input", input, Self::INPUT)?;
        check.target("output", output, self.format)?;
        let o = output.texture();
        let n1 = n.max(1);
        check.size(
            "input",
            input,
            (o.width().saturating_mul(n1), o.height().saturating_mul(n1)),
        )?;
        gpu.scoped(|| self.encode(gpu, encoder, input, output, n, srgb));
        Ok(())
    }

    /// [`DownsamplePass::record`] without the checks, for the renderer's own targets.
    pub(crate) fn encode(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        input: &wgpu::TextureView,
        output: &wgpu::TextureView,
        n: u32,
        srgb: bool,
    ) {
        let u = DownsampleUniform {
            params: [n.max(1), srgb as u32, 0, 0],
        };
        gpu.queue
            .write_buffer(&self.uniform, 0, bytemuck::bytes_of(&u));
        let group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("supersample.downsample"),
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
        util::fullscreen_pass(
            encoder,
            "supersample.downsample",
            output,
            &self.pipeline,
            &group,
        );
    }
}

/// The CPU reference of [`DownsamplePass`]: `pixels` (`w·n` × `h·n`, row-major) to `w` × `h`,
/// each the mean of its n×n block; with `srgb`, of the decoded values, encoded again (alpha is
/// averaged as it is).
pub fn downsample_cpu(
    pixels: &[[f32; 4]],
    (w, h): (u32, u32),
    n: u32,
    srgb: bool,
) -> Vec<[f32; 4]> {
    use crate::post::tonemap::{srgb_decode, srgb_encode};
    let (w, h, n) = (w as usize, h as usize, n.max(1) as usize);
    let big_w = w * n;
    assert_eq!(pixels.len(), big_w * h * n, "pixel count");
    let mut out = Vec::with_capacity(w * h);
    let k = 1.0 / (n * n) as f32;
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0.0f32; 4];
            for j in 0..n {
                for i in 0..n {
                    let p = pixels[(y * n + j) * big_w + x * n + i];
                    for c in 0..4 {
                        sum[c] += if srgb && c < 3 {
                            srgb_decode(p[c])
                        } else {
                            p[c]
                        };
                    }
                }
            }
            out.push(std::array::from_fn(|c| {
                let m = sum[c] * k;
                if srgb && c < 3 { srgb_encode(m) } else { m }
            }));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_matches_wgsl() {
        use crate::shaders::{check_layout, compose_module, rust_layout};
        let m = compose_module("supersample.downsample", WGSL).unwrap();
        let rust = rust_layout!(DownsampleUniform { params });
        if let Err(e) = check_layout(&m, "Downsample", rust) {
            panic!("{e}");
        }
    }

    /// The box mean: a 2×2 block of black and white is mid grey in linear light (0.5 linear is
    /// 0.735 encoded), and 1× is the identity.
    #[test]
    fn the_mean_is_taken_in_linear_light() {
        let px = vec![
            [0.0, 0.0, 0.0, 1.0],
            [1.0; 4],
            [1.0; 4],
            [0.0, 0.0, 0.0, 1.0],
        ];
        let out = downsample_cpu(&px, (1, 1), 2, true);
        assert!((out[0][0] - 0.735_357).abs() < 1e-4, "{:?}", out[0]);
        assert_eq!(out[0][3], 1.0);
        let lin = downsample_cpu(&px, (1, 1), 2, false);
        assert_eq!(lin[0][0], 0.5);
        let same = downsample_cpu(&px, (2, 2), 1, true);
        for (a, b) in same.iter().flatten().zip(px.iter().flatten()) {
            assert!((a - b).abs() < 1e-6, "1× is the identity: {a} against {b}");
        }
    }
}
