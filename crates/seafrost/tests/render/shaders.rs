//! Every WGSL file of the crate composes (naga_oil, as pipelines compose them) and passes
//! naga's validator, and every pipeline is created on the test adapter without a wgpu
//! validation error. The files are found by walking `src/`: no hand-kept list.

use crate::common;

use naga::valid::{Capabilities, ValidationFlags, Validator};
use seafrost::post::bloom::Bloom;
use seafrost::post::exposure::AutoExposure;
use seafrost::post::grade::GradePass;
use seafrost::post::tonemap::TonemapPass;
use seafrost::render::{RenderSettings, Renderer};
use seafrost::shaders;
use std::path::Path;

/// Every `.wgsl` file under `crates/seafrost/src`: (path relative to `src`, text), sorted.
fn wgsl_files() -> Vec<(String, String)> {
    fn walk(dir: &Path, root: &Path, out: &mut Vec<(String, String)>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.expect("directory entry").path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, root, out);
            } else if p.extension().is_some_and(|x| x == "wgsl") {
                let rel = p.strip_prefix(root).expect("under src").to_string_lossy();
                let text = std::fs::read_to_string(&p).expect("read a .wgsl file");
                out.push((rel.replace('\\', "/"), text));
            }
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = Vec::new();
    walk(&root, &root, &mut out);
    out
}

/// Each file composed as pipelines compose theirs. A shared module (it has
/// `#define_import_path`) must be registered in `shaders::MODULES` with this very text, and is
/// composed on its own, every item of it; any other file is a top-level shader and must
/// compose. Failures are collected, not panicked.
fn compose_every_file() -> (Vec<(String, bool, naga::Module)>, Vec<String>) {
    let mut modules = Vec::new();
    let mut failures = Vec::new();
    for (file, text) in wgsl_files() {
        let shared = shaders::import_path(&text);
        if let Some(path) = shared {
            match shaders::MODULES.iter().find(|(f, _)| *f == file) {
                None => failures.push(format!(
                    "{file}: shared module `{path}` is not registered in shaders::MODULES"
                )),
                Some((_, registered)) if *registered != text => {
                    failures.push(format!("{file}: shaders::MODULES holds another text"))
                }
                Some(_) => {}
            }
        }
        match shaders::compose_module(&file, &text) {
            Ok(m) => modules.push((file, shared.is_some(), m)),
            Err(e) => failures.push(format!("{file}: {e}")),
        }
    }
    (modules, failures)
}

#[test]
fn every_shader_composes_and_validates_with_naga() {
    let files = wgsl_files();
    let shared = files
        .iter()
        .filter(|(_, t)| shaders::import_path(t).is_some())
        .count();
    assert!(
        files.len() >= 20 && shared == shaders::MODULES.len(),
        "found {} .wgsl files, {shared} shared modules (shaders::MODULES has {})",
        files.len(),
        shaders::MODULES.len()
    );
    for (file, _) in shaders::MODULES {
        assert!(
            files.iter().any(|(f, _)| f == file),
            "shaders::MODULES names {file}, which is not under src/"
        );
    }
    let (modules, mut failures) = compose_every_file();
    for (file, shared, module) in &modules {
        let mut v = Validator::new(ValidationFlags::all(), Capabilities::all());
        if let Err(e) = v.validate(module) {
            failures.push(format!("{file}: validation error: {e:?}"));
        }
        if !shared && module.entry_points.is_empty() {
            failures.push(format!("{file}: a top-level shader without an entry point"));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} shader files fail:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}

/// GLSL reserves every identifier that starts with `gl_`, and naga's GLSL writer renames a
/// second `gl` in a module to `gl_1`; either makes the GL backend fail to compile the
/// pipeline (this happened with `v_smith`'s local `gl` once frost.wgsl also had one). The GL
/// pipeline test catches it only when run with WGPU_BACKEND=gl; this check runs everywhere,
/// on the composed modules (with naga_oil's renamed imports).
#[test]
fn no_identifier_that_glsl_reserves() {
    let (modules, mut failures) = compose_every_file();
    assert!(modules.len() >= 20, "composed only {} files", modules.len());
    for (label, _, module) in &modules {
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

/// Each shared module has its own import path (the composer would replace a module silently
/// by a later one of the same path).
#[test]
fn shared_module_import_paths_are_unique() {
    let mut paths: Vec<&str> = shaders::MODULES
        .iter()
        .map(|(f, t)| shaders::import_path(t).unwrap_or_else(|| panic!("{f}: no import path")))
        .collect();
    paths.push(shaders::SINES_MODULE);
    paths.sort();
    let n = paths.len();
    paths.dedup();
    assert_eq!(paths.len(), n, "duplicate import paths");
}

/// A shader that does not compose (here an unknown import) reaches the same error report as a
/// wgpu validation error, and nothing panics.
#[test]
fn gpu_shader_reports_a_shader_that_does_not_compose() {
    let gpu = common::gpu();
    let _ = gpu.shader(
        "deliberately unknown import",
        "#import seafrost::nowhere::thing\n@fragment fn fs() -> @location(0) vec4f { return thing(); }\n",
    );
    let err = gpu
        .check_errors()
        .expect_err("a shader that does not compose is reported");
    assert!(err.to_string().contains("seafrost::nowhere"), "{err}");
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
        wgpu::TextureFormat::Bgra8Unorm,
        wgpu::TextureFormat::Rgba8UnormSrgb,
        wgpu::TextureFormat::Bgra8UnormSrgb,
    ] {
        let _grade = GradePass::new(&gpu, format).expect("the grade takes sRGB targets too");
        // The tonemapper writes sRGB-encoded values itself: an sRGB target is refused.
        let tonemap = TonemapPass::new(&gpu, format);
        assert_eq!(tonemap.is_ok(), !format.is_srgb(), "{format:?}");
    }
    common::assert_no_gpu_errors(&gpu);
}
