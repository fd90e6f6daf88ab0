//! The WGSL of the sum of sines parses and validates with naga 30 (the naga of wgpu 30), and
//! its uniform layout matches the Rust mirror byte for byte.

use seafrost_ocean::{
    SINES_MAX_WAVES, SINES_WGSL, SineWave, SinesEvalOut, SinesEvalParams, SinesUniform,
    sines_eval_compute_wgsl, sines_wgsl_with_binding,
};
use std::mem::{offset_of, size_of};

fn validate(src: &str) -> naga::Module {
    let module = match naga::front::wgsl::parse_str(src) {
        Ok(m) => m,
        Err(e) => panic!("WGSL parse error:\n{}", e.emit_to_string(src)),
    };
    // The strictest capability set: nothing beyond core WGSL.
    let mut v = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    );
    if let Err(e) = v.validate(&module) {
        panic!("WGSL validation error:\n{}", e.emit_to_string(src));
    }
    module
}

fn struct_layout(m: &naga::Module, name: &str) -> (u32, Vec<(String, u32)>) {
    for (_, ty) in m.types.iter() {
        if ty.name.as_deref() == Some(name)
            && let naga::TypeInner::Struct { members, span } = &ty.inner
        {
            return (
                *span,
                members
                    .iter()
                    .map(|mb| (mb.name.clone().unwrap_or_default(), mb.offset))
                    .collect(),
            );
        }
    }
    panic!("struct {name} not found");
}

#[test]
fn sines_wgsl_validates_alone() {
    validate(SINES_WGSL);
}

#[test]
fn sines_wgsl_validates_in_a_vertex_shader() {
    let src = format!(
        "{SINES_WGSL}
struct VsOut {{
    @builtin(position) pos: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) jacobian: f32,
}}

@vertex
fn vs_main(@location(0) grid: vec2<f32>) -> VsOut {{
    let s = ocean_sines(grid, 1.5);
    var o: VsOut;
    o.pos = vec4<f32>(grid.x + s.offset.x, s.offset.y, grid.y + s.offset.z, 1.0);
    o.normal = s.normal;
    o.jacobian = s.jacobian;
    return o;
}}
"
    );
    validate(&src);
}

#[test]
fn rebinding_and_the_compute_evaluator_validate() {
    let src = sines_wgsl_with_binding(0, 3);
    assert!(src.contains("@group(0) @binding(3) var<uniform> ocean_sines_waves"));
    assert!(!src.contains("@group(2) @binding(0) var<uniform>"));
    validate(&src);
    let m = validate(&sines_eval_compute_wgsl());
    assert!(m.entry_points.iter().any(|e| e.name == "ocean_sines_eval"));
    let (span, _) = struct_layout(&m, "SinesEvalOut");
    assert_eq!(span as usize, size_of::<SinesEvalOut>());
    let (span, _) = struct_layout(&m, "SinesEvalParams");
    assert_eq!(span as usize, size_of::<SinesEvalParams>());
}

#[test]
fn uniform_layout_matches_the_rust_mirror() {
    let m = validate(SINES_WGSL);
    let (span, members) = struct_layout(&m, "SineWave");
    assert_eq!(span as usize, size_of::<SineWave>());
    assert_eq!(span, 32);
    let rust = [
        ("dir", offset_of!(SineWave, dir)),
        ("k", offset_of!(SineWave, k)),
        ("omega", offset_of!(SineWave, omega)),
        ("amplitude", offset_of!(SineWave, amplitude)),
        ("phase", offset_of!(SineWave, phase)),
        ("chop", offset_of!(SineWave, chop)),
        ("pad", offset_of!(SineWave, pad)),
    ];
    for ((name, off), (wname, woff)) in rust.iter().zip(&members) {
        assert_eq!(name, wname);
        assert_eq!(*off as u32, *woff, "{name}");
    }
    let (span, members) = struct_layout(&m, "SinesUniform");
    assert_eq!(span as usize, size_of::<SinesUniform>());
    assert_eq!(span, 2064);
    let waves = members.iter().find(|(n, _)| n == "waves").expect("waves");
    assert_eq!(waves.1 as usize, offset_of!(SinesUniform, waves));
    // The array: 64 elements, stride 32.
    let arr = m
        .types
        .iter()
        .find_map(|(_, t)| match t.inner {
            naga::TypeInner::Array {
                size: naga::ArraySize::Constant(n),
                stride,
                ..
            } => Some((n.get(), stride)),
            _ => None,
        })
        .expect("array type");
    assert_eq!(arr, (SINES_MAX_WAVES as u32, 32));
    assert!(SINES_WGSL.contains(&format!("const SINES_MAX_WAVES: u32 = {SINES_MAX_WAVES}u;")));
}
