//! Struct layouts as naga lays them out, for the tests that keep the `#[repr(C)]` uniform
//! mirrors in step with the WGSL.

/// A WGSL struct's size and its members' byte offsets, in declaration order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StructLayout {
    pub size: u32,
    pub members: Vec<(String, u32)>,
}

/// `name` without naga_oil's module decoration (`FrameX_naga_oil_mod_X…X` is `Frame`).
pub fn undecorated(name: &str) -> &str {
    name.split_once("X_naga_oil_mod_X")
        .map_or(name, |(item, _)| item)
}

/// The layout of struct `name` (undecorated) in `module`: the size from naga's
/// [`naga::proc::Layouter`] and the member offsets that naga's front end computed with it.
/// `None` when the module has no such struct (a composed module keeps only what it uses).
pub fn wgsl_struct_layout(module: &naga::Module, name: &str) -> Option<StructLayout> {
    let (handle, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref().map(undecorated) == Some(name))?;
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        return None;
    };
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).ok()?;
    let size = layouter[handle].size;
    debug_assert_eq!(size, *span);
    Some(StructLayout {
        size,
        members: members
            .iter()
            .map(|m| {
                let n = m.name.as_deref().map_or("", undecorated);
                (n.to_owned(), m.offset)
            })
            .collect(),
    })
}

/// Compare WGSL struct `wgsl` in `module` with a Rust mirror's layout: its size and each
/// WGSL member's offset, matched by name (`(size_of, [(wgsl member, offset_of)])`, see
/// `rust_layout!`). Every WGSL member must be named on the Rust side and every name there
/// must be a WGSL member, so that a field added on one side only fails too.
pub fn check_layout(
    module: &naga::Module,
    wgsl: &str,
    rust: (usize, Vec<(&str, usize)>),
) -> Result<(), String> {
    let l = wgsl_struct_layout(module, wgsl)
        .ok_or_else(|| format!("the composed module has no struct `{wgsl}`"))?;
    let (size, fields) = rust;
    let mut errs = Vec::new();
    if l.size as usize != size {
        errs.push(format!("size: WGSL {} bytes, Rust {size}", l.size));
    }
    for (name, offset) in &l.members {
        match fields.iter().find(|(n, _)| n == name) {
            Some((_, o)) if *o == *offset as usize => {}
            Some((_, o)) => errs.push(format!("`{name}`: WGSL offset {offset}, Rust {o}")),
            None => errs.push(format!("`{name}` (WGSL offset {offset}) has no Rust field")),
        }
    }
    for (name, o) in &fields {
        if !l.members.iter().any(|(n, _)| n == name) {
            errs.push(format!("Rust `{name}` (offset {o}) is not a WGSL member"));
        }
    }
    if errs.is_empty() {
        Ok(())
    } else {
        Err(format!("`{wgsl}` differs: {}", errs.join("; ")))
    }
}

/// `(size_of::<T>(), [(WGSL member, offset_of!(T, field))])` for [`check_layout`]:
/// `rust_layout!(T { a, b, wgsl_name = rust_field, pad3 = _pad + 4 })`: a plain `field` is the
/// WGSL member of the same name; `name = field (+ bytes)` maps a differently named one.
#[cfg(test)]
macro_rules! rust_layout {
    ($ty:ty { $($body:tt)* }) => {{
        #[allow(unused_mut)]
        let mut v: Vec<(&'static str, usize)> = Vec::new();
        $crate::shaders::rust_layout!(@m v, $ty, $($body)*);
        (std::mem::size_of::<$ty>(), v)
    }};
    (@m $v:ident, $ty:ty, ) => {};
    (@m $v:ident, $ty:ty, $w:ident = $f:ident + $add:literal $(, $($rest:tt)*)?) => {
        $v.push((stringify!($w), std::mem::offset_of!($ty, $f) + $add));
        $crate::shaders::rust_layout!(@m $v, $ty, $($($rest)*)?);
    };
    (@m $v:ident, $ty:ty, $w:ident = $f:ident $(, $($rest:tt)*)?) => {
        $v.push((stringify!($w), std::mem::offset_of!($ty, $f)));
        $crate::shaders::rust_layout!(@m $v, $ty, $($($rest)*)?);
    };
    (@m $v:ident, $ty:ty, $f:ident $(, $($rest:tt)*)?) => {
        $v.push((stringify!($f), std::mem::offset_of!($ty, $f)));
        $crate::shaders::rust_layout!(@m $v, $ty, $($($rest)*)?);
    };
}
#[cfg(test)]
pub(crate) use rust_layout;

#[cfg(test)]
mod tests {
    use super::*;

    #[allow(dead_code)] // read through `offset_of!` only
    #[repr(C)]
    struct Mirror {
        a: [f32; 4],
        b: u32,
        c: u32,
        _pad: [u32; 2],
    }

    const WGSL: &str = "struct S { a: vec4f, b: u32, c: u32, p0: u32, p1: u32 }\n\
                        @group(0) @binding(0) var<uniform> s: S;\n\
                        @fragment fn fs() -> @location(0) vec4f { return s.a; }\n";

    /// The comparison is not vacuous: a wrong offset, a missing or an extra field all fail.
    #[test]
    fn check_layout_finds_each_kind_of_difference() {
        let m = super::super::compose_module("layout test", WGSL).unwrap();
        let l = wgsl_struct_layout(&m, "S").unwrap();
        assert_eq!(l.size, 32);
        assert_eq!(l.members[1], ("b".to_owned(), 16));
        check_layout(
            &m,
            "S",
            rust_layout!(Mirror { a, b, c, p0 = _pad, p1 = _pad + 4 }),
        )
        .unwrap();
        let wrong = rust_layout!(Mirror { a, b = c, c, p0 = _pad, p1 = _pad + 4 });
        assert!(check_layout(&m, "S", wrong).unwrap_err().contains("`b`"));
        let missing = rust_layout!(Mirror { a, b, c, p0 = _pad });
        assert!(check_layout(&m, "S", missing).unwrap_err().contains("`p1`"));
        let extra = rust_layout!(Mirror { a, b, c, p0 = _pad, p1 = _pad + 4, q = c });
        assert!(check_layout(&m, "S", extra).unwrap_err().contains("`q`"));
        assert!(check_layout(&m, "Nope", (0, vec![])).is_err());
    }
}
