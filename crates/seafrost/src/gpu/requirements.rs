//! What seafrost needs of a device, checked by [`Gpu::from_parts`](super::Gpu::from_parts).
//!
//! seafrost is tested on two adapters, Mesa lavapipe (Vulkan) and Mesa llvmpipe (GL), each
//! with WebGPU's default limits clamped to what the adapter offers (what
//! [`Gpu::headless`](super::Gpu::headless) requests). A caller's device needs the limits of
//! [`limits`] and the downlevel capabilities of [`DOWNLEVEL`], which both have. No feature is
//! required; [`OPTIONAL_FEATURES`] are used when the device has them.

/// Features used when present: timestamp queries (per-pass GPU times, `seafrost bench`) and
/// filterable 32-bit float textures (the passes that filter their input then take
/// `Rgba32Float` too).
pub const OPTIONAL_FEATURES: wgpu::Features = wgpu::Features::TIMESTAMP_QUERY
    .union(wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS)
    .union(wgpu::Features::TIMESTAMP_QUERY_INSIDE_PASSES)
    .union(wgpu::Features::FLOAT32_FILTERABLE);

/// The downlevel capabilities seafrost needs of the adapter: compute shaders (skinning,
/// exposure, the water's visibility, the motion-blur reference), storage buffers read in
/// fragment shaders (materials, light batches, the grade, the exposure), comparison samplers
/// (shadows) and mipmaps of any size (bloom, glTF textures). Both tested adapters have them;
/// llvmpipe on GL lacks others (`FULL_DRAW_INDEX_UINT32`, `DEPTH_TEXTURE_AND_BUFFER_COPIES`,
/// `READ_ONLY_DEPTH_STENCIL`, `VIEW_FORMATS`, …) that seafrost does without.
pub const DOWNLEVEL: wgpu::DownlevelFlags = wgpu::DownlevelFlags::COMPUTE_SHADERS
    .union(wgpu::DownlevelFlags::FRAGMENT_STORAGE)
    .union(wgpu::DownlevelFlags::COMPARISON_SAMPLERS)
    .union(wgpu::DownlevelFlags::NON_POWER_OF_TWO_MIPMAPPED_TEXTURES);

/// The limits seafrost needs: WebGPU's defaults ([`wgpu::Limits::default`]), which both
/// tested adapters meet in every field (measured: Mesa 22.3.6 lavapipe and llvmpipe). A
/// device requested with `Limits::default()` or with `adapter.limits()` of such an adapter
/// passes. Render sizes are bounded by the device's `max_texture_dimension_2d` (at most
/// 16384), not by this.
pub fn limits() -> wgpu::Limits {
    wgpu::Limits::default()
}

/// What `device` (made from `adapter`) lacks of [`limits`] and [`DOWNLEVEL`], one line each;
/// empty when it has everything.
pub fn missing(adapter: &wgpu::Adapter, device: &wgpu::Device) -> Vec<String> {
    let mut out = Vec::new();
    let have = device.limits();
    limits().check_limits_with_fail_fn(&have, false, |name, need, has| {
        out.push(format!(
            "limit {name}: seafrost needs {need}, the device has {has}"
        ));
    });
    let flags = adapter.get_downlevel_capabilities().flags;
    for (name, flag) in DOWNLEVEL.iter_names() {
        if !flags.contains(flag) {
            out.push(format!("downlevel capability {name}"));
        }
    }
    out
}
