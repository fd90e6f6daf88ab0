//! glTF import: the project's flag, hand-made documents (hierarchy, missing normals and
//! tangents, external buffers, data URIs, skeletons under a transformed parent), and broken
//! files that must fail cleanly.

use glam::{Mat4, Quat, Vec3};
use seafrost::limits::PathPolicy;
use seafrost::scene::gltf_export::{
    FLAG_JOINTS, FLAG_PERIOD, GlbAnimation, GlbChannel, GlbDocument, GlbMaterial, GlbMesh, GlbNode,
    GlbSkin, flag_glb, png_rgba8, write_glb,
};
use seafrost::scene::gltf_import::{import_gltf, import_gltf_slice};
use seafrost::scene::{Blend, ChannelValues, MeshData, Scene, SceneError, Transform};
use std::path::PathBuf;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("seafrost-scene-gltf-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn import(bytes: &[u8]) -> Result<(Scene, Vec<usize>), SceneError> {
    let mut s = Scene::default();
    let added = import_gltf_slice(bytes, "test.glb", "t", None, &mut s, Transform::default())?;
    Ok((s, added))
}

#[test]
fn flag_imports_as_a_skinned_animated_object() {
    let (s, added) = import(&flag_glb()).unwrap();
    s.validate().unwrap();
    assert_eq!(added.len(), 1);
    let o = &s.objects[added[0]];
    assert_eq!(o.name, "t/flag");
    let skin = &s.skins[o.skin.unwrap()];
    assert_eq!(skin.joints.len(), FLAG_JOINTS);
    for (i, j) in skin.joints.iter().enumerate() {
        assert_eq!(
            j.parent,
            if i == 0 { None } else { Some(i - 1) },
            "joint {i}"
        );
    }
    let anim = skin.animation.as_ref().unwrap();
    assert_eq!(anim.channels.len(), FLAG_JOINTS);
    assert!((anim.duration - FLAG_PERIOD).abs() < 1e-6);
    let m = &s.materials[o.material];
    assert!(m.double_sided);
    let t = &s.textures[m.base_color_texture.unwrap()];
    assert!(t.srgb);
    assert_eq!((t.width, t.height), (64, 40));
    let mesh = &s.meshes[o.mesh];
    assert!(mesh.joints.is_some() && mesh.weights.is_some());
    // The bind pose is the rest pose: joint matrices are identity without animation.
    let mut still = skin.clone();
    still.animation = None;
    for m in seafrost::scene::animation::skin_matrices(&still, 0.0) {
        assert!(m.abs_diff_eq(Mat4::IDENTITY, 1e-5), "{m}");
    }
    // It waves, and loops.
    let a = s.skin_matrices(0, 0.0);
    let b = s.skin_matrices(0, 0.5);
    let c = s.skin_matrices(0, FLAG_PERIOD);
    assert!(a.iter().zip(&b).any(|(x, y)| !x.abs_diff_eq(*y, 1e-3)));
    assert!(a.iter().zip(&c).all(|(x, y)| x.abs_diff_eq(*y, 1e-4)));
}

fn quad(name: &str) -> MeshData {
    let mut m = MeshData::plane(name, 2.0, 2);
    m.compute_tangents();
    m
}

#[test]
fn node_hierarchy_is_baked_into_transforms() {
    let mut parent = GlbNode::new("parent");
    parent.translation = Vec3::new(1.0, 2.0, 3.0);
    parent.rotation = Quat::from_rotation_y(0.5);
    parent.scale = Vec3::splat(2.0);
    parent.children = vec![1];
    let mut child = GlbNode::new("child");
    child.translation = Vec3::new(0.0, 1.0, 0.0);
    child.mesh = Some(0);
    let (nw, nh) = (4, 4);
    let normal_px: Vec<u8> = (0..nw * nh).flat_map(|_| [128u8, 128, 255, 255]).collect();
    let doc = GlbDocument {
        meshes: vec![GlbMesh {
            mesh: quad("q"),
            material: Some(0),
        }],
        materials: vec![GlbMaterial {
            name: "painted".into(),
            base_color: [0.5, 0.25, 0.125, 1.0],
            normal_png: Some(png_rgba8(nw, nh, &normal_px)),
            normal_scale: 0.5,
            metallic: 0.25,
            roughness: 0.75,
            emissive: [1.0, 2.0, 3.0],
            ..Default::default()
        }],
        nodes: vec![parent, child],
        roots: vec![0],
        ..Default::default()
    };
    let mut s = Scene::default();
    let root = Transform::from_translation(Vec3::new(10.0, 0.0, 0.0));
    let added = import_gltf_slice(&write_glb(&doc), "h.glb", "h", None, &mut s, root).unwrap();
    assert_eq!(added.len(), 1);
    let o = &s.objects[added[0]];
    let want = root.matrix()
        * Mat4::from_scale_rotation_translation(
            Vec3::splat(2.0),
            Quat::from_rotation_y(0.5),
            Vec3::new(1.0, 2.0, 3.0),
        )
        * Mat4::from_translation(Vec3::Y);
    assert!(
        o.transform.matrix().abs_diff_eq(want, 1e-4),
        "{} vs {want}",
        o.transform.matrix()
    );
    let m = &s.materials[o.material];
    assert_eq!(m.name, "h/painted");
    assert_eq!(m.base_color, [0.5, 0.25, 0.125, 1.0]);
    assert_eq!((m.metallic, m.roughness, m.normal_scale), (0.25, 0.75, 0.5));
    assert_eq!(m.emissive, [1.0, 2.0, 3.0]);
    assert!(!s.textures[m.normal_texture.unwrap()].srgb);
    assert!(m.base_color_texture.is_none());
}

