//! The camera-aligned water grid.
//!
//! The seed tried a screen-space projected grid first and dropped it (screen edges, aliasing
//! at distance), then kept a *camera-aligned* grid. Ours is a polar grid in the horizontal
//! plane, centred under the camera and turned with the camera's yaw (never its pitch or roll):
//! - **Near detail:** ring radii grow geometrically, so spacing is finest under the camera.
//! - **Front detail:** the angle of column s ∈ [−1, 1] is θ = π(α s + (1 − α) s³), which puts
//!   6–7× more columns ahead of the camera than behind it.
//! - **No swimming:** the centre is snapped to whole multiples of the finest spacing, and the
//!   yaw to whole multiples of the finest angular step, so moving or turning the camera maps
//!   vertices in front onto where vertices already were; far away, where the grid is coarser
//!   than the waves, the vertex displacement fades out and the per-pixel normals carry the
//!   detail.
//! - **Roll:** the grid depends on the camera's position and yaw only, so rolling the camera
//!   changes nothing.
//! - **Horizon:** the last ring is at `far_radius` (default 20 km), beyond which the sea meets
//!   the sky; with the infinite far plane the surface reaches the horizon with no gap.

crate::settings_struct! {
    /// Shape of the grid (`[render.water.grid]`).
    #[derive(Clone, Debug, PartialEq)]
    pub struct GridShape in "water.grid" {
        /// Columns around the camera (angular resolution).
        pub columns: u32 = 192 => "columns", range(8, 1024);
        /// Rings outward.
        pub rings: u32 = 160 => "rings", range(8, 1024);
        /// Spacing of the innermost ring, metres.
        pub inner_spacing: f32 = 0.35 => "inner spacing (m)", range(0.01, 10.0);
        /// Radius of the outermost ring, metres.
        pub far_radius: f32 = 20000.0 => "far radius (m)", range(100.0, 1e6);
        /// Front bias α in (0, 1]: 1 is uniform; smaller puts more columns in front.
        pub alpha: f32 = 0.3 => "front bias α", range(0.05, 1.0);
    }
}

impl GridShape {
    /// Growth factor g of the ring spacing: r(i) = s0 (gⁱ − 1)/(g − 1) reaches `far_radius`.
    pub fn growth(&self) -> f32 {
        let n = self.rings as f64;
        let target = (self.far_radius / self.inner_spacing) as f64;
        // Solve (g^n − 1)/(g − 1) = target by bisection.
        let (mut lo, mut hi) = (1.000_001f64, 2.0f64);
        for _ in 0..100 {
            let g = 0.5 * (lo + hi);
            let v = (g.powf(n) - 1.0) / (g - 1.0);
            if v > target { hi = g } else { lo = g }
        }
        (0.5 * (lo + hi)) as f32
    }

    pub fn ring_radius(&self, i: u32) -> f32 {
        let g = self.growth();
        self.inner_spacing * (g.powi(i as i32) - 1.0) / (g - 1.0)
    }

    /// Angle of column `c` relative to the camera's yaw.
    pub fn column_angle(&self, c: u32) -> f32 {
        let s = c as f32 / self.columns as f32 * 2.0 - 1.0;
        std::f32::consts::PI * (self.alpha * s + (1.0 - self.alpha) * s * s * s)
    }

    /// Finest angular step (at the front).
    pub fn angular_step(&self) -> f32 {
        std::f32::consts::PI * self.alpha * 2.0 / self.columns as f32
    }

    /// Vertices (angle, radius, local spacing) and triangle indices. Column `columns` repeats
    /// column 0's angle + 2π so the grid closes behind the camera.
    pub fn build(&self) -> (Vec<[f32; 3]>, Vec<u32>) {
        let cols = self.columns + 1;
        let mut v = Vec::with_capacity((cols * (self.rings + 1)) as usize);
        for r in 0..=self.rings {
            let radius = self.ring_radius(r);
            let radial = self.ring_radius(r + 1) - radius;
            for c in 0..cols {
                let a = self.column_angle(c);
                let da = (self.column_angle(c + 1) - a).abs().max(1e-4);
                // Spacing = the larger of the radial and the tangential step here.
                let spacing = radial.max(radius * da);
                v.push([a, radius, spacing]);
            }
        }
        let mut idx = Vec::with_capacity((self.columns * self.rings * 6) as usize);
        for r in 0..self.rings {
            for c in 0..self.columns {
                let a = r * cols + c;
                let b = a + cols;
                // Counter-clockwise seen from above (+y): angle grows clockwise seen from above
                // (x = sin θ, z = −cos θ), radius outward.
                idx.extend_from_slice(&[a, a + 1, b, a + 1, b + 1, b]);
            }
        }
        (v, idx)
    }

    /// Snapped centre and yaw for a camera at `pos` looking along `fwd`.
    pub fn snap(&self, pos: glam::Vec3, fwd: glam::Vec3) -> (glam::Vec2, f32) {
        let s = self.inner_spacing * 4.0;
        let c = glam::Vec2::new((pos.x / s).round() * s, (pos.z / s).round() * s);
        let yaw = fwd.x.atan2(-fwd.z);
        let step = self.angular_step();
        (c, (yaw / step).round() * step)
    }
}

