//! The shore waves of `seafrost_ocean::shore` around a round island on a sloping shelf,
//! drawn from above: grey crests and troughs of the swell's height at t = 0, sand-coloured
//! land, red where the waves break. The picture in docs/INTERACTION.md.
//!
//! `cargo run --release -p seafrost --example shore_waves -- OUT.png`

use seafrost_ocean::shore::{Bathymetry, ShoreWaves, Swell};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "shore_waves.png".into());
    // a shelf 60 m deep rising toward an island of radius 120 m (a cone at 1:12)
    let depth = |x: f32, z: f32| {
        let r = (x * x + z * z).sqrt();
        ((r - 120.0) / 12.0).clamp(-3.0, 60.0)
    };
    let (n, dx) = (640usize, 1.25f32);
    let origin = [-0.5 * n as f32 * dx, -0.5 * n as f32 * dx];
    let bathy = Bathymetry::from_fn((n, n), dx, origin, depth);
    let swell = Swell {
        period: 7.0,
        direction: [1.0, 0.25],
        amplitude: 0.6,
        ..Default::default()
    };
    let w = ShoreWaves::new(&bathy, &swell)?;
    let mut img = image::RgbImage::new(n as u32, n as u32);
    for j in 0..n {
        for i in 0..n {
            let (x, z) = (origin[0] + i as f32 * dx, origin[1] + j as f32 * dx);
            let d = depth(x, z);
            let px = if d < 0.05 {
                [194, 178, 128]
            } else {
                let s = w.sample(x, z, 0.0);
                let v = (0.5 + 0.5 * s.height / 1.2).clamp(0.0, 1.0);
                let base = [
                    (40.0 + 180.0 * v) as u8,
                    (60.0 + 170.0 * v) as u8,
                    (90.0 + 150.0 * v) as u8,
                ];
                if s.breaking > 0.0 {
                    let b = s.breaking.min(1.0);
                    [
                        (base[0] as f32 * (1.0 - b) + 230.0 * b) as u8,
                        (base[1] as f32 * (1.0 - b) + 60.0 * b) as u8,
                        (base[2] as f32 * (1.0 - b) + 50.0 * b) as u8,
                    ]
                } else {
                    base
                }
            };
            img.put_pixel(i as u32, (n - 1 - j) as u32, image::Rgb(px));
        }
    }
    img.save(&out)?;
    println!("wrote {out}");
    Ok(())
}
