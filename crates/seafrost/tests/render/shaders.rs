//! Every composed WGSL shader passes naga's validator, and every pipeline is created on the
//! test adapter without a wgpu validation error.

use crate::common;

use naga::valid::{Capabilities, ValidationFlags, Validator};
use seafrost::post::bloom::Bloom;
use seafrost::post::exposure::AutoExposure;
use seafrost::post::grade::GradePass;
use seafrost::post::tonemap::TonemapPass;
use seafrost::render::{RenderSettings, Renderer};

#[test]
fn every_shader_parses_and_validates_with_naga() {
    let all = seafrost::shaders::all();
    assert!(
        all.len() >= 5,
        "shaders::all() lists only {} shaders",
        all.len()
    );
    let mut failures = Vec::new();
    for (label, source) in &all {
        let module = match naga::front::wgsl::parse_str(source) {
            Ok(m) => m,
            Err(e) => {
                failures.push(format!(
                    "{label}: parse error\n{}",
                    e.emit_to_string(source)
                ));
                continue;
            }
        };
        let mut v = Validator::new(ValidationFlags::all(), Capabilities::all());
        if let Err(e) = v.validate(&module) {
            failures.push(format!(
                "{label}: validation error\n{}",
                e.emit_to_string(source)
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} shaders fail:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n")
    );
}

/// GLSL reserves every identifier that starts with `gl_`, and naga's GLSL writer renames a
/// second `gl` in a module to `gl_1`; either makes the GL backend fail to compile the
/// pipeline (this happened with `v_smith`'s local `gl` once frost.wgsl also had one). The GL
/// pipeline test catches it only when run with WGPU_BACKEND=gl; this check runs everywhere.
#[test]
fn no_identifier_that_glsl_reserves() {
    let mut failures = Vec::new();
    for (label, source) in seafrost::shaders::all() {
        let module = naga::front::wgsl::parse_str(&source).expect("parses (see the naga test)");
        let mut names: Vec<String> = Vec::new();
        let functions = module
            .functions
            .iter()
            .map(|(_, f)| f)
            .chain(module.entry_points.iter().map(|e| &e.function));
        for f in functions {
            names.extend(f.name.clone());
            names.extend(f.arguments.iter().filter_map(|a| a.name.clone()));
            names.extend(f.local_variables.iter().filter_map(|(_, v)| v.name.clone()));
            names.extend(f.named_expressions.values().cloned());
        }
        names.extend(
            module
                .global_variables
                .iter()
                .filter_map(|(_, g)| g.name.clone()),
        );
        names.extend(module.constants.iter().filter_map(|(_, c)| c.name.clone()));
        let reserved: Vec<&String> = names.iter().filter(|n| n.starts_with("gl_")).collect();
        let gl_count = names.iter().filter(|n| *n == "gl").count();
        if !reserved.is_empty() || gl_count > 1 {
            failures.push(format!(
                "{label}: reserved names {reserved:?}, `gl` declared {gl_count} times"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The harness is not vacuous: a broken shader is reported as a wgpu validation error.
#[test]
fn check_errors_reports_a_broken_pipeline() {
    let gpu = common::gpu();
    let _ = gpu
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("deliberately broken"),
            source: wgpu::ShaderSource::Wgsl(
                "@fragment fn fs() -> @location(0) vec4f { return undefined_name; }".into(),
            ),
        });
    assert!(
        gpu.check_errors().is_err(),
        "an invalid shader module must be reported"
    );
}

#[test]
fn shader_labels_are_unique() {
    let all = seafrost::shaders::all();
    let mut labels: Vec<&str> = all.iter().map(|(l, _)| *l).collect();
    labels.sort();
    let n = labels.len();
    labels.dedup();
    assert_eq!(labels.len(), n, "duplicate shader labels");
}

/// `Renderer::new` builds every renderer pipeline (prepass, base and additive lighting for
/// culled and double-sided materials, shadows, sky LUT and background, skinning, water) and
/// the post passes it owns (bloom, exposure, motion blur, sun shafts, tonemapping); the
/// stand-alone post passes are also built on their own, for several output formats.
#[test]
fn every_pipeline_is_created_without_validation_errors() {
    let gpu = common::gpu();
    // The courtyard has every shading model, double-sided foliage and shadowed point lights;
    // with its sea on, the renderer also builds the water (FFT surface, caustics), and with
    // the water off, the flat placeholder sea.
    let mut with_sea = seafrost::testbed::courtyard(9);
    with_sea.sea.enabled = true;
    let mut no_water = RenderSettings::default();
    no_water.water.enabled = false;
    let cases = [
        (
            "courtyard",
            seafrost::testbed::courtyard(9),
            RenderSettings::default(),
        ),
        (
            "courtyard + water",
            with_sea.clone(),
            RenderSettings::default(),
        ),
        ("courtyard + flat sea", with_sea, no_water),
    ];
    for (what, scene, settings) in cases {
        let r = Renderer::new(&gpu, &scene, (common::W, common::H), settings)
            .unwrap_or_else(|e| panic!("Renderer::new ({what}): {e}"));
        common::assert_no_gpu_errors(&gpu);
        drop(r);
    }
    let _bloom = Bloom::new(&gpu, (common::W, common::H));
    let _bloom_tiny = Bloom::new(&gpu, (1, 1));
    let _exposure = AutoExposure::new(&gpu);
    for format in [
        wgpu::TextureFormat::Rgba8Unorm,
        wgpu::TextureFormat::Rgba8UnormSrgb,
        wgpu::TextureFormat::Bgra8UnormSrgb,
    ] {
        let _tonemap = TonemapPass::new(&gpu, format);
        let _grade = GradePass::new(&gpu, format);
    }
    common::assert_no_gpu_errors(&gpu);
}