#[test]
fn skeleton_under_a_transformed_parent_keeps_its_placement() {
    // armature (scaled, moved) → joint0 → joint1; a skinned quad bound at the world bind pose.
    let arm = Mat4::from_scale_rotation_translation(
        Vec3::splat(2.0),
        Quat::from_rotation_x(0.3),
        Vec3::new(0.0, 1.0, 0.0),
    );
    let mut armature = GlbNode::new("Armature");
    let (s, r, t) = arm.to_scale_rotation_translation();
    armature.scale = s;
    armature.rotation = r;
    armature.translation = t;
    armature.children = vec![2];
    let mut mesh_node = GlbNode::new("skinned");
    mesh_node.mesh = Some(0);
    mesh_node.skin = Some(0);
    let mut j0 = GlbNode::new("j0");
    j0.children = vec![3];
    let mut j1 = GlbNode::new("j1");
    j1.translation = Vec3::new(0.5, 0.0, 0.0);
    let g0 = arm;
    let g1 = arm * Mat4::from_translation(Vec3::new(0.5, 0.0, 0.0));
    let mut m = quad("sk");
    m.joints = Some(vec![[0, 1, 0, 0]; m.positions.len()]);
    m.weights = Some(vec![[0.5, 0.5, 0.0, 0.0]; m.positions.len()]);
    let doc = GlbDocument {
        meshes: vec![GlbMesh {
            mesh: m,
            material: None,
        }],
        nodes: vec![mesh_node, armature, j0, j1],
        roots: vec![0, 1],
        // Joint order deliberately child first: the importer must reorder.
        skins: vec![GlbSkin {
            name: "rig".into(),
            joints: vec![3, 2],
            inverse_bind: vec![g1.inverse(), g0.inverse()],
        }],
        animations: vec![GlbAnimation {
            name: "bend".into(),
            channels: vec![GlbChannel {
                node: 3,
                times: vec![0.0, 1.0],
                values: ChannelValues::Rotation(vec![Quat::IDENTITY, Quat::from_rotation_z(1.0)]),
                interpolation: "STEP",
            }],
        }],
        ..Default::default()
    };
    let (s, added) = import(&write_glb(&doc)).unwrap();
    s.validate().unwrap();
    let o = &s.objects[added[0]];
    let skin = &s.skins[o.skin.unwrap()];
    // Armature as an extra root, then j0, then j1: parents first.
    assert_eq!(skin.joints.len(), 3);
    for (i, j) in skin.joints.iter().enumerate() {
        assert!(
            j.parent.is_none_or(|p| p < i),
            "joint {i} '{}' before its parent",
            j.name
        );
    }
    let mut rest = skin.clone();
    rest.animation = None;
    // JOINTS_0 was remapped: vertices use our indices of j1 and j0.
    let mesh = &s.meshes[o.mesh];
    let j = mesh.joints.as_ref().unwrap()[0];
    let bind = seafrost::scene::animation::skin_matrices(&rest, 0.0);
    for k in [j[0], j[1]] {
        let m = bind[k as usize];
        assert!(
            m.abs_diff_eq(Mat4::IDENTITY, 1e-4),
            "bind pose should give identity, got {m}"
        );
    }
    assert_eq!(skin.joints[j[0] as usize].name, "j1");
    assert_eq!(skin.joints[j[1] as usize].name, "j0");
    // STEP: holds the first value until just before t = 1.
    let a = s.skin_matrices(0, 0.0);
    let b = s.skin_matrices(0, 0.99);
    assert!(a.iter().zip(&b).all(|(x, y)| x.abs_diff_eq(*y, 1e-5)));
}

