//! The prepare step: everything a frame's passes read, computed once on the CPU and uploaded
//! before any pass is recorded — the cameras, the sun and sky ambient, the water step and the
//! reflection's update decision, object transforms and motion (floating objects on the
//! waves), frost amounts, the cascades, point-light culling and shadow slots, light batches,
//! the frame uniform, the mirrored camera, and skin matrices.

use super::effects::Effects;
use super::settings::RenderSettings;
use crate::camera::{self, Cascade, Frustum};
use crate::frame::draw::MAX_POINT_SHADOWS;
use crate::frame::uniforms::*;
use crate::frame::{
    DrawState, FrameContext, FrameInput, FrameStats, LightNow, SceneGpu, SunLight, Targets, View,
};
use crate::gpu::Gpu;
use crate::scene::Scene;
use crate::water::passes::WaterEffect;
use glam::{Mat4, Vec3};

/// The main camera now and one frame before. `jitter` is a clip-space translation in front of
/// the projection (TAA's sub-pixel offset, `post::taa::jitter_clip`; the identity otherwise),
/// the same for both frames so that the velocity holds none of it.
pub fn view(scene: &Scene, input: &FrameInput, (w, h): (u32, u32), jitter: Mat4) -> View {
    let cam = &scene.camera;
    let aspect = w as f32 / h as f32;
    let view = input.camera.view();
    let prev_view = input.prev_camera.view();
    let proj = jitter * camera::projection(cam.fov_y_deg, aspect, cam.near);
    let view_proj = proj * view;
    View {
        view,
        prev_view,
        inv_view: view.inverse(),
        prev_inv_view: prev_view.inverse(),
        proj,
        view_proj,
        prev_view_proj: proj * prev_view,
        frustum: Frustum::from_matrix(view_proj),
        position: input.camera.position,
        prev_position: input.prev_camera.position,
        forward: (input.camera.target - input.camera.position).normalize_or(Vec3::NEG_Z),
        near: cam.near,
        fov_y_deg: cam.fov_y_deg,
        aspect,
    }
}

/// The sun's direction and transmitted colour, and the sky's hemisphere ambient, from the
/// CPU twin of the sky model.
pub fn sun(scene: &Scene, sky: &crate::sky::SkySettings, t: f32) -> SunLight {
    let dir = scene.sun.direction_at(t);
    let color = crate::sky::sun_transmittance(dir, sky.rayleigh, sky.mie) * scene.sun.intensity;
    let amb =
        crate::sky::ambient_hemisphere(dir, sky.rayleigh, sky.mie, Vec3::new(0.25, 0.22, 0.18));
    let ambient = amb.map(|a| a * scene.sun.intensity + Vec3::new(0.002, 0.003, 0.006));
    let up = dir.y > -0.05;
    SunLight {
        dir,
        color,
        up,
        lit: up && color.max_element() > 0.0,
        ambient,
    }
}

/// World matrices of every scene object at `t`, with floating objects placed on the water
/// `frame` (parents come before children, so one pass suffices).
pub fn object_worlds(
    scene: &Scene,
    t: f32,
    frame: Option<&dyn seafrost_ocean::WaterSurface>,
) -> Vec<Mat4> {
    object_worlds_with(scene, t, frame, &[])
}

/// [`object_worlds`], with the simulated world matrices of dynamic floating objects
/// (`crate::water::float::bodies`, per object; None or missing: not simulated, so a dynamic
/// object holds its animated pose). Their children follow them.
pub fn object_worlds_with(
    scene: &Scene,
    t: f32,
    frame: Option<&dyn seafrost_ocean::WaterSurface>,
    simulated: &[Option<Mat4>],
) -> Vec<Mat4> {
    let mut out: Vec<Mat4> = Vec::with_capacity(scene.objects.len());
    for (i, o) in scene.objects.iter().enumerate() {
        if let Some(m) = simulated.get(i).copied().flatten() {
            out.push(m);
            continue;
        }
        let mut own = o.animation.apply(o.transform.matrix(), t);
        if let (Some(f), Some(frame)) = (&o.floating, frame)
            && f.dynamic.is_none()
        {
            let parent = o.parent.map(|p| out[p]).unwrap_or(Mat4::IDENTITY);
            let world = crate::water::float_pose(frame, parent * own, f, scene.sea.level);
            own = parent.inverse() * world;
        }
        let m = match o.parent {
            Some(p) if p < i => out[p] * own,
            _ => own,
        };
        out.push(m);
    }
    out
}

