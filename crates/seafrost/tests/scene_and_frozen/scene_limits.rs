//! Geometry within `seafrost::limits`: small files that describe huge meshes are refused
//! before they are built, with the limit named; large legal scenes are split, not panicked on.

use glam::Vec3;
use seafrost::frame::draw::static_batches;
use seafrost::limits::{MAX_BATCH_VERTICES, MAX_MESH_VERTICES};
use seafrost::scene::gltf_export::{GlbDocument, GlbMesh, GlbNode, write_glb};
use seafrost::scene::gltf_import::import_gltf_slice;
use seafrost::scene::{MeshData, Object, Scene, SceneError, Transform};
use seafrost::scene_file::parse_scene;
use std::path::Path;

#[test]
fn a_small_file_describing_a_huge_mesh_is_refused_before_it_is_built() {
    // 1.6 KB of TOML, 22 × 263 k vertices: it used to panic in wgpu's create_buffer_init.
    let mut text = String::from("[[meshes]]\nname = \"m\"\n");
    for i in 0..22 {
        text += &format!(
            "[[meshes.parts]]\nplane = {{ size = 1.0, subdivisions = 512 }}\ntranslation = [{i}.0, 0.0, 0.0]\n"
        );
    }
    let e = parse_scene(&text, "huge.toml", Path::new(".")).unwrap_err();
    let SceneError::Parse { line, message, .. } = &e else {
        panic!("{e:?}")
    };
    assert!(
        message.contains(&format!(
            "over the limit of {MAX_MESH_VERTICES} vertices a mesh"
        )),
        "{message}"
    );
    // The part that would pass the limit: 263 169 vertices each, so the 16th.
    assert!(message.starts_with("meshes.0.parts.15"), "{message}");
    assert!(*line > 40, "line {line}");
}

#[test]
fn many_objects_of_one_large_mesh_batch_within_the_limit() {
    // 100 objects sharing a 256 × 256 sphere: 6.6 M vertices of static geometry, which the
    // reflection's batcher once merged into one 320 MiB vertex buffer.
    let mut s = Scene::default();
    let mesh = s.add_mesh(MeshData::sphere("ball", 1.0, 256, 256));
    let material = s.add_material(Default::default());
    for i in 0..100 {
        s.add_object(Object {
            name: format!("ball{i}"),
            mesh,
            material,
            transform: Transform::from_translation(Vec3::new(i as f32 * 0.3, 0.0, 0.0)),
            ..Default::default()
        });
    }
    s.validate().unwrap();
    let per = s.meshes[mesh].positions.len();
    let batches = static_batches(&s);
    let mut members: Vec<usize> = batches.iter().flat_map(|b| b.2.clone()).collect();
    members.sort();
    assert_eq!(
        members,
        (0..100).collect::<Vec<_>>(),
        "every object batched once"
    );
    for (m, _, who) in &batches {
        assert!(m.positions.len() as u64 <= MAX_BATCH_VERTICES, "{}", m.name);
        assert_eq!(m.positions.len(), per * who.len());
    }
    assert_eq!(
        batches.len(),
        100usize.div_ceil(MAX_BATCH_VERTICES as usize / per)
    );
}

#[test]
fn nodes_that_share_a_mesh_share_its_data() {
    // 1000 nodes of one mesh: one copy of the data, 1000 objects (it was 1000 copies).
    let mut doc = GlbDocument {
        meshes: vec![GlbMesh {
            mesh: MeshData::sphere("ball", 1.0, 16, 8),
            material: None,
        }],
        ..Default::default()
    };
    for i in 0..1000 {
        let mut n = GlbNode::new(&format!("n{i}"));
        n.mesh = Some(0);
        n.translation = Vec3::new(i as f32, 0.0, 0.0);
        doc.nodes.push(n);
        doc.roots.push(i);
    }
    let mut s = Scene::default();
    let added = import_gltf_slice(
        &write_glb(&doc),
        "many.glb",
        "many",
        None,
        &mut s,
        Transform::default(),
    )
    .unwrap();
    assert_eq!(added.len(), 1000);
    assert_eq!(s.meshes.len(), 1);
    for (i, &o) in added.iter().enumerate() {
        assert_eq!(s.objects[o].mesh, 0);
        assert_eq!(s.objects[o].transform.translation.x, i as f32);
    }
}

#[test]
fn a_gltf_primitive_over_the_limit_is_refused_before_it_is_read() {
    let mut big = MeshData::plane("big", 1.0, 2);
    // More vertices than a mesh may have, in a file that holds them all (65 MB of positions
    // would be slow to write; a strip of degenerate points is enough to declare the count).
    let n = MAX_MESH_VERTICES as usize + 1;
    big.positions = vec![[0.0; 3]; n];
    big.normals = vec![[0.0, 1.0, 0.0]; n];
    big.uvs = vec![[0.0; 2]; n];
    big.tangents = vec![[1.0, 0.0, 0.0, 1.0]; n];
    big.indices = vec![0, 1, 2];
    let mut doc = GlbDocument {
        meshes: vec![GlbMesh {
            mesh: big,
            material: None,
        }],
        ..Default::default()
    };
    let mut node = GlbNode::new("n");
    node.mesh = Some(0);
    doc.nodes.push(node);
    doc.roots.push(0);
    let mut s = Scene::default();
    let e = import_gltf_slice(
        &write_glb(&doc),
        "big.glb",
        "big",
        None,
        &mut s,
        Transform::default(),
    )
    .unwrap_err();
    assert!(
        e.to_string().contains(&format!(
            "over the limit of {MAX_MESH_VERTICES} vertices a mesh"
        )),
        "{e}"
    );
    assert!(
        s.meshes.is_empty(),
        "a failed import leaves the scene as it was"
    );
}
