//! Video scopes of a display-referred image, computed on the GPU, with a CPU twin.
//!
//! A colourist judges an image by its numbers as much as by eye; these are the three scopes
//! of a grading suite, counted from the encoded (display, sRGB-encoded) values, as video
//! scopes do, not from linear light:
//!
//! * **Luma histogram** ([`ScopeCounts::luma`], 256 bins): how many pixels have each Rec. 709
//!   luma `Y' = 0.2126 R' + 0.7152 G' + 0.0722 B'`, as an 8-bit code. Crushed blacks pile up
//!   in bin 0, clipped highlights in bin 255; the spread is the image's contrast.
//! * **RGB parade** ([`ScopeCounts::parade`]): for each channel, a waveform: the image's
//!   columns left to right ([`PARADE_COLUMNS`] buckets), each bucket's pixels counted by that
//!   channel's level (0..=255). Side by side, the three show a colour cast (one channel higher
//!   in the greys), clipping per channel, and where across the frame it happens.
//! * **Vectorscope** ([`ScopeCounts::vectorscope`], [`VECTOR_SIZE`]²): the colour difference
//!   plane of Rec. 709, `Cb = (B' − Y') / 1.8556`, `Cr = (R' − Y') / 1.5748`, each in
//!   [−0.5, 0.5]; angle is hue, distance from the centre saturation. Greys sit in the middle,
//!   pure red at the top (Cr = 0.5, Cb = −0.115).
//!
//! The exact binning rules (integers on the 8-bit codes, so that the GPU and [`cpu_scopes`]
//! agree to the count) are in [`cpu`]. [`scope_images`] turns counts into small RGBA8 pictures.
//!
//! On the GPU ([`Scopes`]), one compute dispatch reads the texture once: one workgroup per
//! 32×32 tile, `atomicAdd` into one storage buffer holding the three scopes, the luma through a
//! workgroup-local histogram first (see `scopes.wgsl`). Reading the counts back is blocking
//! ([`Scopes::read`], for tools and tests) or not ([`Scopes::request_read`] then
//! [`Scopes::try_take`] on later frames, for an interactive viewer).
//!
//! ```no_run
//! # fn f(gpu: &seafrost::gpu::Gpu, renderer: &seafrost::render::Renderer) -> Result<(), Box<dyn std::error::Error>> {
//! use seafrost::post::scopes::{Scopes, scope_images};
//! let scopes = Scopes::new(gpu);
//! let mut enc = gpu.device.create_command_encoder(&Default::default());
//! scopes.record(gpu, &mut enc, renderer.output())?;
//! gpu.queue.submit([enc.finish()]);
//! let _pictures = scope_images(&scopes.read(gpu)?);
//! # Ok(()) }
//! ```

pub mod cpu;
mod images;

pub use cpu::cpu_scopes;
pub use images::{HISTOGRAM_HEIGHT, ScopeImage, ScopeImages, scope_images};

use crate::gpu::{Gpu, GpuError, util};
use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};

/// Bins of the luma histogram (one per 8-bit code).
pub const LUMA_BINS: usize = 256;
/// Levels of each parade channel (one per 8-bit code).
pub const LEVELS: usize = 256;
/// Image-column buckets of the parade: pixel column `x` goes to `x · PARADE_COLUMNS / width`.
pub const PARADE_COLUMNS: usize = 256;
/// Cells per side of the vectorscope grid.
pub const VECTOR_SIZE: usize = 128;

pub const WGSL: &str = include_str!("scopes.wgsl");

/// Pixels per side of one workgroup's tile (keep in sync with `TILE` in scopes.wgsl).
const TILE: u32 = 32;
/// 32-bit words of the counts buffer: [luma][parade][vectorscope].
const WORDS: usize = LUMA_BINS + 3 * LEVELS * PARADE_COLUMNS + VECTOR_SIZE * VECTOR_SIZE;
const BYTES: u64 = WORDS as u64 * 4;

/// The three scopes as pixel counts (each pixel is counted once in `luma`, once per channel in
/// `parade`, once in `vectorscope`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScopeCounts {
    /// [`LUMA_BINS`] counts, bin = luma as an 8-bit code.
    pub luma: Vec<u32>,
    /// `3 · LEVELS · PARADE_COLUMNS` counts: channel (R, G, B), then level, then column; see
    /// [`ScopeCounts::parade_index`].
    pub parade: Vec<u32>,
    /// `VECTOR_SIZE²` counts, row-major: column from Cb (left = −0.5), row from Cr (row 0 =
    /// +0.5).
    pub vectorscope: Vec<u32>,
}

impl ScopeCounts {
    /// All bins empty.
    pub fn zero() -> ScopeCounts {
        ScopeCounts {
            luma: vec![0; LUMA_BINS],
            parade: vec![0; 3 * LEVELS * PARADE_COLUMNS],
            vectorscope: vec![0; VECTOR_SIZE * VECTOR_SIZE],
        }
    }

