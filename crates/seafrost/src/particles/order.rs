//! The order of the emitters' draws in `particles.draw`.

use crate::scene::emitter::{Blend, Emitter};

/// The order of the emitters' draws seen from `camera`: the additive ones (in scene order:
/// their sum does not depend on it), then the alpha-blended ones back to front by the
/// distance of their emitter's position. Each with whether it blends by alpha.
pub fn draw_order(emitters: &[Emitter], camera: glam::Vec3) -> Vec<(usize, bool)> {
    let mut additive: Vec<(usize, bool)> = Vec::new();
    let mut alpha: Vec<(usize, f32)> = Vec::new();
    for (i, e) in emitters.iter().enumerate() {
        match e.blend {
            Blend::Additive => additive.push((i, false)),
            Blend::Alpha => alpha.push((i, camera.distance(glam::Vec3::from(e.position)))),
        }
    }
    alpha.sort_by(|a, b| b.1.total_cmp(&a.1));
    additive.extend(alpha.into_iter().map(|(i, _)| (i, true)));
    additive
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alpha_emitters_are_drawn_back_to_front() {
        let at = |x: f32, blend| Emitter {
            position: [x, 0.0, 0.0],
            blend,
            ..Default::default()
        };
        let es = [
            at(5.0, Blend::Alpha),
            at(50.0, Blend::Additive),
            at(20.0, Blend::Alpha),
            at(-40.0, Blend::Alpha),
            at(1.0, Blend::Additive),
        ];
        let order = draw_order(&es, glam::Vec3::ZERO);
        assert_eq!(
            order,
            vec![(1, false), (4, false), (3, true), (2, true), (0, true)]
        );
        let order = draw_order(&es, glam::Vec3::new(30.0, 0.0, 0.0));
        assert_eq!(
            order,
            vec![(1, false), (4, false), (3, true), (0, true), (2, true)]
        );
    }
}