/// Objects at `t` and `t − dt` (floating ones on the water first, so that their children — a
/// boat's cabin, its lantern — follow): object uniforms, bounds, motion and frost. Returns the
/// states and the world matrices at `t` and `t − dt`.
#[allow(clippy::too_many_arguments)]
pub fn objects(
    gpu: &Gpu,
    scene: &Scene,
    g: &mut SceneGpu,
    water: Option<&WaterEffect>,
    bodies: &crate::water::float::bodies::Bodies,
    v: &View,
    (t, tp): (f32, f32),
    frost: &crate::frozen::FrostSettings,
) -> (Vec<DrawState>, Vec<Mat4>, Vec<Mat4>) {
    let (worlds, prev_worlds) = {
        let now = water.map(|w| w.water.surface_now());
        let before = water.map(|w| w.water.surface_prev());
        (
            object_worlds_with(
                scene,
                t,
                now.as_ref().map(|s| s as &dyn seafrost_ocean::WaterSurface),
                bodies.now(),
            ),
            object_worlds_with(
                scene,
                tp,
                before
                    .as_ref()
                    .map(|s| s as &dyn seafrost_ocean::WaterSurface),
                bodies.prev(),
            ),
        )
    };
    let mut states = Vec::with_capacity(g.drawables.len());
    for (i, dr) in g.drawables.iter().enumerate() {
        // Object motion blur: did the object's own transform change, and by how much.
        let mut motion = (false, 0.0);
        let mesh = &g.meshes[dr.mesh];
        let (model, prev) = match dr.object {
            Some(o) => {
                let (m, p) = (worlds[o], prev_worlds[o]);
                let bound =
                    crate::post::motion_blur::object::motion_bound(m, p, mesh.center, mesh.radius);
                motion = (m != p, bound);
                if dr.first_person {
                    (v.inv_view * m, v.prev_inv_view * p)
                } else {
                    (m, p)
                }
            }
            None => (Mat4::IDENTITY, Mat4::IDENTITY),
        };
        let normal_matrix = Mat4::from_mat3(glam::Mat3::from_mat4(model).inverse().transpose());
        let mut flags = if dr.first_person { 1 } else { 0 };
        // Frozen surfaces: the frost amount now (f32 bits) and the snow space.
        let amount = match dr.object {
            Some(o) => {
                let ob = &scene.objects[o];
                if ob.frost.snow_space == crate::frozen::SnowSpace::Object {
                    flags |= crate::frozen::FLAG_SNOW_OBJECT_SPACE;
                }
                crate::frozen::object_amount(ob, &scene.materials[ob.material], t, frost)
            }
            None => 0.0,
        };
        g.objects.set(
            i,
            &ObjectUniform {
                model: model.to_cols_array_2d(),
                prev_model: prev.to_cols_array_2d(),
                normal_matrix: normal_matrix.to_cols_array_2d(),
                params: [i as u32 + 1, flags, amount.to_bits(), 0],
            },
        );
        let (center, radius) = camera::transform_sphere(model, mesh.center, mesh.radius);
        states.push(DrawState {
            model,
            center,
            radius,
            moving: motion.0,
            motion: motion.1,
            frozen: amount > 0.0,
            in_reflection: dr.in_reflection,
            blended: g.materials[dr.material].blend.is_blended(),
        });
    }
    g.objects.upload(gpu, g.drawables.len());
    (states, worlds, prev_worlds)
}

/// The sun's cascades over the view, written to the shadow views 0..4.
pub fn cascades(
    g: &mut SceneGpu,
    v: &View,
    sun: &SunLight,
    sh: &crate::shadow::ShadowSettings,
) -> Vec<Cascade> {
    let splits = camera::cascade_splits(v.near, sh.distance, sh.cascades as usize, sh.split_lambda);
    let mut cascades = Vec::new();
    let mut prev_split = v.near;
    for &sp in &splits {
        cascades.push(camera::fit_cascade(
            v.position,
            v.forward,
            v.fov_y_deg,
            v.aspect,
            prev_split,
            sp,
            sun.dir,
            sh.cascade_resolution,
            300.0,
        ));
        prev_split = sp;
    }
    for (i, c) in cascades.iter().enumerate() {
        g.shadow_views.set(i, &c.view_proj.to_cols_array_2d());
    }
    cascades
}

