//! Building a description into a scene: procedural meshes and textures generated, glTF files
//! imported, names resolved to indices, every value range-checked.

use super::check::*;
use super::*;
use crate::limits::{FileKind, read_file};
use crate::scene::procedural;
use crate::scene::{
    Camera, CameraKey, CameraPath, Material, MeshData, Object, PointLight, Scene, SceneError, Sea,
    Sun, TextureData, Transform,
};
use glam::Vec3;

/// Build one mesh description (a shape or parts) into mesh data.
pub fn build_mesh(d: &MeshDesc, path: &str) -> Result<MeshData, DescError> {
    let shapes = [
        d.cuboid.is_some(),
        d.plane.is_some(),
        d.sphere.is_some(),
        d.cylinder.is_some(),
        d.rock.is_some(),
        d.palm_trunk.is_some(),
        d.palm_fronds.is_some(),
        d.hull.is_some(),
        !d.parts.is_empty(),
    ]
    .iter()
    .filter(|&&b| b)
    .count();
    if shapes != 1 {
        return Err(derr(
            path,
            format!(
                "a mesh needs exactly one of box, plane, sphere, cylinder, rock, palm_trunk, palm_fronds, hull or parts (found {shapes})"
            ),
        ));
    }
    let name = d.name.as_str();
    let mut m = if let Some(b) = &d.cuboid {
        for (i, v) in b.size.iter().enumerate() {
            positive(&format!("{path}.box"), &format!("size[{i}]"), *v)
                .map_err(|e| derr(format!("{path}.box.size"), e.message))?;
        }
        MeshData::cuboid(name, Vec3::from(b.size) * 0.5)
    } else if let Some(p) = &d.plane {
        let q = format!("{path}.plane");
        positive(&q, "size", p.size)?;
        count_range(&q, "subdivisions", p.subdivisions, 1, 512)?;
        MeshData::plane(name, p.size, p.subdivisions)
    } else if let Some(s) = &d.sphere {
        let q = format!("{path}.sphere");
        positive(&q, "radius", s.radius)?;
        count_range(&q, "segments", s.segments, 3, 256)?;
        count_range(&q, "rings", s.rings, 2, 256)?;
        MeshData::sphere(name, s.radius, s.segments, s.rings)
    } else if let Some(c) = &d.cylinder {
        let q = format!("{path}.cylinder");
        positive(&q, "radius", c.radius)?;
        positive(&q, "height", c.height)?;
        count_range(&q, "segments", c.segments, 3, 256)?;
        match c.top_radius {
            Some(t) => {
                in_range(&q, "top_radius", t, 0.0, 1e4)?;
                procedural::frustum(name, c.radius, t, c.height, c.segments)
            }
            None => MeshData::cylinder(name, c.radius, c.height, c.segments),
        }
    } else if let Some(r) = &d.rock {
        let q = format!("{path}.rock");
        positive(&q, "radius", r.radius)?;
        count_range(&q, "subdivisions", r.subdivisions, 0, 5)?;
        in_range(&q, "roughness", r.roughness, 0.0, 1.0)?;
        in_range(&q, "flatten", r.flatten, 0.0, 0.95)?;
        for v in r.stretch {
            if !(v.is_finite() && v > 0.0) {
                return Err(derr(format!("{q}.stretch"), "stretch must be > 0"));
            }
        }
        procedural::rock(name, r)
    } else if let Some(t) = &d.palm_trunk {
        let q = format!("{path}.palm_trunk");
        positive(&q, "height", t.height)?;
        positive(&q, "radius", t.radius)?;
        in_range(&q, "bend", t.bend, -1e3, 1e3)?;
        count_range(&q, "segments", t.segments, 3, 64)?;
        count_range(&q, "rings", t.rings, 2, 128)?;
        procedural::palm_trunk(name, t)
    } else if let Some(f) = &d.palm_fronds {
        let q = format!("{path}.palm_fronds");
        count_range(&q, "count", f.count, 1, 64)?;
        positive(&q, "length", f.length)?;
        in_range(&q, "droop", f.droop, 0.0, 4.0)?;
        count_range(&q, "leaflets", f.leaflets, 2, 64)?;
        procedural::palm_fronds(name, f)
    } else if let Some(h) = &d.hull {
        let q = format!("{path}.hull");
        positive(&q, "length", h.length)?;
        positive(&q, "beam", h.beam)?;
        positive(&q, "depth", h.depth)?;
        procedural::hull(name, h)
    } else {
        let mut all = MeshData {
            name: name.into(),
            ..Default::default()
        };
        for (i, p) in d.parts.iter().enumerate() {
            let q = format!("{path}.parts.{i}");
            let part = build_mesh(p, &q)?;
            // Each part is bounded; the whole is checked as it grows, so that many large
            // parts are refused before they are all built.
            crate::limits::check_geometry(
                (all.positions.len() + part.positions.len()) as u64,
                (all.indices.len() + part.indices.len()) as u64,
                (0, 0),
            )
            .map_err(|e| derr(&q, format!("the mesh so far: {e}")))?;
            all.append(&part);
        }
        all
    };
    let t = transform(path, &d.translation, &d.rotation_deg, &d.rotation, &d.scale)?;
    if t != Transform::default() {
        m.transform(t.matrix());
    }
    m.name = name.into();
    Ok(m)
}

