//! glTF 2.0 import (`.gltf` with external or embedded buffers, and binary `.glb`).
//!
//! [`import_gltf`] (from a file) and [`import_gltf_slice`] (from bytes) append the default
//! scene of a glTF document to a [`Scene`] and return the indices of the objects they added.
//!
//! What is read:
//! * **Meshes**: every triangle primitive (TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN, the
//!   latter two converted to lists) becomes one [`Object`]. POSITION is required; NORMAL is
//!   computed (smooth, area weighted) when absent, TEXCOORD_0 defaults to zero, and TANGENT is
//!   computed with [`MeshData::compute_tangents`] when absent. Primitives without indices get
//!   sequential ones. POINTS and LINES primitives are skipped (logged).
//! * **Node transforms**: each object's placement is `root · world(node)`, the node's whole
//!   parent chain baked in. When that matrix has shear (which a [`Transform`] cannot hold), it
//!   is baked into the vertices instead and the object gets the identity transform.
//! * **Materials**: base colour factor and texture, normal texture and scale, metallic and
//!   roughness factors, emissive factor, double sided, and the alpha mode (`OPAQUE`, `MASK`
//!   with its `alphaCutoff`, default 0.5, and `BLEND`, which become [`Blend`]s; the base
//!   colour factor's alpha is the opacity). Every glTF material becomes a GGX [`Material`].
//!   The metallic-roughness, occlusion and emissive *textures* and texture coordinate sets
//!   other than 0 are not supported and are ignored (logged).
//! * **Textures**: PNG and JPEG images (in the GLB binary chunk, in data: URIs, or in files next
//!   to the .gltf) decoded with the `image` crate into RGBA8; sRGB for colour, linear for
//!   normal maps. Samplers are ignored (the renderer uses repeat + trilinear).
//! * **Skins**: the skin's joints, plus any non-joint nodes between joints, become
//!   [`super::Joint`]s in topological order (parents first; JOINTS_0 is remapped). Transforms of
//!   nodes above the skeleton root are kept as a static extra root joint, so a skeleton under
//!   an "Armature" node with its own scale or rotation lands where it should. As the glTF
//!   spec asks, the skinned mesh node's own transform is ignored; the object gets `root`.
//! * **Animations**: the first animation's channels that target joints (translation, rotation,
//!   scale) become the skin's [`SkinAnimation`], looping over the largest key time. LINEAR is
//!   exact; STEP is approximated by duplicating each key 1 ms before the next; CUBICSPLINE uses
//!   the key values and ignores the tangents (so it plays back as linear). Channels that target
//!   non-joint nodes and morph-target weights are ignored (logged).
//!
//! Errors (a missing file, corrupt JSON or binary, buffers shorter than declared, accessors out
//! of bounds or of the wrong type, unsupported required extensions, undecodable images) return
//! [`SceneError::Gltf`] with the file name and what is wrong. Nothing in here panics on bad
//! input: every accessor is checked before the `gltf` crate's readers touch it.

use super::gltf_uri::{base64_decode, uri_decode};
use super::{
    Blend, ChannelValues, Joint, JointChannel, Material, MeshData, Object, Scene, SceneError,
    ShadingModel, Skin, SkinAnimation, TextureData, Transform,
};
use crate::limits::{AssetDir, FileKind, PathPolicy};
use glam::{Mat4, Quat, Vec3};
use gltf::accessor::{DataType, Dimensions};
use std::collections::HashMap;
use std::path::Path;

/// Deepest node tree we follow (guards against cycles in malformed files).
const MAX_DEPTH: usize = 256;

/// Import the default scene (or the first) of the glTF file at `path` into `scene`, placed by
/// `root`. Returns the indices in `scene.objects` of the objects added, in node order.
/// External buffers and images are resolved relative to the file's folder.
pub fn import_gltf(
    path: &Path,
    scene: &mut Scene,
    root: Transform,
    policy: PathPolicy,
) -> Result<Vec<usize>, SceneError> {
    let name = path.display().to_string();
    let bytes = crate::limits::read_file(path, FileKind::Gltf).map_err(|e| SceneError::Gltf {
        path: name.clone(),
        message: format!("cannot read: {e}"),
    })?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "gltf".into());
    let dir = AssetDir::new(path.parent().unwrap_or(Path::new(".")), policy);
    import_gltf_slice(&bytes, &name, &stem, Some(&dir), scene, root)
}