    /// Index into [`ScopeCounts::parade`] of `channel` (0 = R, 1 = G, 2 = B), column bucket
    /// `column` and level `level`.
    pub fn parade_index(channel: usize, column: usize, level: usize) -> usize {
        (channel * LEVELS + level) * PARADE_COLUMNS + column
    }

    /// The pixels counted (the sum of the luma bins).
    pub fn total(&self) -> u64 {
        self.luma.iter().map(|&n| n as u64).sum()
    }

    /// From the GPU buffer's words ([luma][parade][vectorscope]); missing words read as 0.
    fn from_words(words: &[u32]) -> ScopeCounts {
        let mut c = ScopeCounts::zero();
        let mut rest = words;
        for part in [&mut c.luma, &mut c.parade, &mut c.vectorscope] {
            let n = part.len().min(rest.len());
            part[..n].copy_from_slice(&rest[..n]);
            rest = &rest[n..];
        }
        c
    }
}

/// Why [`Scopes::record`] refused a source texture.
#[derive(Debug, thiserror::Error)]
pub enum ScopesError {
    #[error(
        "the scopes read Rgba8Unorm textures of display-encoded values, not {0:?} (an sRGB \
         format would be decoded to linear light by the load, a float one is not display-referred)"
    )]
    Format(wgpu::TextureFormat),
    #[error("the scopes' source texture needs {0}")]
    Texture(&'static str),
}

const FREE: u8 = 0;
const PENDING: u8 = 1;
const MAPPED: u8 = 2;

/// The GPU scopes: a compute pipeline and the counts buffer it accumulates into, plus one
/// staging buffer for the non-blocking readback.
pub struct Scopes {
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    counts: wgpu::Buffer,
    staging: wgpu::Buffer,
    /// The staging buffer's state: FREE, PENDING (copy submitted, map requested) or MAPPED.
    state: Arc<AtomicU8>,
}

impl Scopes {
    pub fn new(gpu: &Gpu) -> Scopes {
        let d = &gpu.device;
        let cs = wgpu::ShaderStages::COMPUTE;
        let layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scopes"),
            entries: &[
                util::layout::texture(0, cs, wgpu::TextureViewDimension::D2, false),
                util::layout::storage(1, cs, false),
            ],
        });
        let pl = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scopes"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let module = gpu.shader("post.scopes", WGSL);
        let pipeline = d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("scopes"),
            layout: Some(&pl),
            module: &module,
            entry_point: Some("cs_scopes"),
            compilation_options: Default::default(),
            cache: None,
        });
        let counts = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("scopes.counts"),
            size: BYTES,
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_SRC
                | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Scopes {
            pipeline,
            layout,
            counts,
            staging: staging_buffer(gpu, "scopes.staging"),
            state: Arc::new(AtomicU8::new(FREE)),
        }
    }

    /// Record clearing the counts and counting every pixel of mip 0, layer 0 of `src`, an
    /// `Rgba8Unorm` texture with `TEXTURE_BINDING` usage holding
    /// display-encoded values, such as [`crate::render::Renderer::output`]. Alpha is ignored.
    ///
    /// A texture the scopes cannot read is refused with a [`ScopesError`] before anything is
    /// recorded (never a wgpu validation error).
    pub fn record(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        src: &wgpu::Texture,
    ) -> Result<(), ScopesError> {
        check_source(src)?;
        let view = src.create_view(&wgpu::TextureViewDescriptor {
            label: Some("scopes.src"),
            dimension: Some(wgpu::TextureViewDimension::D2),
            base_mip_level: 0,
            mip_level_count: Some(1),
            base_array_layer: 0,
            array_layer_count: Some(1),
            ..Default::default()
        });
        let bg = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scopes"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: self.counts.as_entire_binding(),
                },
            ],
        });
        encoder.clear_buffer(&self.counts, 0, None);
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("post.scopes"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &bg, &[]);
        pass.dispatch_workgroups(src.width().div_ceil(TILE), src.height().div_ceil(TILE), 1);
        Ok(())
    }

    /// Wait for the GPU and read the counts of the last submitted [`Scopes::record`].
    pub fn read(&self, gpu: &Gpu) -> Result<ScopeCounts, GpuError> {
        let staging = staging_buffer(gpu, "scopes.read");
        let mut enc = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("scopes.read"),
            });
        enc.copy_buffer_to_buffer(&self.counts, 0, &staging, 0, BYTES);
        gpu.queue.submit([enc.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        staging.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        gpu.wait();
        let mapped = rx
            .recv()
            .map_err(|e| e.to_string())
            .and_then(|r| r.map_err(|e| e.to_string()));
        if let Err(e) = mapped {
            gpu.check_lost()?;
            return Err(GpuError::Readback(e));
        }
        let counts = words_of(&staging).map_err(GpuError::Readback)?;
        staging.unmap();
        Ok(counts)
    }

    /// Start a non-blocking readback of the counts: submits a copy into the staging buffer
    /// (after everything submitted so far, so call it after submitting the frame's
    /// [`Scopes::record`]) and requests its mapping; [`Scopes::try_take`] collects the result
    /// on a later frame. Returns false, doing nothing, while an earlier request is still in
    /// flight or untaken: a viewer calls it every frame and gets the scopes of every frame that
    /// finds the buffer free.
    pub fn request_read(&mut self, gpu: &Gpu) -> bool {
        if self.state.load(Ordering::Acquire) != FREE {
            return false;
        }
        let mut enc = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("scopes.request_read"),
            });
        enc.copy_buffer_to_buffer(&self.counts, 0, &self.staging, 0, BYTES);
        gpu.queue.submit([enc.finish()]);
        // The map is requested after the submission: a buffer with a pending map may not be
        // used by a submitted command buffer.
        self.state.store(PENDING, Ordering::Release);
        let state = self.state.clone();
        self.staging.map_async(wgpu::MapMode::Read, .., move |r| {
            state.store(if r.is_ok() { MAPPED } else { FREE }, Ordering::Release);
        });
        true
    }

    /// The counts of the last [`Scopes::request_read`] if they have arrived; never waits (a
    /// non-blocking `device.poll`). `None` while the copy is in flight, when nothing was
    /// requested, or when the mapping failed (a lost device); the buffer is free again after
    /// a result or a failure.
    pub fn try_take(&mut self, gpu: &Gpu) -> Option<ScopeCounts> {
        if self.state.load(Ordering::Acquire) == PENDING {
            let _ = gpu.device.poll(wgpu::PollType::Poll);
        }
        if self.state.load(Ordering::Acquire) != MAPPED {
            return None;
        }
        let counts = words_of(&self.staging).ok();
        self.staging.unmap();
        self.state.store(FREE, Ordering::Release);
        counts
    }

    /// True while a [`Scopes::request_read`] has not been taken yet.
    pub fn read_pending(&self) -> bool {
        self.state.load(Ordering::Acquire) != FREE
    }
}

