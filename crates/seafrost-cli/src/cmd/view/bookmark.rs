//! Camera bookmarks: the viewer's current camera saved into the scene file as a key of its
//! flight (`[camera] keys`), editing the file in place with `toml_edit` so that its comments,
//! order and layout stay as the author wrote them.

use seafrost::scene::CameraPose;
use std::path::Path;
use toml_edit::{Array, DocumentMut, InlineTable, Item, Table, Value};

fn coords(v: glam::Vec3) -> Value {
    // Millimetres are enough for a camera key, and keep the file readable.
    let r = |x: f32| ((f64::from(x) * 1000.0).round() / 1000.0).clamp(-1e9, 1e9);
    let mut a = Array::new();
    a.extend([r(v.x), r(v.y), r(v.z)]);
    Value::Array(a)
}

/// `text` (a scene file) with `pose` appended to `[camera] keys`. The camera table and its
/// keys are created when missing; keys written as `[[camera.keys]]` tables get one more table.
pub fn append_camera_key(text: &str, pose: &CameraPose) -> Result<String, String> {
    let mut doc: DocumentMut = text
        .parse()
        .map_err(|e: toml_edit::TomlError| format!("the scene file does not parse: {e}"))?;
    let camera = doc
        .entry("camera")
        .or_insert_with(|| Item::Table(Table::new()));
    let Some(camera) = camera.as_table_like_mut() else {
        return Err("`camera` in the scene file is not a table".into());
    };
    let mut key = InlineTable::new();
    key.insert("position", coords(pose.position));
    key.insert("target", coords(pose.target));
    match camera.get_mut("keys") {
        None => {
            let mut a = Array::new();
            a.push(key);
            camera.insert("keys", Item::Value(Value::Array(a)));
        }
        Some(Item::Value(Value::Array(a))) => {
            // One key per line, as the project's scene files write them.
            let mut v = Value::InlineTable(key);
            v.decor_mut().set_prefix("\n  ");
            a.push_formatted(v);
            a.set_trailing("\n");
            a.set_trailing_comma(true);
        }
        Some(Item::ArrayOfTables(t)) => t.push(key.into_table()),
        Some(_) => return Err("`camera.keys` in the scene file is not an array".into()),
    }
    Ok(doc.to_string())
}

/// Append `pose` to the camera keys of the scene file at `path`, writing it back in place.
pub fn save_camera_key(path: &Path, pose: &CameraPose) -> Result<(), String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    let out = append_camera_key(&text, pose).map_err(|e| format!("{}: {e}", path.display()))?;
    // Write beside it and rename over it, so that a failed write leaves the file as it was.
    let tmp = path.with_extension("toml.seafrost-tmp");
    std::fs::write(&tmp, out).map_err(|e| format!("{}: cannot write: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: cannot replace: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn pose() -> CameraPose {
        CameraPose {
            position: Vec3::new(1.0, 2.5, -3.25),
            target: Vec3::new(0.0, 1.0, 0.1234567),
            roll: 0.0,
        }
    }

    fn keys(text: &str) -> Vec<seafrost::scene_file::KeyDesc> {
        let f = seafrost::scene_file::parse_scene_file(text, "t.toml").expect("parses");
        f.camera.expect("camera").keys
    }

    #[test]
    fn appends_to_inline_keys_and_keeps_comments() {
        let text = "# my scene\n[camera]\n# the flight\nduration = 10.0\nkeys = [\n  { position = [0.0, 5.0, 20.0], target = [0.0, 0.0, 0.0] },\n]\n";
        let out = append_camera_key(text, &pose()).unwrap();
        assert!(
            out.contains("# my scene") && out.contains("# the flight"),
            "{out}"
        );
        let k = keys(&out);
        assert_eq!(k.len(), 2);
        assert_eq!(k[1].position, [1.0, 2.5, -3.25]);
        assert_eq!(k[1].target, [0.0, 1.0, 0.123]);
    }

    #[test]
    fn creates_the_camera_and_handles_key_tables() {
        let out = append_camera_key("name = \"x\"\n", &pose()).unwrap();
        assert_eq!(keys(&out).len(), 1);
        let tables =
            "[camera]\n[[camera.keys]]\nposition = [0.0, 5.0, 20.0]\ntarget = [0.0, 0.0, 0.0]\n";
        let out = append_camera_key(tables, &pose()).unwrap();
        assert_eq!(keys(&out).len(), 2, "{out}");
    }

    #[test]
    fn bad_files_are_errors() {
        assert!(
            append_camera_key("[camera\n", &pose())
                .unwrap_err()
                .contains("does not parse")
        );
        assert!(
            append_camera_key("camera = 3\n", &pose())
                .unwrap_err()
                .contains("not a table")
        );
        assert!(
            append_camera_key("[camera]\nkeys = 3\n", &pose())
                .unwrap_err()
                .contains("not an array")
        );
    }
}
