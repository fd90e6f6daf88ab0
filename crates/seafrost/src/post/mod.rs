//! Post-processing: HDR effects, tonemapping, and grading in display space.

pub mod bloom;
pub mod exposure;
pub mod finish;
pub mod grade;
pub mod motion_blur;
pub mod sun_shafts;
pub mod tonemap;

/// Every post shader, composed, for naga validation.
pub fn shaders() -> Vec<(&'static str, String)> {
    use crate::shaders::{COMMON, compose};
    let mut v = vec![
        ("post.tonemap", compose(&[COMMON, tonemap::WGSL])),
        ("post.bloom", compose(&[COMMON, bloom::WGSL])),
        ("post.exposure", compose(&[COMMON, exposure::WGSL])),
        ("post.grade", compose(&[COMMON, grade::WGSL])),
        ("post.sun_shafts", compose(&[COMMON, sun_shafts::WGSL])),
    ];
    v.extend(motion_blur::shaders());
    v
}
