//! Reading a glTF document without the `gltf` crate's panics (issue 17, found by `fuzz/`).

/// `gltf::Gltf::from_slice`, without its panics on bad input (gltf 1.4.1; found by `fuzz/`,
/// target gltf). The crate's readers unwrap what its validation should have checked, and the
/// validation misses these, checked here first:
/// * a GLB header declaring under its own 12 bytes (`binary.rs` subtracts 12 unchecked: a
///   panic where overflow is checked, debug builds and the fuzz targets);
/// * a primitive's POSITION naming no accessor (the validation itself indexes with it);
/// * an animation channel's target node and path (not validated at all);
/// * an image with a buffer view but no MIME type, or with neither a buffer view nor a URI.
///
/// The message is the one to put after "not a valid glTF file: ".
pub(crate) fn parse_gltf(bytes: &[u8]) -> Result<gltf::Gltf, String> {
    use gltf::json::validation::Checked;
    if let Some(len) = bytes.strip_prefix(b"glTF").and_then(|b| b.get(4..8))
        && let Ok(len) = <[u8; 4]>::try_from(len)
        && u32::from_le_bytes(len) < 12
    {
        return Err(format!(
            "the GLB header declares a length of {} bytes, less than the 12 bytes of the \
             header itself",
            u32::from_le_bytes(len)
        ));
    }
    let g = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| e.to_string())?;
    let json = g.document.as_json();
    let missing = |what: String, i: usize, n: usize, of: &str| {
        Err(format!(
            "{what}: {of} {i} does not exist (the file has {n})"
        ))
    };
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            let pos = Checked::Valid(gltf::Semantic::Positions);
            if let Some(i) = prim.attributes.get(&pos)
                && i.value() >= json.accessors.len()
            {
                let what = format!("meshes[{m}].primitives[{p}].attributes.POSITION");
                return missing(what, i.value(), json.accessors.len(), "accessor");
            }
        }
    }
    for (a, anim) in json.animations.iter().enumerate() {
        for (c, ch) in anim.channels.iter().enumerate() {
            let what = format!("animations[{a}].channels[{c}].target");
            if ch.target.node.value() >= json.nodes.len() {
                let what = format!("{what}.node");
                return missing(what, ch.target.node.value(), json.nodes.len(), "node");
            }
            if let Checked::Invalid = ch.target.path {
                return Err(format!(
                    "{what}.path: not one of translation, rotation, scale, weights"
                ));
            }
        }
    }
    for (i, img) in json.images.iter().enumerate() {
        if img.buffer_view.is_some() && img.mime_type.is_none() {
            return Err(format!("images[{i}]: a bufferView needs a mimeType"));
        }
        if img.buffer_view.is_none() && img.uri.is_none() {
            return Err(format!("images[{i}]: neither a uri nor a bufferView"));
        }
    }
    let document = gltf::Document::from_json(g.document.into_json()).map_err(|e| e.to_string())?;
    Ok(gltf::Gltf {
        document,
        blob: g.blob,
    })
}
