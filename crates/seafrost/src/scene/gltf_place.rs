//! Where in a glTF file's JSON an import error is: its line and column.
//!
//! The `gltf` crate reports validation errors with a JSON path (`nodes[0].mesh: Index out of
//! bounds`), and the importer names what it was reading (`node 3 ...`, `mesh 2 ('hull')
//! primitive 1: ...`, `image 4: ...`). [`place`] turns either into a path of keys and indices,
//! finds that value in the JSON text (a `.gltf` file, or a `.glb`'s JSON chunk) with a small
//! scanner, and returns its line and column, so that an error reads
//! `boat.gltf:41:17: nodes[3].mesh: Index out of bounds` rather than pointing at the file.

use super::SceneError;

/// `e` with the line and column, in the glTF's JSON, of what it is about: `boat.gltf:41:17`, or
/// `boat.glb (JSON chunk, 41:17)`. A JSON syntax error's own "at line L column C" moves there.
pub(crate) fn at_json_place(e: SceneError, bytes: &[u8]) -> SceneError {
    let SceneError::Gltf { path, mut message } = e else {
        return e;
    };
    let Some((text, glb)) = json_text(bytes) else {
        return SceneError::Gltf { path, message };
    };
    let found = match syntax_place(&message) {
        Some((cut, l, c)) => {
            message.truncate(cut);
            Some((l, c))
        }
        None => place(text, &message),
    };
    let path = match (found, glb) {
        (Some((l, c)), false) => format!("{path}:{l}:{c}"),
        (Some((l, c)), true) => format!("{path} (JSON chunk, {l}:{c})"),
        (None, _) => path,
    };
    SceneError::Gltf { path, message }
}

/// serde_json's " at line L column C" at the end of a message: where it starts, L and C.
fn syntax_place(message: &str) -> Option<(usize, usize, usize)> {
    let cut = message.rfind(" at line ")?;
    let (l, c) = message[cut + " at line ".len()..].split_once(" column ")?;
    Some((cut, l.parse().ok()?, c.trim().parse().ok()?))
}

/// One step of a JSON path.
#[derive(Clone, Debug, PartialEq)]
enum Seg {
    Key(String),
    Index(usize),
}

/// The JSON text of glTF `bytes`: the whole file, or a GLB's first chunk when it is JSON.
/// The second value is true for a GLB (its lines are those of the chunk).
pub(crate) fn json_text(bytes: &[u8]) -> Option<(&str, bool)> {
    if bytes.starts_with(b"glTF") {
        let len = u32::from_le_bytes(bytes.get(12..16)?.try_into().ok()?) as usize;
        if bytes.get(16..20)? != b"JSON" {
            return None;
        }
        let chunk = bytes.get(20..20usize.checked_add(len)?)?;
        return std::str::from_utf8(chunk).ok().map(|t| (t, true));
    }
    std::str::from_utf8(bytes).ok().map(|t| (t, false))
}

/// The line and column (1-based, in characters) of the value an import `message` is about,
/// in glTF JSON `text`; `None` when the message names no place or the place is not there.
pub(crate) fn place(text: &str, message: &str) -> Option<(usize, usize)> {
    let path = path_of(message)?;
    let offset = locate(text.as_bytes(), &path)?;
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Some((line, column))
}

/// The JSON path an import message is about (see the module's documentation).
fn path_of(message: &str) -> Option<Vec<Seg>> {
    if let Some(i) = message.find("invalid glTF: ") {
        let rest = &message[i + "invalid glTF: ".len()..];
        return parse_path(rest.split(": ").next()?);
    }
    let words: Vec<&str> = message.split_whitespace().take(5).collect();
    let number = |w: &str| w.trim_end_matches(':').parse::<usize>().ok();
    let top = |word: &str| -> Option<&'static str> {
        Some(match word {
            "node" => "nodes",
            "mesh" => "meshes",
            "image" => "images",
            "skin" => "skins",
            "animation" => "animations",
            "accessor" => "accessors",
            "buffer" => "buffers",
            "material" => "materials",
            "texture" => "textures",
            "camera" => "cameras",
            "scene" => "scenes",
            _ => return None,
        })
    };
    // "buffer view N" is bufferViews[N].
    if let ["buffer", "view", n, ..] = words.as_slice() {
        return Some(vec![Seg::Key("bufferViews".into()), Seg::Index(number(n)?)]);
    }
    let mut path = vec![
        Seg::Key(top(words.first()?)?.into()),
        Seg::Index(number(words.get(1)?)?),
    ];
    // "mesh N ('name') primitive P".
    if path[0] == Seg::Key("meshes".into())
        && let Some(p) = words.iter().position(|w| *w == "primitive")
        && let Some(n) = words.get(p + 1).and_then(|w| number(w))
    {
        path.extend([Seg::Key("primitives".into()), Seg::Index(n)]);
    }
    Some(path)
}