/// Import glTF bytes (.glb or .gltf JSON). `name_for_messages` appears in errors; object,
/// mesh and material names get `prefix/` in front. `base_dir` resolves relative URIs, under
/// its [`crate::limits::PathPolicy`]; with `None`, only embedded data (GLB chunk, data: URIs)
/// is allowed.
pub fn import_gltf_slice(
    bytes: &[u8],
    name_for_messages: &str,
    prefix: &str,
    base_dir: Option<&AssetDir>,
    scene: &mut Scene,
    root: Transform,
) -> Result<Vec<usize>, SceneError> {
    let err = |m: String| SceneError::Gltf {
        path: name_for_messages.to_string(),
        message: m,
    };
    // Work on a copy so that a failure half-way leaves `scene` untouched.
    let mut work = Importer {
        scene: scene.clone(),
        prefix: prefix.to_string(),
        err: &err,
        textures: HashMap::new(),
    };
    let added = work
        .run(bytes, base_dir, root)
        .map_err(|e| super::gltf_place::at_json_place(e, bytes))?;
    *scene = work.scene;
    Ok(added)
}

struct Importer<'a> {
    scene: Scene,
    prefix: String,
    err: &'a dyn Fn(String) -> SceneError,
    /// (image index, srgb) → texture index in the scene.
    textures: HashMap<(usize, bool), usize>,
}

struct Loaded {
    doc: gltf::Document,
    buffers: Vec<Vec<u8>>,
    base_dir: Option<AssetDir>,
}