fn b64(data: &[u8]) -> String {
    const A: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in data.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// A .gltf (JSON) triangle with only POSITION, no indices, in the given buffer URI.
fn triangle_gltf(uri: &str, position_type: &str, count: usize) -> String {
    let bounds = if position_type == "VEC2" {
        r#""min":[0,-1],"max":[1,0]"#
    } else {
        r#""min":[0,0,-1],"max":[1,0,0]"#
    };
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],
        "nodes":[{{"mesh":0,"name":"tri"}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}}}}]}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":{count},"type":"{position_type}",{bounds}}}],
        "bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":36}}],
        "buffers":[{{"byteLength":36,"uri":"{uri}"}}]}}"#
    )
}

fn triangle_bytes() -> Vec<u8> {
    [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect()
}

#[test]
fn gltf_json_with_external_and_embedded_buffers() {
    let dir = temp_dir("json");
    std::fs::write(dir.join("tri.bin"), triangle_bytes()).unwrap();
    std::fs::write(dir.join("tri.gltf"), triangle_gltf("tri.bin", "VEC3", 3)).unwrap();
    let mut s = Scene::default();
    let added = import_gltf(
        &dir.join("tri.gltf"),
        &mut s,
        Transform::default(),
        PathPolicy::Confined,
    )
    .unwrap();
    assert_eq!(added.len(), 1);
    let m = &s.meshes[s.objects[added[0]].mesh];
    assert_eq!(m.indices, vec![0, 1, 2]);
    // Normals were generated (the triangle faces +y) and tangents too.
    for n in &m.normals {
        assert!((n[1] - 1.0).abs() < 1e-5, "{n:?}");
    }
    assert_eq!(m.tangents.len(), 3);
    s.validate().unwrap();

    let uri = format!(
        "data:application/octet-stream;base64,{}",
        b64(&triangle_bytes())
    );
    let (s, _) = import(triangle_gltf(&uri, "VEC3", 3).as_bytes()).unwrap();
    s.validate().unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

fn expect_gltf_error(r: Result<(Scene, Vec<usize>), SceneError>, word: &str) {
    match r {
        Err(SceneError::Gltf { path, message }) => {
            // The file's name, with the line and column in its JSON where one is known.
            assert!(
                path == "test.glb" || path.starts_with("test.glb:"),
                "{path}"
            );
            assert!(message.contains(word), "{message:?} lacks {word:?}");
        }
        other => panic!(
            "expected a glTF error, got {:?}",
            other.map(|(s, a)| (s.objects.len(), a))
        ),
    }
}

#[test]
fn broken_files_fail_cleanly() {
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        b64(&triangle_bytes())
    );
    // The gltf crate's validation rejects a mistyped POSITION itself...
    expect_gltf_error(
        import(triangle_gltf(&uri, "VEC2", 3).as_bytes()),
        "POSITION",
    );
    // ...but not a mistyped NORMAL, which its reader would assert on: we check it first.
    let bad_normal = triangle_gltf(&uri, "VEC3", 3)
        .replace(r#""POSITION":0"#, r#""POSITION":0,"NORMAL":1"#)
        .replace(
            r#"}],
        "bufferViews""#,
            r#"},{"bufferView":0,"componentType":5126,"count":3,"type":"VEC2"}],
        "bufferViews""#,
        );
    assert!(
        bad_normal.contains(r#""NORMAL":1"#) && bad_normal.matches("componentType").count() == 2
    );
    expect_gltf_error(import(bad_normal.as_bytes()), "expected");
    // An accessor longer than its buffer view.
    expect_gltf_error(
        import(triangle_gltf(&uri, "VEC3", 30).as_bytes()),
        "past the end",
    );
    // External file with no folder to look in.
    expect_gltf_error(
        import(triangle_gltf("tri.bin", "VEC3", 3).as_bytes()),
        "tri.bin",
    );
    // Random bytes and empty input.
    let noise: Vec<u8> = (0..2000u32)
        .map(|i| (i.wrapping_mul(2654435761) >> 11) as u8)
        .collect();
    expect_gltf_error(import(&noise), "not a valid glTF");
    expect_gltf_error(import(&[]), "not a valid glTF");
    // A missing file.
    let mut s = Scene::default();
    let err = import_gltf(
        std::path::Path::new("/nonexistent/x.glb"),
        &mut s,
        Transform::default(),
        PathPolicy::Confined,
    )
    .unwrap_err();
    assert!(
        matches!(&err, SceneError::Gltf { path, message } if path.contains("x.glb") && message.contains("cannot read")),
        "{err:?}"
    );
}

#[test]
fn truncated_and_damaged_flags_never_panic() {
    let flag = flag_glb();
    let mut s = Scene::default();
    s.objects.push(Default::default());
    for cut in (0..flag.len())
        .step_by(397)
        .chain([flag.len() - 1, flag.len() - 4, 20, 12, 0])
    {
        let mut before = s.clone();
        let r = import_gltf_slice(
            &flag[..cut],
            "cut.glb",
            "c",
            None,
            &mut before,
            Transform::default(),
        );
        assert!(
            r.is_err(),
            "a flag cut at {cut} of {} bytes imported",
            flag.len()
        );
        // A failed import leaves the scene as it was.
        assert_eq!(before.objects.len(), 1);
    }
    // Flip bytes all over the file: any outcome but a panic is fine.
    let mut seed = 0x9e37_79b9u32;
    let mut loaded = 0;
    for _ in 0..400 {
        let mut b = flag.clone();
        for _ in 0..3 {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            let at = seed as usize % b.len();
            b[at] ^= (seed >> 24) as u8 | 1;
        }
        if import(&b).is_ok() {
            loaded += 1;
        }
    }
    eprintln!("{loaded} of 400 damaged flags still imported");
}

/// Errors about a part of a glTF file say where in its JSON that part is (issue 17: node
/// errors used to point at the file only): validation errors by their JSON path, the
/// importer's own by the node, mesh primitive or accessor they name, syntax errors by
/// serde's place.
#[test]
fn errors_point_at_their_line_and_column_in_the_json() {
    let place = |text: &str| match import(text.as_bytes()) {
        Err(SceneError::Gltf { path, message }) => format!("{path}: {message}"),
        other => panic!("expected a glTF error, got {:?}", other.map(|(_, a)| a)),
    };
    let cycle = "{\n \"asset\": {\"version\": \"2.0\"},\n \"scenes\": [{\"nodes\": [0]}],\n \
                 \"nodes\": [\n  {\"children\": [1]},\n  {\"children\": [0]}\n ]\n}";
    let e = place(cycle);
    assert!(
        e.starts_with("test.glb:5:3: node 0 is reached twice"),
        "{e}"
    );
    let bad_index = "{\n \"asset\": {\"version\": \"2.0\"},\n \"nodes\": [\n  {\"mesh\": 7}\n ]\n}";
    let e = place(bad_index);
    assert!(e.starts_with("test.glb:4:12: not a valid glTF file"), "{e}");
    assert!(e.contains("nodes[0].mesh"), "{e}");
    let wrong_type = "{\n \"asset\": {\"version\": \"2.0\"},\n \"nodes\": [{\"name\": 3}]\n}";
    let e = place(wrong_type);
    assert!(e.starts_with("test.glb:3:21: not a valid glTF file"), "{e}");
}

/// glTF's alpha modes become blend modes: OPAQUE, MASK (with its cutoff, 0.5 when absent) and
/// BLEND (alpha); the base colour factor's alpha is kept as the material's alpha.
#[test]
fn alpha_modes_import_as_blend_modes() {
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        b64(&triangle_bytes())
    );
    let with_material = |material: &str| {
        triangle_gltf(&uri, "VEC3", 3)
            .replace(
                r#"{"attributes":{"POSITION":0}}"#,
                r#"{"attributes":{"POSITION":0},"material":0}"#,
            )
            .replace(
                r#""scene":0,"#,
                &format!(r#""scene":0,"materials":[{material}],"#),
            )
    };
    let cases = [
        (r#"{"name":"a"}"#, Blend::Opaque, 0.5, 1.0),
        (r#"{"name":"b","alphaMode":"MASK"}"#, Blend::Mask, 0.5, 1.0),
        (
            r#"{"name":"c","alphaMode":"MASK","alphaCutoff":0.25}"#,
            Blend::Mask,
            0.25,
            1.0,
        ),
        (
            r#"{"name":"d","alphaMode":"BLEND","pbrMetallicRoughness":{"baseColorFactor":[1,0,0,0.3]}}"#,
            Blend::Alpha,
            0.5,
            0.3,
        ),
    ];
    for (json, blend, cutoff, alpha) in cases {
        let (s, added) = import(with_material(json).as_bytes()).unwrap();
        let m = &s.materials[s.objects[added[0]].material];
        assert_eq!(m.blend, blend, "{json}");
        assert_eq!(m.alpha_cutoff, cutoff, "{json}");
        assert!((m.base_color[3] - alpha).abs() < 1e-6, "{json}");
    }
    // A mode glTF does not have is an error at its place in the JSON, not a panic.
    let r = import(with_material(r#"{"name":"e","alphaMode":"GLASS"}"#).as_bytes());
    assert!(r.is_err(), "alphaMode GLASS must not import");
}