/// World position of point light `i` at `t`, following its (possibly floating) parent.
fn light_position(scene: &Scene, i: usize, t: f32, worlds: &[Mat4]) -> Vec3 {
    let l = &scene.point_lights[i];
    let m = l.animation.apply(Mat4::from_translation(l.position), t);
    let m = match l.parent {
        Some(p) if p < worlds.len() => worlds[p] * m,
        _ => m,
    };
    m.w_axis.truncate()
}

/// The frame's point lights: frustum-culled, shadow slots to the shadow casters nearest the
/// camera, the slots' cube faces (shadow views 4.. and the point-faces uniform), and the
/// light batches. Returns (lights, slots, batch count).
#[allow(clippy::type_complexity)]
pub fn lights(
    gpu: &Gpu,
    scene: &Scene,
    g: &mut SceneGpu,
    v: &View,
    t: f32,
    worlds: &[Mat4],
    sh: &crate::shadow::ShadowSettings,
) -> (Vec<LightNow>, Vec<(usize, [Mat4; 6])>, usize) {
    let mut lights: Vec<LightNow> = Vec::new();
    let mut casts: Vec<bool> = Vec::new();
    for (i, l) in scene.point_lights.iter().enumerate() {
        let pos = light_position(scene, i, t, worlds);
        if l.intensity <= 0.0 || !v.frustum.intersects_sphere(pos, l.radius) {
            continue;
        }
        lights.push(LightNow {
            pos,
            radius: l.radius,
            color: Vec3::from(l.color) * l.intensity,
            shadow_slot: -1,
        });
        casts.push(l.cast_shadows);
    }
    // Shadow slots go to the shadow-casting lights nearest the camera.
    let mut order: Vec<usize> = (0..lights.len()).collect();
    order.sort_by(|&a, &b| {
        let da = lights[a].pos.distance_squared(v.position);
        let db = lights[b].pos.distance_squared(v.position);
        da.total_cmp(&db)
    });
    let mut face_mats = vec![[[0.0f32; 4]; 4]; 48];
    let mut slots: Vec<(usize, [Mat4; 6])> = Vec::new();
    let max_slots = (sh.max_point_shadows as usize).min(MAX_POINT_SHADOWS);
    for &li in &order {
        if slots.len() >= max_slots {
            break;
        }
        if !casts[li] {
            continue;
        }
        let slot = slots.len();
        let faces = camera::point_faces(lights[li].pos, lights[li].radius);
        for (f, m) in faces.iter().enumerate() {
            face_mats[slot * 6 + f] = m.to_cols_array_2d();
            g.shadow_views.set(4 + slot * 6 + f, &m.to_cols_array_2d());
        }
        lights[li].shadow_slot = slot as i32;
        slots.push((li, faces));
    }
    g.shadow_views.upload(gpu, 4 + slots.len() * 6);
    gpu.queue
        .write_buffer(&g.point_faces_buf, 0, bytemuck::cast_slice(&face_mats));
    let nbatches = lights.len().div_ceil(LIGHTS_PER_PASS).max(1);
    // The main view's batches, then the planar reflection's one (its first
    // REFLECTION_LIGHTS lights) at index `nbatches`.
    for b in 0..=nbatches {
        let mut u = LightBatchUniform::default();
        let (skip, take) = if b < nbatches {
            (b * LIGHTS_PER_PASS, LIGHTS_PER_PASS)
        } else {
            (0, REFLECTION_LIGHTS)
        };
        let chunk = lights.iter().skip(skip).take(take);
        let mut n = 0;
        for (k, l) in chunk.enumerate() {
            u.lights[k] = PointLightGpu {
                pos_radius: [l.pos.x, l.pos.y, l.pos.z, l.radius],
                color_shadow: [l.color.x, l.color.y, l.color.z, l.shadow_slot as f32],
            };
            n += 1;
        }
        u.count = [n, 0, 0, 0];
        g.batches.set(b, &u);
    }
    g.batches.upload(gpu, nbatches + 1);
    (lights, slots, nbatches)
}

