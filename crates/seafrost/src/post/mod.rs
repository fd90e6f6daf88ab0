//! Post-processing: HDR effects, tonemapping, and grading in display space.

pub mod bloom;
pub mod exposure;
pub mod finish;
pub mod fxaa;
pub mod grade;
pub mod motion_blur;
pub mod scopes;
pub mod sun_shafts;
pub mod supersample;
pub mod taa;
pub mod tonemap;
