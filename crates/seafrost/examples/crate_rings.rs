//! The rings a dropped crate sends out (`seafrost::water::float::wake`): the wave field the
//! bodies feel, drawn from above at four times after a 300 kg crate is let go with its bottom
//! 2 m above a calm sea (it strikes at 2.64 s). Grey: the field's height (±10 cm from black to
//! white); red: the crate's footprint. The picture in docs/INTERACTION.md.
//!
//! `cargo run --release -p seafrost --example crate_rings -- OUT.png`

use seafrost::water::float::bodies::Bodies;
use seafrost::water::interaction::InteractionSettings;

const SCENE: &str = r#"
version = 1
name = "dropped"

[sea]
enabled = true
level = 0.0

[[meshes]]
name = "box"
box = { size = [1.2, 0.6, 1.2] }

[[materials]]
name = "wood"
base_color = [0.45, 0.3, 0.16]

[[objects]]
name = "crate"
mesh = "box"
material = "wood"
translation = [0.0, 2.3, 0.0]
floating = { half_extents = [0.6, 0.3, 0.6], mass = 300.0, mode = "dynamic", follow = "free", release = 2.0 }
"#;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "crate_rings.png".into());
    let loaded = seafrost::scene_file::parse_scene(SCENE, "dropped.toml", ".".as_ref())?;
    let scene = loaded.scene;
    let mut water = loaded.settings.water;
    water.ocean.wind_speed = 0.5;
    let s = InteractionSettings::default();
    let kinematic = |tau: f32| seafrost::render::prepare::object_worlds(&scene, tau, None);
    let mut b = Bodies::new();
    // 60 m across, 4 px a metre, per panel
    let (half, px) = (30.0f32, 4u32);
    let side = (2.0 * half) as u32 * px;
    let times = [2.5f32, 3.5, 5.0, 8.0];
    let mut img = image::RgbImage::new(side * times.len() as u32, side);
    let mut f = 0;
    for (k, &t_show) in times.iter().enumerate() {
        let mut t = 0.0;
        while t < t_show {
            t = f as f32 / 30.0;
            b.prepare_with_wake(
                &scene,
                Some(&water),
                Some((&s, &kinematic)),
                0.0,
                t,
                1.0 / 30.0,
            );
            f += 1;
        }
        let c = b.pose(0).0.ok_or("no pose")?.w_axis;
        let field = b.field_of(0);
        for y in 0..side {
            for x in 0..side {
                let wx = c.x - half + (x as f32 + 0.5) / px as f32;
                let wz = c.z - half + (y as f32 + 0.5) / px as f32;
                let h = field.map_or(0.0, |f| {
                    use seafrost_ocean::HeightField;
                    f.height_slope(wx, wz).0
                });
                let v = ((0.5 + 0.5 * h / 0.1).clamp(0.0, 1.0) * 255.0) as u8;
                let inside = (wx - c.x).abs() < 0.6 && (wz - c.z).abs() < 0.6;
                let p = if inside { [200, 40, 30] } else { [v, v, v] };
                img.put_pixel(k as u32 * side + x, y, image::Rgb(p));
            }
        }
        println!("{t:.2} s: crate centre at y = {:.3} m", c.y);
    }
    img.save(&out)?;
    println!("wrote {out}");
    Ok(())
}