/// The frame uniform of the main view.
pub fn frame_uniform(
    scene: &Scene,
    s: &RenderSettings,
    input: &FrameInput,
    (v, sun): (&View, &SunLight),
    cascades: &[Cascade],
    (w, h): (u32, u32),
    water_camera: &crate::frame::WaterCamera,
) -> FrameUniform {
    let medium = s.underwater.medium(&s.water);
    let has_water = if scene.sea.enabled && s.water.enabled {
        1.0
    } else {
        0.0
    };
    let sh = &s.shadows;
    let sky = &s.sky;
    let mut cascade_vp = [[[0.0f32; 4]; 4]; 4];
    let mut cascade_far = [f32::MAX; 4];
    let mut cascade_texel = [0.0f32; 4];
    for (i, c) in cascades.iter().enumerate() {
        cascade_vp[i] = c.view_proj.to_cols_array_2d();
        cascade_far[i] = c.far;
        cascade_texel[i] = c.texel;
    }
    let (p, pp, t) = (v.position, v.prev_position, input.time);
    let (d, c, amb) = (sun.dir, sun.color, sun.ambient);
    FrameUniform {
        view: v.view.to_cols_array_2d(),
        proj: v.proj.to_cols_array_2d(),
        view_proj: v.view_proj.to_cols_array_2d(),
        inv_view_proj: v.view_proj.inverse().to_cols_array_2d(),
        prev_view_proj: v.prev_view_proj.to_cols_array_2d(),
        cascade_view_proj: cascade_vp,
        camera_pos: [p.x, p.y, p.z, t],
        prev_camera_pos: [pp.x, pp.y, pp.z, input.dt],
        sun_dir: [d.x, d.y, d.z, if sun.lit { 1.0 } else { 0.0 }],
        sun_color: [c.x, c.y, c.z, sky.ambient],
        viewport: [w as f32, h as f32, 1.0 / w as f32, 1.0 / h as f32],
        fog: [sky.fog_density, scene.sea.level, v.near, 0.0],
        shadow: [
            sh.cascades as f32,
            sh.pcf_radius,
            sh.bias,
            1.0 / sh.cascade_resolution as f32,
        ],
        cascade_far,
        cascade_texel,
        point_shadow: [1.0 / sh.point_resolution as f32, sh.bias, 0.0, 0.0],
        sky: [sky.rayleigh, sky.mie, 1.0, scene.sun.intensity],
        ambient_up: amb[0].extend(0.0).to_array(),
        ambient_horizon: amb[1].extend(0.0).to_array(),
        ambient_down: amb[2].extend(0.0).to_array(),
        water_extinction: medium.extinction.extend(has_water).to_array(),
        water_inscatter: medium
            .inscatter
            .extend(if water_camera.present {
                water_camera.surface
            } else {
                scene.sea.level
            })
            .to_array(),
        // w: where the camera is (0 clear above, 1 below, 2 at the surface: per pixel).
        water_kd: medium
            .kd
            .extend(
                match (
                    water_camera.present,
                    water_camera.at_surface,
                    water_camera.below,
                ) {
                    (false, _, _) => 0.0,
                    (true, true, _) => 2.0,
                    (true, false, true) => 1.0,
                    (true, false, false) => 0.0,
                },
            )
            .to_array(),
        specular_aa: {
            let a = &s.antialiasing;
            let materials = if a.specular_materials {
                a.specular
            } else {
                0.0
            };
            [materials, a.specular, 0.0, 0.0]
        },
    }
}

