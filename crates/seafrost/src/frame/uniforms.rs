//! Per-frame GPU uniforms. User settings live in [`crate::settings`]; these are the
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
    /// The water as a medium (`water::underwater::Medium`): rgb extinction c (1/m), w = 1
    /// when the scene has water.
    pub water_extinction: [f32; 4],
    /// rgb in-scatter colour σ, w = the surface's height at the camera (m, world).
    pub water_inscatter: [f32; 4],
    /// rgb light falloff with depth Kd (1/m), w = where the camera is: 0 clear above the
    /// water, 1 below, 2 at the surface (the waterline crosses the screen).
    pub water_kd: [f32; 4],
    /// Geometric specular anti-aliasing strength (`lighting::filtered_roughness`,
    /// `[render.antialiasing] specular`): x = the materials' (0 unless `specular_materials`),
    /// y = the water glitter's.
    pub specular_aa: [f32; 4],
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
    /// Linear rgb, alpha × opacity.
    pub base_color: [f32; 4],
    pub emissive: [f32; 4],
    pub params: [f32; 4],
    /// translucency, wrap, has a normal map, alpha cutoff (`Blend::Mask`, else 0).
    pub params2: [f32; 4],
    /// x = blend (0 opaque, 1 mask, 2 alpha, 3 additive), yzw unused.
    pub params3: [f32; 4],
}

/// Keep in sync with `struct PointLight` in scene.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, Default)]
pub struct PointLightGpu {
    pub pos_radius: [f32; 4],
    pub color_shadow: [f32; 4],
}

/// Keep in sync with `struct LightBatch` in scene.wgsl: up to [`LIGHTS_PER_PASS`] lights
/// drawn in one pass.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, Default)]
pub struct LightBatchUniform {
    pub count: [u32; 4],
    pub lights: [PointLightGpu; LIGHTS_PER_PASS],
}

/// Lights per forward pass. The seed drew "up to 4 point light sources per-pass", the most a
/// Shader Model 3 pixel shader's instruction budget held. Here a pixel loops only over the
/// lights whose sphere holds it (`reaching` in scene.wgsl), so a light that does not reach it
/// costs one distance test, while each further pass draws and shades every object its lights
/// reach once more. So the batch is as large as one [`UNIFORM_STRIDE`] record holds:
/// 16 + 7 × 32 = 240 bytes. The island's 7 lights take one pass instead of two, and
/// `scene.opaque` takes about a quarter less time on lavapipe (docs/PERFORMANCE.md).
pub const LIGHTS_PER_PASS: usize = 7;
/// The planar reflection's lights: the first 4 of the main view's, in a batch record of its
/// own after the main view's ([`crate::frame::FrameContext::reflection_batch`]). It draws one
/// batch only (no additive passes), and kept the 4 it had when batches were of 4: all 7 would
/// be a change of the reflection's look, left for its own evaluation.
pub const REFLECTION_LIGHTS: usize = 4;
/// Stride of dynamic-offset uniform records.
pub const UNIFORM_STRIDE: u64 = 256;
// A batch of LIGHTS_PER_PASS lights must fit one record.
const _: () = assert!(std::mem::size_of::<LightBatchUniform>() <= UNIFORM_STRIDE as usize);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shaders::{compose_module, rust_layout};

    fn check(m: &naga::Module, wgsl: &str, rust: (usize, Vec<(&str, usize)>)) {
        if let Err(e) = crate::shaders::check_layout(m, wgsl, rust) {
            panic!("{e}");
        }
    }

    /// Sizes and offsets as naga lays the composed WGSL structs out.
    #[test]
    fn uniform_sizes_match_wgsl() {
        let scene = compose_module("scene", include_str!("../scene_pass/scene.wgsl")).unwrap();
        let shadow = compose_module("shadow", include_str!("../shadow/shadow.wgsl")).unwrap();
        let frame = rust_layout!(FrameUniform {
            view,
            proj,
            view_proj,
            inv_view_proj,
            prev_view_proj,
            cascade_view_proj,
            camera_pos,
            prev_camera_pos,
            sun_dir,
            sun_color,
            viewport,
            fog,
            shadow,
            cascade_far,
            cascade_texel,
            point_shadow,
            sky,
            ambient_up,
            ambient_horizon,
            ambient_down,
            water_extinction,
            water_inscatter,
            water_kd,
            specular_aa,
        });
        check(&scene, "Frame", frame);
        let object = || {
            rust_layout!(ObjectUniform {
                model,
                prev_model,
                normal_matrix,
                params
            })
        };
        check(&scene, "Object", object());
        check(&shadow, "Object", object());
        assert!(std::mem::size_of::<ObjectUniform>() as u64 <= UNIFORM_STRIDE);
        let material = rust_layout!(MaterialUniform {
            base_color,
            emissive,
            params,
            params2,
            params3
        });
        check(&scene, "Material", material);
        check(
            &scene,
            "PointLight",
            rust_layout!(PointLightGpu {
                pos_radius,
                color_shadow
            }),
        );
        check(
            &scene,
            "LightBatch",
            rust_layout!(LightBatchUniform { count, lights }),
        );
    }
}