fn staging_buffer(gpu: &Gpu, label: &str) -> wgpu::Buffer {
    gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: BYTES,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    })
}

/// The counts in a mapped staging buffer.
fn words_of(buffer: &wgpu::Buffer) -> Result<ScopeCounts, String> {
    let view = buffer.get_mapped_range(..).map_err(|e| format!("{e:?}"))?;
    let words: &[u32] = bytemuck::try_cast_slice(&view).map_err(|e| format!("{e:?}"))?;
    Ok(ScopeCounts::from_words(words))
}

/// What [`Scopes::record`] needs of its source.
fn check_source(src: &wgpu::Texture) -> Result<(), ScopesError> {
    match src.format() {
        wgpu::TextureFormat::Rgba8Unorm => {}
        f => return Err(ScopesError::Format(f)),
    }
    if src.dimension() != wgpu::TextureDimension::D2 {
        return Err(ScopesError::Texture("to be a 2D texture"));
    }
    if src.sample_count() != 1 {
        return Err(ScopesError::Texture(
            "one sample per pixel (resolve a multisampled texture first)",
        ));
    }
    if !src.usage().contains(wgpu::TextureUsages::TEXTURE_BINDING) {
        return Err(ScopesError::Texture("TEXTURE_BINDING usage"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The WGSL's constants are these.
    #[test]
    fn wgsl_constants_match() {
        for (name, v) in [
            ("LUMA_BINS", LUMA_BINS as u32),
            ("LEVELS", LEVELS as u32),
            ("PARADE_COLUMNS", PARADE_COLUMNS as u32),
            ("VECTOR_SIZE", VECTOR_SIZE as u32),
            ("TILE", TILE),
        ] {
            let line = format!("const {name}: u32 = {v}u;");
            assert!(WGSL.contains(&line), "scopes.wgsl lacks `{line}`");
        }
    }

    #[test]
    fn words_split_into_the_three_scopes() {
        let words: Vec<u32> = (0..WORDS as u32).collect();
        let c = ScopeCounts::from_words(&words);
        assert_eq!(c.luma[255], 255);
        assert_eq!(c.parade[0], LUMA_BINS as u32);
        assert_eq!(
            c.vectorscope[0],
            (LUMA_BINS + 3 * LEVELS * PARADE_COLUMNS) as u32
        );
        assert_eq!(ScopeCounts::from_words(&[7]).luma[..2], [7, 0]);
    }
}