/// Skin matrices at `t` and `t − dt`; skinned objects whose bones moved are marked moving,
/// with their motion bound grown by the bones' share.
pub fn skins(
    gpu: &Gpu,
    scene: &Scene,
    g: &SceneGpu,
    states: &mut [DrawState],
    (t, tp): (f32, f32),
) {
    for sk in &g.skinned {
        let dr = &g.drawables[sk.object];
        let o = dr.object.expect("skinned drawables are scene objects");
        let skin = scene.objects[o].skin.expect("skinned");
        let cur = scene.skin_matrices(skin, t);
        let prev = scene.skin_matrices(skin, tp);
        let delta = crate::post::motion_blur::object::skin_delta(&cur, &prev);
        if delta > 0.0 {
            let mesh = &g.meshes[dr.mesh];
            let st = &mut states[sk.object];
            st.moving = true;
            st.motion += crate::post::motion_blur::object::skin_motion_bound(
                delta,
                mesh.center,
                mesh.radius,
                st.radius,
            );
        }
        let pad = |m: Vec<Mat4>| -> Vec<[[f32; 4]; 4]> {
            let mut v: Vec<_> = m.iter().map(|m| m.to_cols_array_2d()).collect();
            v.resize(sk.joint_count, Mat4::IDENTITY.to_cols_array_2d());
            v
        };
        gpu.queue
            .write_buffer(&sk.joints_current, 0, bytemuck::cast_slice(&pad(cur)));
        gpu.queue
            .write_buffer(&sk.joints_previous, 0, bytemuck::cast_slice(&pad(prev)));
    }
}

/// Light counters of the frame.
pub fn count_lights(stats: &mut FrameStats, lights: usize, batches: usize) {
    stats.counter("point_lights_visible", lights as f64);
    stats.counter("light_passes", batches as f64);
}

/// What the prepare step starts from.
pub struct Frame<'a> {
    pub gpu: &'a Gpu,
    pub scene: &'a Scene,
    pub input: &'a FrameInput,
    pub settings: &'a RenderSettings,
    pub frames_rendered: u64,
    pub reference_subframe: bool,
}

