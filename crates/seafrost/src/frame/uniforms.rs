//! Per-frame GPU uniforms. User settings live in [`super::settings`]; these are the
//! `#[repr(C)]` mirrors that the shaders read.

use bytemuck::{Pod, Zeroable};

/// Keep in sync with `struct Frame` in `shaders/frame.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct FrameUniform {
    pub view: [[f32; 4]; 4],
    pub proj: [[f32; 4]; 4],
    pub view_proj: [[f32; 4]; 4],
    pub inv_view_proj: [[f32; 4]; 4],
    pub prev_view_proj: [[f32; 4]; 4],
    pub cascade_view_proj: [[[f32; 4]; 4]; 4],
    pub camera_pos: [f32; 4],
    pub prev_camera_pos: [f32; 4],
    pub sun_dir: [f32; 4],
    pub sun_color: [f32; 4],
    pub viewport: [f32; 4],
    pub fog: [f32; 4],
    pub shadow: [f32; 4],
    pub cascade_far: [f32; 4],
    pub cascade_texel: [f32; 4],
    pub point_shadow: [f32; 4],
    pub sky: [f32; 4],
    pub ambient_up: [f32; 4],
    pub ambient_horizon: [f32; 4],
    pub ambient_down: [f32; 4],
}

/// Keep in sync with `struct Object` in scene.wgsl and shadow.wgsl. One per object, at a
/// 256-byte dynamic offset.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ObjectUniform {
    pub model: [[f32; 4]; 4],
    pub prev_model: [[f32; 4]; 4],
    pub normal_matrix: [[f32; 4]; 4],
    pub params: [u32; 4],
}

/// Keep in sync with `struct Material` in scene.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct MaterialUniform {
    pub base_color: [f32; 4],
    pub emissive: [f32; 4],
    pub params: [f32; 4],
    pub params2: [f32; 4],
}

/// Keep in sync with `struct PointLight` in scene.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, Default)]
pub struct PointLightGpu {
    pub pos_radius: [f32; 4],
    pub color_shadow: [f32; 4],
}

/// Keep in sync with `struct LightBatch` in scene.wgsl: up to 4 lights drawn in one pass.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, Default)]
pub struct LightBatchUniform {
    pub count: [u32; 4],
    pub lights: [PointLightGpu; 4],
}

/// Lights per forward pass (the seed: "up to 4 point light sources per-pass").
pub const LIGHTS_PER_PASS: usize = 4;
/// Stride of dynamic-offset uniform records.
pub const UNIFORM_STRIDE: u64 = 256;

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn uniform_sizes_match_wgsl() {
        // Sizes as naga lays the WGSL structs out (all members 16-byte aligned here).
        assert_eq!(
            std::mem::size_of::<FrameUniform>(),
            5 * 64 + 4 * 64 + 14 * 16
        );
        assert_eq!(std::mem::size_of::<ObjectUniform>(), 208);
        assert!(std::mem::size_of::<ObjectUniform>() as u64 <= UNIFORM_STRIDE);
        assert_eq!(std::mem::size_of::<MaterialUniform>(), 64);
        assert_eq!(std::mem::size_of::<LightBatchUniform>(), 16 + 4 * 32);
    }
}