/// Refuse a mesh that would take the scene past [`crate::limits::check_geometry`]'s budget.
fn within_budget(s: &Scene, m: &MeshData, path: &str) -> Result<(), DescError> {
    let (v, i) = (m.positions.len() as u64, m.indices.len() as u64);
    crate::limits::check_geometry(v, i, s.geometry_totals()).map_err(|e| derr(path, e))
}

/// Build a scene description into a scene and its render settings. Errors carry the dotted
/// path of the bad value.
pub fn build_scene(f: &SceneFile, assets: Assets) -> Result<Loaded, DescError> {
    if let Some(v) = f.version
        && v != FORMAT_VERSION
    {
        return Err(derr(
            "version",
            format!("version = {v} is not supported (this build reads version {FORMAT_VERSION})"),
        ));
    }
    let looks = grade(&f.grade, &assets)?;
    let mut s = Scene {
        name: f.name.clone(),
        ..Default::default()
    };
    let mut tex_names = Names::new("texture");
    let mut mesh_names = Names::new("mesh");
    let mut mat_names = Names::new("material");
    let mut obj_names = Names::new("object");

    for (i, t) in f.textures.iter().enumerate() {
        let p = format!("textures.{i}");
        if t.name.is_empty() {
            return Err(derr(&p, "a texture needs a name"));
        }
        let data = match (&t.procedural, &t.path) {
            (Some(kind), None) => {
                count_range(&p, "size", t.size, 4, 1024)?;
                let mut d = procedural::texture(&t.name, *kind, t.size, t.seed);
                if let Some(srgb) = t.srgb {
                    d.srgb = srgb;
                }
                d
            }
            (None, Some(file)) => {
                let bytes = match assets {
                    Assets::Dir(dir) => dir
                        .read(file, FileKind::Texture)
                        .map_err(|e| derr(format!("{p}.path"), e))?,
                    Assets::Embedded => embedded_asset(file.rsplit('/').next().unwrap_or(file))
                        .ok_or_else(|| {
                            derr(
                                format!("{p}.path"),
                                format!("'{file}' is not an embedded asset"),
                            )
                        })?
                        .to_vec(),
                };
                let img = crate::limits::decode_texture(&bytes).map_err(|e| {
                    derr(format!("{p}.path"), format!("cannot decode '{file}': {e}"))
                })?;
                let (w, h) = img.dimensions();
                TextureData {
                    name: t.name.clone(),
                    width: w,
                    height: h,
                    rgba8: img.into_raw(),
                    srgb: t.srgb.unwrap_or(true),
                }
            }
            _ => {
                return Err(derr(
                    &p,
                    "a texture needs exactly one of `procedural` or `path`",
                ));
            }
        };
        tex_names.add(&t.name, s.textures.len(), &p)?;
        s.textures.push(data);
    }

    for (i, tp) in f.terrain.iter().enumerate() {
        let p = format!("terrain.{i}");
        if tp.name.is_empty() {
            return Err(derr(&p, "a terrain needs a name"));
        }
        tp.validate()
            .map_err(|(field, msg)| derr(format!("{p}.{field}"), msg))?;
        let (c, n) = tp.textures();
        tex_names.add(&c.name.clone(), s.textures.len(), &p)?;
        s.textures.push(c);
        tex_names.add(&n.name.clone(), s.textures.len(), &p)?;
        s.textures.push(n);
        for m in tp.meshes().into_iter().chain(tp.reflection_mesh()) {
            within_budget(&s, &m, &p)?;
            mesh_names.add(&m.name.clone(), s.meshes.len(), &p)?;
            s.meshes.push(m);
        }
        s.terrains.push(tp.clone());
    }

    for (i, m) in f.meshes.iter().enumerate() {
        let p = format!("meshes.{i}");
        if m.name.is_empty() {
            return Err(derr(&p, "a mesh needs a name"));
        }
        let md = build_mesh(m, &p)?;
        within_budget(&s, &md, &p)?;
        mesh_names.add(&m.name, s.meshes.len(), &p)?;
        s.meshes.push(md);
    }

    for (i, m) in f.materials.iter().enumerate() {
        let p = format!("materials.{i}");
        if m.name.is_empty() {
            return Err(derr(&p, "a material needs a name"));
        }
        if !(m.base_color.len() == 3 || m.base_color.len() == 4) {
            return Err(derr(
                format!("{p}.base_color"),
                format!(
                    "base_color needs 3 or 4 numbers, not {}",
                    m.base_color.len()
                ),
            ));
        }
        color(&p, "base_color", &m.base_color, 1.0)?;
        color(&p, "emissive", &m.emissive, 1e6)?;
        in_range(&p, "roughness", m.roughness, 0.0, 1.0)?;
        in_range(&p, "metallic", m.metallic, 0.0, 1.0)?;
        in_range(&p, "f0", m.f0, 0.0, 1.0)?;
        in_range(&p, "translucency", m.translucency, 0.0, 1.0)?;
        in_range(&p, "wrap", m.wrap, 0.0, 1.0)?;
        in_range(&p, "normal_scale", m.normal_scale, 0.0, 10.0)?;
        in_range(&p, "frozen", m.frozen, 0.0, 1.0)?;
        in_range(&p, "opacity", m.opacity, 0.0, 1.0)?;
        in_range(&p, "alpha_cutoff", m.alpha_cutoff, 0.0, 1.0)?;
        let tex = |r: &Option<Ref>, key: &str| -> Result<Option<usize>, DescError> {
            r.as_ref()
                .map(|r| tex_names.resolve(r, &format!("{p}.{key}")))
                .transpose()
        };
        let mut bc = [1.0; 4];
        bc[..m.base_color.len()].copy_from_slice(&m.base_color);
        let mat = Material {
            name: m.name.clone(),
            model: m.model,
            base_color: bc,
            base_color_texture: tex(&m.base_color_texture, "base_color_texture")?,
            normal_texture: tex(&m.normal_texture, "normal_texture")?,
            normal_scale: m.normal_scale,
            roughness: m.roughness.max(0.02),
            metallic: m.metallic,
            f0: m.f0,
            translucency: m.translucency,
            wrap: m.wrap,
            emissive: m.emissive,
            double_sided: m.double_sided,
            frozen: m.frozen,
            blend: m.blend,
            opacity: m.opacity,
            alpha_cutoff: m.alpha_cutoff,
        };
        mat_names.add(&m.name, s.materials.len(), &p)?;
        s.materials.push(mat);
    }

    for (i, o) in f.objects.iter().enumerate() {
        let p = format!("objects.{i}");
        if o.name.is_empty() {
            return Err(derr(&p, "an object needs a name"));
        }
        let mesh = mesh_names.resolve(&o.mesh, &format!("{p}.mesh"))?;
        let material = mat_names.resolve(&o.material, &format!("{p}.material"))?;
        let parent = match &o.parent {
            Some(r) => {
                let later = match r {
                    Ref::Name(n) => f.objects[i..]
                        .iter()
                        .position(|x| &x.name == n)
                        .map(|k| k + i),
                    Ref::Index(k) => (*k >= s.objects.len()
                        && *k < s.objects.len() + f.objects.len() - i)
                        .then_some(*k),
                };
                if let Some(k) = later {
                    return Err(derr(
                        format!("{p}.parent"),
                        format!("the parent (objects.{k}) must come before the child in the file"),
                    ));
                }
                let pi = obj_names.resolve(r, &format!("{p}.parent"))?;
                if pi >= s.objects.len() {
                    return Err(derr(
                        format!("{p}.parent"),
                        "the parent must come before the child",
                    ));
                }
                Some(pi)
            }
            None => None,
        };
        let obj = Object {
            name: o.name.clone(),
            mesh,
            material,
            transform: transform(&p, &o.translation, &o.rotation_deg, &o.rotation, &o.scale)?,
            animation: animation(&p, &o.animation)?,
            skin: None,
            cast_shadows: o.cast_shadows,
            first_person: o.first_person,
            parent,
            frost: frost(&p, &o.frost)?,
            floating: floating(&p, &o.floating)?,
            in_reflection: o.in_reflection,
        };
        obj_names.add(&o.name, s.objects.len(), &p)?;
        s.objects.push(obj);
    }

    for (i, g) in f.gltf.iter().enumerate() {
        let p = format!("gltf.{i}");
        let root = transform(&p, &g.translation, &g.rotation_deg, &g.rotation, &g.scale)?;
        let file_name = g
            .path
            .rsplit(['/', '\\'])
            .next()
            .unwrap_or(&g.path)
            .to_string();
        let stem = g.name.clone().unwrap_or_else(|| {
            file_name
                .rsplit_once('.')
                .map(|(a, _)| a.to_string())
                .unwrap_or(file_name.clone())
        });
        let parent = match &g.parent {
            Some(r) => Some(obj_names.resolve(r, &format!("{p}.parent"))?),
            None => None,
        };
        let result = match assets {
            Assets::Dir(dir) => match dir.resolve(&g.path) {
                Ok(full) => match read_file(&full, FileKind::Gltf) {
                    Ok(bytes) => crate::scene::gltf_import::import_gltf_slice(
                        &bytes,
                        &g.path,
                        &stem,
                        Some(&dir.at(full.parent().unwrap_or(&dir.dir))),
                        &mut s,
                        root,
                    ),
                    Err(e) => Err(SceneError::Gltf {
                        path: g.path.clone(),
                        message: format!("cannot read '{}': {e}", full.display()),
                    }),
                },
                Err(message) => Err(SceneError::Gltf {
                    path: g.path.clone(),
                    message,
                }),
            },
            Assets::Embedded => match embedded_asset(&file_name) {
                Some(bytes) => crate::scene::gltf_import::import_gltf_slice(
                    bytes, &g.path, &stem, None, &mut s, root,
                ),
                None => Err(SceneError::Gltf {
                    path: g.path.clone(),
                    message: "not an embedded asset".into(),
                }),
            },
        };
        let added =
            result.map_err(|e| derr(format!("{p}.path"), format!("glTF import failed: {e}")))?;
        let gltf_frost = frost(&p, &g.frost)?;
        for &oi in &added {
            let o = &mut s.objects[oi];
            o.cast_shadows = g.cast_shadows;
            if g.frost.is_some() {
                o.frost = gltf_frost;
            }
            if o.parent.is_none() {
                o.parent = parent;
            }
            // Imported names may repeat (several primitives per node): the first one wins.
            obj_names.map.entry(o.name.clone()).or_insert(oi);
        }
        obj_names.count = s.objects.len();
    }

    for (i, l) in f.lights.iter().enumerate() {
        let p = format!("lights.{i}");
        coordinate(&p, "position", &l.position)?;
        color(&p, "color", &l.color, 1e3)?;
        in_range(&p, "intensity", l.intensity, 0.0, 1e9)?;
        positive(&p, "radius", l.radius)?;
        in_range(&p, "radius", l.radius, 0.0, 1e5)?;
        let parent = l
            .parent
            .as_ref()
            .map(|r| obj_names.resolve(r, &format!("{p}.parent")))
            .transpose()?;
        s.point_lights.push(PointLight {
            name: l.name.clone(),
            position: Vec3::from(l.position),
            color: l.color,
            intensity: l.intensity,
            radius: l.radius,
            cast_shadows: l.cast_shadows,
            animation: animation(&p, &l.animation)?,
            parent,
        });
    }

    emitters(f, &mut s)?;
    water_decals(f, &mut s)?;

    if let Some(sun) = &f.sun {
        s.sun = Sun {
            time_of_day: sun.time_of_day,
            hours_per_second: sun.hours_per_second,
            azimuth_deg: sun.azimuth_deg,
            max_elevation_deg: sun.max_elevation_deg,
            intensity: sun.intensity,
        };
        by_schema("sun", &s.sun)?;
    }
    if let Some(c) = &f.camera {
        let p = "camera";
        let optics = Camera {
            fov_y_deg: c.fov_y_deg,
            near: c.near,
            far: c.far,
            fps: c.fps.unwrap_or(Camera::default().fps),
            ..Default::default()
        };
        by_schema(p, &optics)?;
        if !(c.far.is_finite() && c.far > c.near) {
            return Err(derr(
                "camera.far",
                format!("far = {} must be greater than near = {}", c.far, c.near),
            ));
        }
        positive(p, "duration", c.duration)?;
        if c.keys.is_empty() {
            return Err(derr("camera.keys", "the camera needs at least one key"));
        }
        for (i, k) in c.keys.iter().enumerate() {
            let kp = format!("camera.keys.{i}");
            coordinate(&kp, "position", &k.position)?;
            coordinate(&kp, "target", &k.target)?;
            if Vec3::from(k.position).distance(Vec3::from(k.target)) < 1e-4 {
                return Err(derr(kp, "position and target must differ"));
            }
        }
        s.camera = Camera {
            fov_y_deg: c.fov_y_deg,
            near: c.near,
            far: c.far,
            fps: optics.fps,
            path: CameraPath {
                keys: c
                    .keys
                    .iter()
                    .map(|k| CameraKey {
                        position: k.position.into(),
                        target: k.target.into(),
                    })
                    .collect(),
                duration: c.duration,
            },
        };
    }
    if let Some(sea) = &f.sea {
        coordinate("sea", "level", &[sea.level])?;
        color("sea", "color", &sea.color, 1.0)?;
        s.sea = Sea {
            enabled: sea.enabled,
            level: sea.level,
            color: sea.color,
        };
    }
    let mut settings = RenderSettings::default();
    if let Some(r) = &f.render {
        // Messages start with the setting's name (`water.reflection_scale = 3 is ...`,
        // `water.detail_layers[2].scale = ...`, `water.ocean.fetch: ...`): its dotted path
        // under `render`, with indices as path segments, locates the line.
        let at_key = |msg: String| {
            let key = msg
                .split_whitespace()
                .next()
                .unwrap_or("")
                .trim_end_matches(':')
                .replace('[', ".")
                .replace(']', "");
            derr(format!("render.{key}"), msg)
        };
        settings = r.try_apply().map_err(at_key)?;
        settings.validate().map_err(at_key)?;
    }
    settings.grade.looks = looks;
    s.validate().map_err(|e| derr("", e.to_string()))?;
    Ok(Loaded { scene: s, settings })
}