/// The prepare step: compute and upload everything the frame's passes read, in data-flow
/// order (the water before the objects that float on it; the frame uniform before the
/// mirrored one), and return the frame context.
pub fn frame<'a>(
    f: &Frame<'a>,
    g: &'a mut SceneGpu,
    effects: &mut Effects,
    targets: &Targets,
    frost: &crate::frozen::FrostGpu,
    stats: &mut FrameStats,
) -> FrameContext<'a> {
    let (gpu, scene, s) = (f.gpu, f.scene, f.settings);
    let size = targets.size;
    let (t, dt) = (f.input.time, f.input.dt);
    let taa = s.antialiasing.mode == crate::post::fxaa::Antialiasing::Taa;
    let jitter = if taa && !f.reference_subframe {
        crate::post::taa::jitter_clip(f.frames_rendered, s.taa.samples, size)
    } else {
        Mat4::IDENTITY
    };
    let view = view(scene, f.input, size, jitter);
    let sun = sun(scene, &s.sky, t);
    let frames = f.frames_rendered;
    if let Some(w) = &mut effects.water {
        // Live water settings (the viewer's panel) first: the bodies simulate on them. A change
        // of simulation or grid needs a new renderer (`WaterSettings::needs_rebuild`) and is
        // left to the caller.
        w.water.set_live_settings(&s.water);
    }
    // The bodies before the wave field: they feel fields of their own (`water::float::wake`),
    // and the drawn field is pushed by the free ones (the dropped crate) where they are.
    super::bodies::prepare(effects, scene, &s.interaction, (t, dt), stats);
    let bodies = &effects.bodies;
    if let Some(w) = &mut effects.water {
        let cam = (view.position, view.forward);
        // The wave field and the decals first: the water's uniform (written by `w.prepare`)
        // carries their windows of this frame, where this frame's steps and draws put them.
        let kinematic = |tau: f32| object_worlds(scene, tau, None);
        let pushing = |tau: f32| bodies.pushing(kinematic(tau), tau);
        let i = &mut w.water.interaction;
        i.prepare(gpu, &s.interaction, scene, &pushing, (t, dt), cam);
        let at = [view.position.x, view.position.z];
        let max = crate::scene::water_decal::MAX_WATER_DECALS;
        let trails =
            crate::water::decals::trails::trails(scene, &kinematic, t, &s.water_decals, max);
        let d = (&scene.water_decals[..], &trails[..]);
        w.water.decals.prepare(gpu, &s.water_decals, d, t, at);
        w.prepare(
            gpu,
            &s.water,
            targets,
            (t, dt),
            frames,
            cam,
            scene.sea.level,
            stats,
        );
        let phase = w.water.shore_phase();
        let cull = crate::water::rollers::Cull {
            frustum: view.frustum,
            sea_level: scene.sea.level,
            // the FFT's height and choppy displacement (`max_height` is the sea state's
            // largest crest), the wave field's rings and wakes, and room to spare
            water_reach: 3.0 * w.water.max_height() + 5.0,
        };
        w.water.rollers.prepare(gpu, &s.rollers, phase, at, &cull);
        let normals = &targets.normal_view;
        w.water
            .prepare_swash(gpu, &s.swash, scene.sea.level, normals);
    }
    let water = effects.water.as_ref();
    let (mut draws, worlds, prev_worlds) = objects(
        gpu,
        scene,
        g,
        water,
        &effects.bodies,
        &view,
        (t, t - dt),
        &s.frost,
    );
    {
        let surfaces = water.map(|w| (w.water.surface_now(), w.water.surface_prev()));
        let o = &s.water.ocean;
        effects.spray.prepare(&super::spray::SprayInputs {
            scene,
            settings: &s.spray,
            wind: (
                o.wind_speed as f32,
                [o.wind_dir[0] as f32, o.wind_dir[1] as f32],
            ),
            water: surfaces
                .as_ref()
                .map(|(a, b)| (a as &dyn seafrost_ocean::WaterSurface, b as _)),
            worlds: &worlds,
            prev_worlds: &prev_worlds,
            impacts: effects.bodies.impacts(),
            camera: view.position,
            frame: frames,
            dt,
        });
    }
    let cascades = cascades(g, &view, &sun, &s.shadows);
    let (lights, shadow_slots, light_batches) =
        lights(gpu, scene, g, &view, t, &worlds, &s.shadows);
    count_lights(stats, lights.len(), light_batches);
    let water_camera = match (&effects.water, s.underwater.enabled) {
        (Some(w), true) => crate::water::underwater::water_camera(
            &w.water.surface_now(),
            scene.sea.level,
            &view,
            t,
            &mut effects.last_below,
        ),
        _ => crate::frame::WaterCamera::default(),
    };
    let fu = frame_uniform(
        scene,
        s,
        f.input,
        (&view, &sun),
        &cascades,
        size,
        &water_camera,
    );
    gpu.queue
        .write_buffer(&g.frame_buf, 0, bytemuck::bytes_of(&fu));
    let level = scene.sea.level;
    let mirror = effects
        .water
        .as_mut()
        .and_then(|w| w.mirror(gpu, &fu, &view, level, (t, dt), frames));
    frost.write(gpu, &s.frost);
    skins(gpu, scene, g, &mut draws, (t, t - dt));
    effects.look = if f.reference_subframe {
        None
    } else {
        s.grade.effective(scene.sun.hour_at(t))
    };
    if let Some(w) = &mut effects.water {
        w.begin_frame();
    }
    FrameContext {
        gpu,
        scene,
        input: *f.input,
        size,
        frames_rendered: frames,
        view,
        sun,
        draws,
        cascades,
        lights,
        shadow_slots,
        light_batches,
        mirror,
        water_camera,
        reference_subframe: f.reference_subframe,
        gpu_scene: g,
    }
}

/// The context of the display part alone (the `--motion-reference` mean): the camera, the
/// sun and this frame's look, no draws; nothing is stepped or uploaded.
pub fn display<'a>(
    f: &Frame<'a>,
    g: &'a SceneGpu,
    effects: &mut Effects,
    size: (u32, u32),
) -> FrameContext<'a> {
    let t = f.input.time;
    let s = f.settings;
    effects.look = s.grade.effective(f.scene.sun.hour_at(t));
    FrameContext {
        gpu: f.gpu,
        scene: f.scene,
        input: *f.input,
        size,
        frames_rendered: f.frames_rendered,
        view: view(f.scene, f.input, size, Mat4::IDENTITY),
        sun: sun(f.scene, &s.sky, t),
        draws: Vec::new(),
        cascades: Vec::new(),
        lights: Vec::new(),
        shadow_slots: Vec::new(),
        light_batches: 1,
        mirror: None,
        water_camera: crate::frame::WaterCamera::default(),
        reference_subframe: false,
        gpu_scene: g,
    }
}
