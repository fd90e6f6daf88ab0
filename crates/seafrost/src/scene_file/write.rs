//! Writing a description back out as TOML.

use super::SceneFile;

/// Write a scene description as TOML that [`parse_scene_file`](super::parse_scene_file) reads back to an equal
/// description. Layout: top-level keys, then the single tables, then the arrays of tables,
/// each entry's keys on one line each (`name` first), nested values inline.
pub fn to_toml(f: &SceneFile, header: &str) -> String {
    let v = toml::Value::try_from(f).expect("scene descriptions serialise to TOML");
    let toml::Value::Table(t) = v else {
        unreachable!("a struct serialises to a table")
    };
    let mut out = String::new();
    for line in header.lines() {
        out.push_str(&format!("# {line}\n").replace("# \n", "#\n"));
    }
    if !header.is_empty() {
        out.push('\n');
    }
    let order = [
        "version",
        "name",
        "sun",
        "camera",
        "sea",
        "render",
        "textures",
        "terrain",
        "meshes",
        "materials",
        "objects",
        "gltf",
        "lights",
        "emitters",
        "water_decals",
    ];
    let mut keys: Vec<&String> = t.keys().collect();
    keys.sort_by_key(|k| order.iter().position(|o| o == k).unwrap_or(order.len()));
    // Plain values first.
    for k in &keys {
        let v = &t[k.as_str()];
        if !matches!(v, toml::Value::Table(_)) && !is_table_array(v) {
            out.push_str(&format!("{} = {}\n", k, value(v)));
        }
    }
    for k in &keys {
        match &t[k.as_str()] {
            toml::Value::Table(tab) => {
                out.push_str(&format!("\n[{k}]\n"));
                for (kk, vv) in ordered(tab) {
                    out.push_str(&format!("{kk} = {}\n", value(vv)));
                }
            }
            v if is_table_array(v) => {
                let toml::Value::Array(a) = v else {
                    unreachable!()
                };
                for e in a {
                    let toml::Value::Table(tab) = e else {
                        unreachable!()
                    };
                    out.push_str(&format!("\n[[{k}]]\n"));
                    for (kk, vv) in ordered(tab) {
                        out.push_str(&format!("{kk} = {}\n", value(vv)));
                    }
                }
            }
            _ => {}
        }
    }
    out
}

fn is_table_array(v: &toml::Value) -> bool {
    matches!(v, toml::Value::Array(a) if !a.is_empty() && a.iter().all(|e| matches!(e, toml::Value::Table(_))))
}

fn ordered(t: &toml::Table) -> Vec<(&String, &toml::Value)> {
    let mut v: Vec<(&String, &toml::Value)> = t.iter().collect();
    v.sort_by_key(|(k, _)| (k.as_str() != "name", k.as_str() != "kind", (*k).clone()));
    v
}

fn float(x: f64) -> String {
    let f = x as f32;
    if x.is_finite() && f as f64 != x {
        // An f64 setting (the ocean's) that no f32 holds: all its digits.
        return if x.fract() == 0.0 && x.abs() < 1e15 {
            format!("{x:.1}")
        } else {
            format!("{x}")
        };
    }
    if f.is_nan() {
        "nan".into()
    } else if f.is_infinite() {
        if f > 0.0 { "inf".into() } else { "-inf".into() }
    } else if f.fract() == 0.0 && f.abs() < 1e15 {
        format!("{f:.1}")
    } else {
        format!("{f}")
    }
}

fn value(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(x) => float(*x),
        toml::Value::Array(a) if is_table_array(v) => {
            let mut s = String::from("[\n");
            for e in a {
                s.push_str(&format!("  {},\n", value(e)));
            }
            s.push(']');
            s
        }
        toml::Value::Array(a) => {
            format!("[{}]", a.iter().map(value).collect::<Vec<_>>().join(", "))
        }
        toml::Value::Table(t) => {
            let inner: Vec<String> = ordered(t)
                .into_iter()
                .map(|(k, v)| format!("{k} = {}", value(v)))
                .collect();
            format!("{{ {} }}", inner.join(", "))
        }
        other => other.to_string(),
    }
}