/// `[[emitters]]`: each over the defaults, range-checked by its schema (`emitters.N.KEY`),
/// then the limits of the particle system: at most [`MAX_EMITTERS`] emitters and
/// [`MAX_PARTICLES`] slots in all.
fn emitters(f: &SceneFile, s: &mut Scene) -> Result<(), DescError> {
    use crate::scene::emitter::{MAX_EMITTERS, MAX_PARTICLES};
    if f.emitters.len() > MAX_EMITTERS {
        return Err(derr(
            format!("emitters.{MAX_EMITTERS}"),
            format!(
                "{} emitters; a scene has at most {MAX_EMITTERS}",
                f.emitters.len()
            ),
        ));
    }
    let mut total = 0u64;
    for (i, d) in f.emitters.iter().enumerate() {
        let p = format!("emitters.{i}");
        let mut e = crate::scene::Emitter::default();
        d.apply(&mut e);
        // `emitters.0.size[1]` names an element: locate it as the path `emitters.0.size.1`
        by_schema(&p, &e).map_err(|mut err| {
            err.path = err.path.replace('[', ".").replace(']', "");
            err
        })?;
        total += e.capacity() as u64;
        if total > MAX_PARTICLES as u64 {
            return Err(derr(
                format!("{p}.rate"),
                format!(
                    "rate × lifetime needs {} particles here, {total} with the emitters before; \
                     the scene may have at most {MAX_PARTICLES}",
                    e.capacity()
                ),
            ));
        }
        s.emitters.push(e);
    }
    Ok(())
}

/// `[[water_decals]]`: each over the defaults, range-checked by its schema
/// (`water_decals.N.KEY`), at most [`MAX_WATER_DECALS`](crate::scene::water_decal::MAX_WATER_DECALS).
fn water_decals(f: &SceneFile, s: &mut Scene) -> Result<(), DescError> {
    use crate::scene::water_decal::MAX_WATER_DECALS;
    if f.water_decals.len() > MAX_WATER_DECALS {
        return Err(derr(
            format!("water_decals.{MAX_WATER_DECALS}"),
            format!(
                "{} water decals; a scene has at most {MAX_WATER_DECALS}",
                f.water_decals.len()
            ),
        ));
    }
    for (i, d) in f.water_decals.iter().enumerate() {
        let p = format!("water_decals.{i}");
        let mut w = crate::scene::WaterDecal::default();
        d.apply(&mut w);
        by_schema(&p, &w).map_err(|mut err| {
            err.path = err.path.replace('[', ".").replace(']', "");
            err
        })?;
        s.water_decals.push(w);
    }
    Ok(())
}