impl Importer<'_> {
    fn e(&self, m: impl Into<String>) -> SceneError {
        (self.err)(m.into())
    }

    fn read_uri(
        &self,
        uri: &str,
        base_dir: Option<&AssetDir>,
        what: &str,
    ) -> Result<Vec<u8>, SceneError> {
        if let Some(rest) = uri.strip_prefix("data:") {
            let Some((_, data)) = rest.split_once(";base64,") else {
                return Err(self.e(format!("{what}: only base64 data: URIs are supported")));
            };
            return base64_decode(data)
                .ok_or_else(|| self.e(format!("{what}: bad base64 in data: URI")));
        }
        if uri.contains("://") {
            return Err(self.e(format!("{what}: URI scheme not supported: {uri}")));
        }
        let Some(dir) = base_dir else {
            return Err(self.e(format!(
                "{what}: external file '{uri}' but no folder to look in"
            )));
        };
        dir.read(&uri_decode(uri), FileKind::Gltf)
            .map_err(|e| self.e(format!("{what}: {e}")))
    }

    fn load(&self, bytes: &[u8], base_dir: Option<&AssetDir>) -> Result<Loaded, SceneError> {
        let g = super::gltf_parse::parse_gltf(bytes)
            .map_err(|m| self.e(format!("not a valid glTF file: {m}")))?;
        if let Some(ext) = g.document.extensions_required().next() {
            return Err(self.e(format!("required extension '{ext}' is not supported")));
        }
        let mut blob = g.blob.clone();
        let mut buffers = vec![];
        for b in g.document.buffers() {
            let data = match b.source() {
                gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
                    self.e(format!(
                        "buffer {} refers to a missing GLB binary chunk",
                        b.index()
                    ))
                })?,
                gltf::buffer::Source::Uri(uri) => {
                    self.read_uri(uri, base_dir, &format!("buffer {}", b.index()))?
                }
            };
            if data.len() < b.length() {
                return Err(self.e(format!(
                    "buffer {} is {} bytes but declares {} (truncated file?)",
                    b.index(),
                    data.len(),
                    b.length()
                )));
            }
            buffers.push(data);
        }
        for v in g.document.views() {
            let blen = buffers[v.buffer().index()].len();
            let end = v.offset().checked_add(v.length());
            if end.is_none_or(|e| e > blen) {
                return Err(self.e(format!(
                    "buffer view {} runs past the end of its buffer",
                    v.index()
                )));
            }
            if let Some(s) = v.stride()
                && !(4..=252).contains(&s)
            {
                return Err(self.e(format!(
                    "buffer view {} has an invalid stride {s}",
                    v.index()
                )));
            }
        }
        Ok(Loaded {
            doc: g.document,
            buffers,
            base_dir: base_dir.cloned(),
        })
    }

    /// Check that an accessor can be read as one of `types` without the reader asserting or
    /// slicing out of bounds.
    fn check_accessor(
        &self,
        acc: &gltf::Accessor,
        what: &str,
        dims: Dimensions,
        types: &[DataType],
    ) -> Result<(), SceneError> {
        let i = acc.index();
        if acc.sparse().is_some() {
            return Err(self.e(format!("{what}: sparse accessor {i} is not supported")));
        }
        if acc.dimensions() != dims || !types.contains(&acc.data_type()) {
            return Err(self.e(format!(
                "{what}: accessor {i} is {:?} {:?}, expected {:?} of {:?}",
                acc.dimensions(),
                acc.data_type(),
                dims,
                types
            )));
        }
        if acc.count() == 0 {
            return Err(self.e(format!("{what}: accessor {i} is empty")));
        }
        let Some(view) = acc.view() else {
            return Err(self.e(format!("{what}: accessor {i} has no buffer view")));
        };
        let size = acc.size();
        let stride = view.stride().unwrap_or(size);
        if stride < size {
            return Err(self.e(format!(
                "{what}: accessor {i} elements ({size} bytes) overlap (stride {stride})"
            )));
        }
        let end = (acc.count() - 1)
            .checked_mul(stride)
            .and_then(|x| x.checked_add(acc.offset()))
            .and_then(|x| x.checked_add(size));
        if end.is_none_or(|e| e > view.length()) {
            return Err(self.e(format!(
                "{what}: accessor {i} runs past the end of buffer view {}",
                view.index()
            )));
        }
        Ok(())
    }

    fn run(
        &mut self,
        bytes: &[u8],
        base_dir: Option<&AssetDir>,
        root: Transform,
    ) -> Result<Vec<usize>, SceneError> {
        let l = self.load(bytes, base_dir)?;
        let doc = &l.doc;
        let Some(gscene) = doc.default_scene().or_else(|| doc.scenes().next()) else {
            return Err(self.e("the file has no scene"));
        };
        // Parent of every node, and the node world matrices (relative to the glTF scene root).
        let nodes: Vec<gltf::Node> = doc.nodes().collect();
        let n_nodes = nodes.len();
        let mut parent: Vec<Option<usize>> = vec![None; n_nodes];
        for n in doc.nodes() {
            for c in n.children() {
                if c.index() == n.index() || parent[c.index()].is_some() {
                    return Err(self.e(format!(
                        "node {} has more than one parent (or is its own)",
                        c.index()
                    )));
                }
                parent[c.index()] = Some(n.index());
            }
        }
        let local: Vec<Mat4> = doc
            .nodes()
            .map(|n| Mat4::from_cols_array_2d(&n.transform().matrix()))
            .collect();
        let mut world = vec![None::<Mat4>; n_nodes];
        let mut order = vec![]; // nodes of the scene, depth first
        let mut stack: Vec<(usize, Mat4, usize)> = gscene
            .nodes()
            .map(|n| (n.index(), Mat4::IDENTITY, 0))
            .collect();
        stack.reverse();
        while let Some((ni, pm, depth)) = stack.pop() {
            if depth > MAX_DEPTH || world[ni].is_some() {
                return Err(self.e(format!(
                    "node {ni} is reached twice (a cycle or a shared node) or the tree is too deep"
                )));
            }
            let m = pm * local[ni];
            world[ni] = Some(m);
            order.push(ni);
            let node = &nodes[ni];
            let kids: Vec<usize> = node.children().map(|c| c.index()).collect();
            for c in kids.into_iter().rev() {
                stack.push((c, m, depth + 1));
            }
        }
        // Skins and their animations.
        let mut skin_map: HashMap<usize, (usize, Vec<u16>)> = HashMap::new(); // gltf skin → (scene skin, joint remap)
        for s in doc.skins() {
            let (skin, remap) = self.skin(&l, &s, &parent, &local)?;
            self.scene.skins.push(skin);
            skin_map.insert(s.index(), (self.scene.skins.len() - 1, remap));
        }
        let root_m = root.matrix();
        let mut added = vec![];
        // (glTF mesh, primitive) → the scene mesh that nodes without skin share.
        let mut shared: HashMap<(usize, usize), usize> = HashMap::new();
        for &ni in &order {
            let node = &nodes[ni];
            let Some(mesh) = node.mesh() else { continue };
            let node_name = node
                .name()
                .map(str::to_string)
                .unwrap_or_else(|| format!("node{ni}"));
            let skin = node.skin().and_then(|s| skin_map.get(&s.index()).cloned());
            // The node's placement, and whether a Transform can hold it (no shear).
            let node_m = root_m * world[ni].unwrap_or(Mat4::IDENTITY);
            let place = Transform::from_matrix(node_m);
            for prim in mesh.primitives() {
                let what = format!(
                    "mesh {} ('{}') primitive {}",
                    mesh.index(),
                    mesh.name().unwrap_or("?"),
                    prim.index()
                );
                // Nodes that share a glTF mesh share its data: an object per node, one mesh.
                // (Only where the node has no skin and its placement has no shear; otherwise
                // the data is changed per node.)
                if skin.is_none()
                    && let Some(transform) = place
                    && let Some(&mesh_index) = shared.get(&(mesh.index(), prim.index()))
                {
                    let material = self.material(&l, &prim.material())?;
                    let oi = self.scene.add_object(Object {
                        name: format!("{}/{}", self.prefix, node_name),
                        mesh: mesh_index,
                        material,
                        transform,
                        ..Default::default()
                    });
                    added.push(oi);
                    continue;
                }
                let Some(mut md) = self.primitive(&l, &prim, &what)? else {
                    continue;
                };
                md.name = format!(
                    "{}/{}/{}",
                    self.prefix,
                    mesh.name().unwrap_or(&node_name),
                    prim.index()
                );
                let material = self.material(&l, &prim.material())?;
                let (transform, skin_index) = match (&skin, md.joints.is_some()) {
                    (Some((si, remap)), true) => {
                        // Remap joint indices into our topological order.
                        let js = md.joints.as_mut().expect("checked");
                        for j in js.iter_mut() {
                            for k in j.iter_mut() {
                                *k = *remap.get(*k as usize).ok_or_else(|| {
                                    self.e(format!(
                                        "{what}: JOINTS_0 uses joint {k}, the skin has {}",
                                        remap.len()
                                    ))
                                })?;
                            }
                        }
                        (root, Some(*si))
                    }
                    _ => {
                        // Not skinned (or skin data missing): drop stray skin attributes.
                        md.joints = None;
                        md.weights = None;
                        match place {
                            Some(t) => (t, None),
                            None => {
                                md.transform(node_m);
                                (Transform::default(), None)
                            }
                        }
                    }
                };
                let shareable = skin.is_none() && place.is_some();
                let mesh_index = self.scene.add_mesh(md);
                if shareable {
                    shared.insert((mesh.index(), prim.index()), mesh_index);
                }
                let oi = self.scene.add_object(Object {
                    name: format!("{}/{}", self.prefix, node_name),
                    mesh: mesh_index,
                    material,
                    transform,
                    skin: skin_index,
                    ..Default::default()
                });
                added.push(oi);
            }
        }
        Ok(added)
    }

    /// Read one primitive into a mesh, or `None` for points and lines.
    fn primitive(
        &self,
        l: &Loaded,
        prim: &gltf::Primitive,
        what: &str,
    ) -> Result<Option<MeshData>, SceneError> {
        use gltf::mesh::Mode;
        let mode = prim.mode();
        if !matches!(
            mode,
            Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
        ) {
            log::warn!("{what}: {mode:?} primitives are skipped");
            return Ok(None);
        }
        let get = |b: gltf::Buffer| l.buffers.get(b.index()).map(|v| &v[..]);
        let reader = prim.reader(get);
        let f32s = [DataType::F32];
        let pos_acc = prim
            .get(&gltf::Semantic::Positions)
            .ok_or_else(|| self.e(format!("{what}: no POSITION")))?;
        self.check_accessor(&pos_acc, what, Dimensions::Vec3, &f32s)?;
        let n = pos_acc.count();
        // The budget, before any data is read: strips and fans become up to 3 indices a
        // vertex, and a primitive without indices gets one a vertex.
        let indices = prim.indices().map_or(n, |a| a.count());
        let indices = match mode {
            Mode::Triangles => indices,
            _ => indices.saturating_mul(3),
        };
        crate::limits::check_geometry(n as u64, indices as u64, self.scene.geometry_totals())
            .map_err(|e| self.e(format!("{what}: {e}")))?;
        let same_count = |a: &gltf::Accessor, name: &str| {
            if a.count() != n {
                Err(self.e(format!(
                    "{what}: {name} has {} elements, POSITION has {n}",
                    a.count()
                )))
            } else {
                Ok(())
            }
        };
        let positions: Vec<[f32; 3]> = reader
            .read_positions()
            .ok_or_else(|| self.e(format!("{what}: unreadable POSITION")))?
            .collect();
        if positions.iter().flatten().any(|v| !v.is_finite()) {
            return Err(self.e(format!("{what}: POSITION has non-finite values")));
        }
        let mut m = MeshData {
            positions,
            ..Default::default()
        };
        let normals = match prim.get(&gltf::Semantic::Normals) {
            Some(a) => {
                self.check_accessor(&a, what, Dimensions::Vec3, &f32s)?;
                same_count(&a, "NORMAL")?;
                reader.read_normals().map(|it| it.collect::<Vec<_>>())
            }
            None => None,
        };
        m.uvs = match prim.get(&gltf::Semantic::TexCoords(0)) {
            Some(a) => {
                self.check_accessor(
                    &a,
                    what,
                    Dimensions::Vec2,
                    &[DataType::F32, DataType::U8, DataType::U16],
                )?;
                same_count(&a, "TEXCOORD_0")?;
                reader
                    .read_tex_coords(0)
                    .map(|t| t.into_f32().collect())
                    .unwrap_or_else(|| vec![[0.0; 2]; n])
            }
            None => vec![[0.0; 2]; n],
        };
        let tangents = match prim.get(&gltf::Semantic::Tangents) {
            Some(a) => {
                self.check_accessor(&a, what, Dimensions::Vec4, &f32s)?;
                same_count(&a, "TANGENT")?;
                reader.read_tangents().map(|it| it.collect::<Vec<_>>())
            }
            None => None,
        };
        let joints = match prim.get(&gltf::Semantic::Joints(0)) {
            Some(a) => {
                self.check_accessor(&a, what, Dimensions::Vec4, &[DataType::U8, DataType::U16])?;
                same_count(&a, "JOINTS_0")?;
                reader
                    .read_joints(0)
                    .map(|j| j.into_u16().collect::<Vec<_>>())
            }
            None => None,
        };
        let weights = match prim.get(&gltf::Semantic::Weights(0)) {
            Some(a) => {
                self.check_accessor(
                    &a,
                    what,
                    Dimensions::Vec4,
                    &[DataType::F32, DataType::U8, DataType::U16],
                )?;
                same_count(&a, "WEIGHTS_0")?;
                reader.read_weights(0).map(|w| {
                    w.into_f32()
                        .map(|w| {
                            let s: f32 = w.iter().sum();
                            if s > 1e-6 && s.is_finite() {
                                w.map(|x| x / s)
                            } else {
                                [1.0, 0.0, 0.0, 0.0]
                            }
                        })
                        .collect::<Vec<_>>()
                })
            }
            None => None,
        };
        if let (Some(j), Some(w)) = (joints, weights) {
            m.joints = Some(j);
            m.weights = Some(w);
        }
        let raw: Vec<u32> = match prim.indices() {
            Some(a) => {
                self.check_accessor(
                    &a,
                    what,
                    Dimensions::Scalar,
                    &[DataType::U8, DataType::U16, DataType::U32],
                )?;
                reader
                    .read_indices()
                    .map(|i| i.into_u32().collect())
                    .unwrap_or_default()
            }
            None => (0..n as u32).collect(),
        };
        if let Some(&bad) = raw.iter().find(|&&i| i as usize >= n) {
            return Err(self.e(format!("{what}: index {bad} out of range ({n} vertices)")));
        }
        m.indices = match mode {
            Mode::Triangles => raw[..raw.len() / 3 * 3].to_vec(),
            Mode::TriangleStrip => {
                let mut out = vec![];
                for i in 2..raw.len() {
                    if i % 2 == 0 {
                        out.extend_from_slice(&[raw[i - 2], raw[i - 1], raw[i]]);
                    } else {
                        out.extend_from_slice(&[raw[i - 1], raw[i - 2], raw[i]]);
                    }
                }
                out
            }
            _ => {
                let mut out = vec![];
                for i in 2..raw.len() {
                    out.extend_from_slice(&[raw[0], raw[i - 1], raw[i]]);
                }
                out
            }
        };
        if m.indices.is_empty() {
            log::warn!("{what}: no triangles, skipped");
            return Ok(None);
        }
        match normals {
            Some(nrm) => {
                m.normals = nrm
                    .into_iter()
                    .map(|v| Vec3::from(v).normalize_or(Vec3::Y).to_array())
                    .collect();
            }
            None => m.compute_normals(),
        }
        match tangents {
            Some(t) if t.iter().flatten().all(|v| v.is_finite()) => m.tangents = t,
            _ => m.compute_tangents(),
        }
        Ok(Some(m))
    }

    fn texture(&mut self, l: &Loaded, tex: gltf::Texture, srgb: bool) -> Result<usize, SceneError> {
        let img = tex.source();
        let key = (img.index(), srgb);
        if let Some(&t) = self.textures.get(&key) {
            return Ok(t);
        }
        let what = format!("image {}", img.index());
        let bytes: Vec<u8> = match img.source() {
            gltf::image::Source::View { view, .. } => {
                let b = &l.buffers[view.buffer().index()];
                b[view.offset()..view.offset() + view.length()].to_vec()
            }
            gltf::image::Source::Uri { uri, .. } => {
                self.read_uri(uri, l.base_dir.as_ref(), &what)?
            }
        };
        let decoded = crate::limits::decode_texture(&bytes)
            .map_err(|e| self.e(format!("{what}: cannot decode: {e}")))?;
        let (w, h) = decoded.dimensions();
        let name = format!(
            "{}/{}{}",
            self.prefix,
            img.name().unwrap_or(&format!("image{}", img.index())),
            if srgb { "" } else { ".linear" }
        );
        self.scene.textures.push(TextureData {
            name,
            width: w,
            height: h,
            rgba8: decoded.into_raw(),
            srgb,
        });
        let t = self.scene.textures.len() - 1;
        self.textures.insert(key, t);
        Ok(t)
    }

    fn material(&mut self, l: &Loaded, m: &gltf::Material) -> Result<usize, SceneError> {
        let pbr = m.pbr_metallic_roughness();
        let name = format!(
            "{}/{}",
            self.prefix,
            m.name().unwrap_or(
                &m.index()
                    .map(|i| format!("material{i}"))
                    .unwrap_or("default".into())
            )
        );
        if let Some(existing) = self.scene.materials.iter().position(|x| x.name == name) {
            return Ok(existing);
        }
        let base_color_texture = match pbr.base_color_texture() {
            Some(info) => {
                if info.tex_coord() != 0 {
                    log::warn!(
                        "{name}: base colour texture uses TEXCOORD_{}, reading TEXCOORD_0",
                        info.tex_coord()
                    );
                }
                Some(self.texture(l, info.texture(), true)?)
            }
            None => None,
        };
        let (normal_texture, normal_scale) = match m.normal_texture() {
            Some(n) => (Some(self.texture(l, n.texture(), false)?), n.scale()),
            None => (None, 1.0),
        };
        if pbr.metallic_roughness_texture().is_some()
            || m.occlusion_texture().is_some()
            || m.emissive_texture().is_some()
        {
            log::warn!("{name}: metallic-roughness, occlusion and emissive textures are ignored");
        }
        let mat = Material {
            name,
            model: ShadingModel::Ggx,
            base_color: pbr.base_color_factor(),
            base_color_texture,
            normal_texture,
            normal_scale,
            roughness: pbr.roughness_factor().clamp(0.02, 1.0),
            metallic: pbr.metallic_factor().clamp(0.0, 1.0),
            emissive: m.emissive_factor(),
            double_sided: m.double_sided(),
            blend: match m.alpha_mode() {
                gltf::material::AlphaMode::Opaque => Blend::Opaque,
                gltf::material::AlphaMode::Mask => Blend::Mask,
                gltf::material::AlphaMode::Blend => Blend::Alpha,
            },
            alpha_cutoff: m.alpha_cutoff().unwrap_or(0.5).clamp(0.0, 1.0),
            ..Default::default()
        };
        Ok(self.scene.add_material(mat))
    }

    /// Build a skin: joints in topological order (with in-between nodes added), and the
    /// remap from glTF joint slots to ours.
    fn skin(
        &self,
        l: &Loaded,
        s: &gltf::Skin,
        parent: &[Option<usize>],
        local: &[Mat4],
    ) -> Result<(Skin, Vec<u16>), SceneError> {
        let what = format!("skin {}", s.index());
        let joint_nodes: Vec<usize> = s.joints().map(|j| j.index()).collect();
        if joint_nodes.is_empty() {
            return Err(self.e(format!("{what} has no joints")));
        }
        if joint_nodes.len() > u16::MAX as usize {
            return Err(self.e(format!("{what} has too many joints")));
        }
        let ibm: Vec<Mat4> = match s.inverse_bind_matrices() {
            Some(acc) => {
                self.check_accessor(&acc, &what, Dimensions::Mat4, &[DataType::F32])?;
                if acc.count() < joint_nodes.len() {
                    return Err(self.e(format!(
                        "{what}: {} inverse bind matrices for {} joints",
                        acc.count(),
                        joint_nodes.len()
                    )));
                }
                let r = s.reader(|b| l.buffers.get(b.index()).map(|v| &v[..]));
                r.read_inverse_bind_matrices()
                    .ok_or_else(|| self.e(format!("{what}: unreadable inverse bind matrices")))?
                    .map(|m| Mat4::from_cols_array_2d(&m))
                    .collect()
            }
            None => vec![Mat4::IDENTITY; joint_nodes.len()],
        };
        // Nodes in the skeleton: the joints, and every node on the way up from a joint to
        // another joint.
        let is_joint: HashMap<usize, usize> = joint_nodes
            .iter()
            .enumerate()
            .map(|(k, &n)| (n, k))
            .collect();
        let mut members: Vec<usize> = joint_nodes.clone();
        for &j in &joint_nodes {
            let mut chain = vec![];
            let mut p = parent[j];
            let mut steps = 0;
            while let Some(pn) = p {
                steps += 1;
                if steps > MAX_DEPTH {
                    return Err(self.e(format!("{what}: node tree has a cycle")));
                }
                if is_joint.contains_key(&pn) || members.contains(&pn) {
                    members.extend(
                        chain
                            .iter()
                            .copied()
                            .filter(|c| !members.contains(c))
                            .collect::<Vec<_>>(),
                    );
                    break;
                }
                chain.push(pn);
                p = parent[pn];
            }
        }
        members.sort_unstable();
        members.dedup();
        let in_skel = |n: usize| members.binary_search(&n).is_ok();
        // Topological order: by depth in the node tree, then by node index.
        let depth = |mut n: usize| {
            let mut d = 0;
            while let Some(p) = parent[n] {
                d += 1;
                n = p;
                if d > MAX_DEPTH {
                    break;
                }
            }
            d
        };
        let mut ordered = members.clone();
        ordered.sort_by_key(|&n| (depth(n), n));
        let index_of: HashMap<usize, usize> =
            ordered.iter().enumerate().map(|(k, &n)| (n, k)).collect();
        let nodes: Vec<gltf::Node> = l.doc.nodes().collect();
        // Skeleton roots whose ancestors carry a transform get a static extra root joint
        // holding it, one per distinct parent node. These come first.
        let mut joints: Vec<Joint> = vec![];
        let mut extra: HashMap<usize, usize> = HashMap::new(); // parent node → extra joint
        for &n in &ordered {
            let Some(pn) = parent[n] else { continue };
            if in_skel(pn) || extra.contains_key(&pn) {
                continue;
            }
            let mut ancestor = Mat4::IDENTITY;
            let mut p = Some(pn);
            let mut steps = 0;
            while let Some(a) = p {
                ancestor = local[a] * ancestor;
                p = parent[a];
                steps += 1;
                if steps > MAX_DEPTH {
                    return Err(self.e(format!("{what}: node tree has a cycle")));
                }
            }
            if ancestor.abs_diff_eq(Mat4::IDENTITY, 1e-6) {
                continue;
            }
            let (sc, r, t) = ancestor.to_scale_rotation_translation();
            joints.push(Joint {
                name: nodes[pn]
                    .name()
                    .map(str::to_string)
                    .unwrap_or_else(|| format!("node{pn}")),
                parent: None,
                rest: Transform {
                    translation: t,
                    rotation: r,
                    scale: sc,
                },
                inverse_bind: Mat4::IDENTITY,
            });
            extra.insert(pn, joints.len() - 1);
        }
        let offset = joints.len();
        for &n in &ordered {
            let par = match parent[n] {
                Some(pn) if in_skel(pn) => Some(index_of[&pn] + offset),
                Some(pn) => extra.get(&pn).copied(),
                None => None,
            };
            let node = &nodes[n];
            let (t, r, sc) = node.transform().decomposed();
            let inverse_bind = is_joint.get(&n).map(|&k| ibm[k]).unwrap_or(Mat4::IDENTITY);
            joints.push(Joint {
                name: node
                    .name()
                    .map(str::to_string)
                    .unwrap_or_else(|| format!("node{n}")),
                parent: par,
                rest: Transform {
                    translation: Vec3::from(t),
                    rotation: Quat::from_array(r).normalize(),
                    scale: Vec3::from(sc),
                },
                inverse_bind,
            });
        }
        let remap: Vec<u16> = joint_nodes
            .iter()
            .map(|n| (index_of[n] + offset) as u16)
            .collect();
        // Animation: the first one, channels that target skeleton nodes.
        let animation = match l.doc.animations().next() {
            Some(a) => Some(self.animation(l, &a, &|n| index_of.get(&n).map(|k| k + offset))?),
            None => None,
        }
        .filter(|a| !a.channels.is_empty());
        let name = format!(
            "{}/{}",
            self.prefix,
            s.name().unwrap_or(&format!("skin{}", s.index()))
        );
        Ok((
            Skin {
                name,
                joints,
                animation,
            },
            remap,
        ))
    }

    fn animation(
        &self,
        l: &Loaded,
        a: &gltf::Animation,
        joint_of: &dyn Fn(usize) -> Option<usize>,
    ) -> Result<SkinAnimation, SceneError> {
        use gltf::animation::{Interpolation, Property, util::ReadOutputs};
        let what = format!("animation {}", a.index());
        let mut out = SkinAnimation {
            name: a.name().unwrap_or("animation").to_string(),
            duration: 0.0,
            channels: vec![],
        };
        for ch in a.channels() {
            let target = ch.target();
            let Some(joint) = joint_of(target.node().index()) else {
                log::warn!(
                    "{what}: channel on node {} (not a joint) ignored",
                    target.node().index()
                );
                continue;
            };
            let sampler = ch.sampler();
            let (dims, types): (Dimensions, &[DataType]) = match target.property() {
                Property::Translation | Property::Scale => (Dimensions::Vec3, &[DataType::F32]),
                Property::Rotation => (
                    Dimensions::Vec4,
                    &[
                        DataType::F32,
                        DataType::I8,
                        DataType::U8,
                        DataType::I16,
                        DataType::U16,
                    ],
                ),
                Property::MorphTargetWeights => {
                    log::warn!("{what}: morph target weights ignored");
                    continue;
                }
            };
            self.check_accessor(
                &sampler.input(),
                &what,
                Dimensions::Scalar,
                &[DataType::F32],
            )?;
            self.check_accessor(&sampler.output(), &what, dims, types)?;
            let reader = ch.reader(|b| l.buffers.get(b.index()).map(|v| &v[..]));
            let times: Vec<f32> = reader
                .read_inputs()
                .ok_or_else(|| self.e(format!("{what}: unreadable key times")))?
                .collect();
            if times.iter().any(|t| !t.is_finite()) || times.windows(2).any(|w| w[1] < w[0]) {
                return Err(self.e(format!("{what}: key times must be finite and increasing")));
            }
            let interp = sampler.interpolation();
            let per_key = if interp == Interpolation::CubicSpline {
                3
            } else {
                1
            };
            // For cubic splines the outputs are (in-tangent, value, out-tangent) triples.
            let pick = |k: usize| k * per_key + (per_key / 2);
            let n = times.len();
            let outputs = reader
                .read_outputs()
                .ok_or_else(|| self.e(format!("{what}: unreadable key values")))?;
            let values = match outputs {
                ReadOutputs::Translations(it) => {
                    let v: Vec<Vec3> = it.map(Vec3::from).collect();
                    if v.len() < n * per_key {
                        return Err(self.e(format!("{what}: {} values for {n} keys", v.len())));
                    }
                    ChannelValues::Translation((0..n).map(|k| v[pick(k)]).collect())
                }
                ReadOutputs::Scales(it) => {
                    let v: Vec<Vec3> = it.map(Vec3::from).collect();
                    if v.len() < n * per_key {
                        return Err(self.e(format!("{what}: {} values for {n} keys", v.len())));
                    }
                    ChannelValues::Scale((0..n).map(|k| v[pick(k)]).collect())
                }
                ReadOutputs::Rotations(it) => {
                    let v: Vec<Quat> = it
                        .into_f32()
                        .map(|q| Quat::from_array(q).normalize())
                        .collect();
                    if v.len() < n * per_key {
                        return Err(self.e(format!("{what}: {} values for {n} keys", v.len())));
                    }
                    ChannelValues::Rotation((0..n).map(|k| v[pick(k)]).collect())
                }
                ReadOutputs::MorphTargetWeights(_) => continue,
            };
            let (times, values) = if interp == Interpolation::Step {
                super::animation::step_keys(times, values)
            } else {
                (times, values)
            };
            out.duration = out.duration.max(times.last().copied().unwrap_or(0.0));
            out.channels.push(JointChannel {
                joint,
                times,
                values,
            });
        }
        Ok(out)
    }
}
