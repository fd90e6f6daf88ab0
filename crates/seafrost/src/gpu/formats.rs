//! The texture formats of the frame's targets, at the bottom of the layers so that every pass
//! can name them.

/// The scene's linear HDR colour.
pub const HDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Reversed-z depth with an infinite far plane.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// World normal (xyz) and roughness (w), written by the prepass.
pub const NORMAL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Object id (0 = sky), written by the prepass.
pub const ID_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
/// Screen-space velocity, written by the prepass.
pub const VELOCITY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg16Float;
/// Display-referred output (sRGB-encoded values stored as plain unorm, as graded).
pub const OUTPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The tonemapped image before grading (display-referred values, kept at 16 bits so that the
/// grade does not band).
pub const LDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Shadow maps (sun cascades and point-light cube faces).
pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