/// `nodes[0].children[2]` as segments.
fn parse_path(text: &str) -> Option<Vec<Seg>> {
    let mut out = vec![];
    for part in text.trim().split('.') {
        let (key, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if !key.is_empty() {
            out.push(Seg::Key(key.to_string()));
        }
        while let Some(r) = rest.strip_prefix('[') {
            let end = r.find(']')?;
            out.push(Seg::Index(r[..end].parse().ok()?));
            rest = &r[end + 1..];
        }
        if !rest.is_empty() {
            return None;
        }
    }
    (!out.is_empty()).then_some(out)
}

/// Nesting deeper than this is not followed (the scanner recurses once a level).
const MAX_DEPTH: usize = 64;

/// The byte offset of the value at `path` in JSON `s`.
fn locate(s: &[u8], path: &[Seg]) -> Option<usize> {
    let mut at = ws(s, 0);
    for seg in path {
        at = match (s.get(at)?, seg) {
            (b'{', Seg::Key(k)) => member(s, at, k)?,
            (b'[', Seg::Index(i)) => element(s, at, *i)?,
            _ => return None,
        };
    }
    Some(at)
}

fn ws(s: &[u8], mut i: usize) -> usize {
    while s.get(i).is_some_and(|c| c.is_ascii_whitespace()) {
        i += 1;
    }
    i
}

/// In the object at `i`, the start of the value of key `k`.
fn member(s: &[u8], i: usize, k: &str) -> Option<usize> {
    let mut at = ws(s, i + 1);
    loop {
        if s.get(at)? == &b'}' {
            return None;
        }
        let end = skip_string(s, at)?;
        let key = &s[at + 1..end - 1];
        at = ws(s, end);
        if s.get(at)? != &b':' {
            return None;
        }
        at = ws(s, at + 1);
        if key == k.as_bytes() {
            return Some(at);
        }
        at = ws(s, skip_value(s, at, 0)?);
        match s.get(at)? {
            b',' => at = ws(s, at + 1),
            _ => return None,
        }
    }
}

/// In the array at `i`, the start of element `n`.
fn element(s: &[u8], i: usize, n: usize) -> Option<usize> {
    let mut at = ws(s, i + 1);
    for _ in 0..n {
        if s.get(at)? == &b']' {
            return None;
        }
        at = ws(s, skip_value(s, at, 0)?);
        match s.get(at)? {
            b',' => at = ws(s, at + 1),
            _ => return None,
        }
    }
    (s.get(at)? != &b']').then_some(at)
}

/// The offset just past the string that starts at `i`.
fn skip_string(s: &[u8], i: usize) -> Option<usize> {
    if s.get(i)? != &b'"' {
        return None;
    }
    let mut j = i + 1;
    loop {
        match s.get(j)? {
            b'\\' => j += 2,
            b'"' => return Some(j + 1),
            _ => j += 1,
        }
    }
}

/// The offset just past the value that starts at `i`.
fn skip_value(s: &[u8], i: usize, depth: usize) -> Option<usize> {
    if depth > MAX_DEPTH {
        return None;
    }
    match s.get(i)? {
        b'"' => skip_string(s, i),
        open @ (b'{' | b'[') => {
            let close = if *open == b'{' { b'}' } else { b']' };
            let mut at = ws(s, i + 1);
            if s.get(at)? == &close {
                return Some(at + 1);
            }
            loop {
                if *open == b'{' {
                    at = ws(s, skip_string(s, at)?);
                    if s.get(at)? != &b':' {
                        return None;
                    }
                    at = ws(s, at + 1);
                }
                at = ws(s, skip_value(s, at, depth + 1)?);
                match s.get(at)? {
                    b',' => at = ws(s, at + 1),
                    c if *c == close => return Some(at + 1),
                    _ => return None,
                }
            }
        }
        _ => {
            // A number, true, false or null: up to the next delimiter.
            let mut j = i;
            while s
                .get(j)
                .is_some_and(|c| !matches!(c, b',' | b']' | b'}') && !c.is_ascii_whitespace())
            {
                j += 1;
            }
            (j > i).then_some(j)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = r#"{
  "asset": {"version": "2.0", "generator": "a \"quoted\" one"},
  "nodes": [
    {"name": "a", "children": [1]},
    {"name": "b", "mesh": 7, "translation": [1.5, -2e3, 0]}
  ],
  "meshes": [{"primitives": [{"attributes": {}}, {"attributes": {"POSITION": 0}}]}]
}"#;

    #[test]
    fn finds_validation_paths() {
        assert_eq!(
            place(
                DOC,
                "not a valid glTF file: invalid glTF: nodes[1].mesh: Index out of bounds;"
            ),
            Some((5, 27))
        );
        assert_eq!(
            place(DOC, "invalid glTF: nodes[0].children[0]: x"),
            Some((4, 32))
        );
    }

    #[test]
    fn finds_what_the_importer_names() {
        assert_eq!(place(DOC, "node 1 is reached twice"), Some((5, 5)));
        assert_eq!(
            place(
                DOC,
                "mesh 0 ('hull') primitive 1: POSITION has non-finite values"
            ),
            Some((7, 50))
        );
        assert_eq!(place(DOC, "node 9 is reached twice"), None);
        assert_eq!(place(DOC, "the file has no scene"), None);
    }

    #[test]
    fn syntax_errors_move_their_place_to_the_front() {
        let e = SceneError::Gltf {
            path: "x.gltf".into(),
            message: "not a valid glTF file: expected a string at line 3 column 22".into(),
        };
        assert_eq!(
            at_json_place(e, b"{}").to_string(),
            "x.gltf:3:22: not a valid glTF file: expected a string"
        );
    }

    #[test]
    fn survives_any_text() {
        for text in ["", "{", "[[[[", "{\"nodes\": [", "\"", "{\"nodes\":[1,"] {
            assert_eq!(place(text, "node 1 x"), None, "{text:?}");
        }
        let deep = "[".repeat(10_000);
        assert_eq!(locate(deep.as_bytes(), &[Seg::Index(1)]), None);
    }

    #[test]
    fn reads_the_json_chunk_of_a_glb() {
        let json = br#"{"nodes":[{}]}  "#;
        let mut glb = b"glTF".to_vec();
        glb.extend(2u32.to_le_bytes());
        glb.extend(((20 + json.len()) as u32).to_le_bytes());
        glb.extend((json.len() as u32).to_le_bytes());
        glb.extend(b"JSON");
        glb.extend(json);
        assert_eq!(json_text(&glb), Some((r#"{"nodes":[{}]}  "#, true)));
        assert_eq!(json_text(&glb[..18]), None);
    }
}
