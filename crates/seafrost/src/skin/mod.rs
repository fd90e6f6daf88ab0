//! GPU linear blend skinning (compute), with its CPU twin.

use glam::{Mat4, Vec3};

pub const WGSL: &str = include_str!("skin.wgsl");

/// CPU twin of `cs_skin` for one vertex: the blended matrix applied to the rest position.
pub fn skin_vertex_cpu(
    p: [f32; 3],
    joints: [u16; 4],
    weights: [f32; 4],
    matrices: &[Mat4],
) -> [f32; 3] {
    let mut m = Mat4::ZERO;
    for k in 0..4 {
        m += matrices[joints[k] as usize] * weights[k];
    }
    m.transform_point3(Vec3::from(p)).to_array()
}

mod pass;
pub use pass::{SkinPass, skin_wgsl};