/// One grid on the GPU: its shape (for the snap) and its vertex and index buffers.
pub struct GridMesh {
    pub shape: GridShape,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

impl GridMesh {
    pub fn new(device: &wgpu::Device, shape: GridShape) -> GridMesh {
        use wgpu::util::DeviceExt;
        let (verts, idx) = shape.build();
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("water.grid"),
            contents: bytemuck::cast_slice(&verts),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("water.grid.indices"),
            contents: bytemuck::cast_slice(&idx),
            usage: wgpu::BufferUsages::INDEX,
        });
        GridMesh {
            shape,
            vertices,
            indices,
            index_count: idx.len() as u32,
        }
    }

    /// Binds the buffers and draws the grid (the pipeline and bind groups are set); returns
    /// the triangle count.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) -> u64 {
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.index_count, 0, 0..1);
        self.index_count as u64 / 3
    }
}

impl GridShape {
    /// The viewer's preview grid while the camera moves at a small render scale
    /// ([`super::Water::set_preview`]): half the columns and half the rings, over the same
    /// front bias and far radius, its innermost spacing doubled, so a quarter of the
    /// triangles. Its vertices carry their own (coarser) spacing, so the displacement fades
    /// out where this grid can no longer carry it, as on the full grid.
    pub fn preview(&self) -> GridShape {
        GridShape {
            columns: (self.columns / 2).max(8),
            rings: (self.rings / 2).max(8),
            inner_spacing: self.inner_spacing * 2.0,
            ..self.clone()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rings_reach_the_far_radius_and_grow() {
        let g = GridShape::default();
        assert!((g.ring_radius(g.rings) - g.far_radius).abs() / g.far_radius < 1e-3);
        assert!((g.ring_radius(1) - g.inner_spacing).abs() < 1e-4);
        for i in 1..g.rings {
            assert!(
                g.ring_radius(i + 1) - g.ring_radius(i) > g.ring_radius(i) - g.ring_radius(i - 1)
            );
        }
    }

    #[test]
    fn more_columns_in_front_and_closed_behind() {
        let g = GridShape::default();
        let front = g.column_angle(g.columns / 2 + 1) - g.column_angle(g.columns / 2);
        let back = g.column_angle(g.columns) - g.column_angle(g.columns - 1);
        assert!(back / front > 5.0, "front {front} back {back}");
        assert!((g.column_angle(0) + std::f32::consts::PI).abs() < 1e-5);
        assert!((g.column_angle(g.columns) - std::f32::consts::PI).abs() < 1e-5);
    }

    #[test]
    fn triangles_face_up() {
        let g = GridShape {
            columns: 16,
            rings: 8,
            ..Default::default()
        };
        let (v, idx) = g.build();
        let world = |i: u32| {
            let [a, r, _] = v[i as usize];
            glam::Vec3::new(a.sin() * r, 0.0, -a.cos() * r)
        };
        for t in idx.chunks_exact(3) {
            let (p0, p1, p2) = (world(t[0]), world(t[1]), world(t[2]));
            let n = (p1 - p0).cross(p2 - p0);
            if n.length() > 1e-6 {
                assert!(n.y > 0.0, "triangle {t:?} faces down");
            }
        }
    }

    #[test]
    fn snapping_moves_by_whole_steps_and_ignores_roll() {
        let g = GridShape::default();
        let (c0, y0) = g.snap(
            glam::Vec3::new(10.03, 5.0, -3.01),
            glam::Vec3::new(0.0, -0.3, -1.0),
        );
        let s = g.inner_spacing * 4.0;
        assert!(((c0.x / s) - (c0.x / s).round()).abs() < 1e-4);
        let step = g.angular_step();
        assert!(((y0 / step) - (y0 / step).round()).abs() < 1e-4);
        // Pitch does not change the yaw.
        let (_, y1) = g.snap(
            glam::Vec3::new(10.03, 5.0, -3.01),
            glam::Vec3::new(0.0, -0.9, -1.0),
        );
        assert_eq!(y0, y1);
    }

    #[test]
    fn the_preview_grid_has_a_quarter_of_the_triangles_and_the_same_reach() {
        let g = GridShape::default();
        let p = g.preview();
        let (_, full) = g.build();
        let (_, coarse) = p.build();
        assert_eq!(full.len(), 4 * coarse.len());
        assert!((p.ring_radius(p.rings) - g.far_radius).abs() / g.far_radius < 1e-3);
        assert!((p.ring_radius(1) - 2.0 * g.inner_spacing).abs() < 1e-4);
        // The same angular layout at half the columns: every preview column is a full one.
        for c in 0..=p.columns {
            assert!((p.column_angle(c) - g.column_angle(2 * c)).abs() < 1e-5);
        }
    }
}
