//! `seafrost::scene::props`: the scaling study's copies of the island's props
//! (`seafrost bench --props N`, docs/PERFORMANCE.md).

use glam::Vec3;
use seafrost::scene::animation::Animation;
use seafrost::scene::props;

#[test]
fn props_are_copied_turned_and_the_rest_left_alone() {
    let mut scene = seafrost::scene_file::island::island().scene;
    let before = scene.objects.clone();
    let n = props::multiply_props(&mut scene, 4);
    assert!(n > 20, "the island has props: {n}");
    assert_eq!(scene.objects.len(), before.len() + 3 * n);
    for (a, b) in scene.objects.iter().zip(&before) {
        assert_eq!(a.name, b.name, "originals kept in order");
        assert_eq!(a.transform.translation, b.transform.translation);
    }
    // Every copy is a turned prop: same mesh, material and distance from the axis.
    for o in &scene.objects[before.len()..] {
        let (name, k) = o.name.rsplit_once('#').expect("a copy's name");
        let k: f32 = k.parse().unwrap();
        let src = before
            .iter()
            .find(|b| b.name == name)
            .expect("its original");
        assert_eq!((o.mesh, o.material), (src.mesh, src.material));
        let (a, b) = (o.transform.translation, src.transform.translation);
        assert!((a.x.hypot(a.z) - b.x.hypot(b.z)).abs() < 1e-3 * (1.0 + b.length()));
        let angle = |v: Vec3| v.z.atan2(v.x);
        let turned = (angle(b) - angle(a)).rem_euclid(std::f32::consts::TAU);
        let want = k * std::f32::consts::FRAC_PI_2;
        if b.x.hypot(b.z) > 1.0 {
            assert!((turned - want).abs() < 1e-3, "{} turned {turned}", o.name);
        }
        assert!(src.animation == Animation::None);
    }
    let mut one = seafrost::scene_file::island::island().scene;
    props::multiply_props(&mut one, 1);
    assert_eq!(one.objects.len(), before.len());
}
