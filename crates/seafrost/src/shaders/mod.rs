//! Shared WGSL modules and shader composition.
//!
//! A shader says what it needs: shared modules name themselves with
//! `#define_import_path seafrost::<name>` and a shader (or another module) imports items with
//! `#import seafrost::common::{FullscreenOut, luma}`. [naga_oil] resolves the imports: every
//! pipeline gets its module from [`compose_module`] (through [`crate::gpu::Gpu::shader`]), and
//! the naga validation test composes every `.wgsl` file of the crate the same way.
//!
//! The shared modules ([`MODULES`]):
//! * `seafrost::common` (`shaders/common.wgsl`): constants, colour helpers, the full-screen
//!   triangle, interleaved gradient noise, the sky table's coordinates, a bilinear helper;
//! * `seafrost::frame` (`shaders/frame.wgsl`): the per-frame uniform block and depth helpers;
//! * `seafrost::lighting` (`shaders/lighting.wgsl`): shading models and light falloff;
//! * `seafrost::noise` (`noise/noise.wgsl`): Perlin's improved noise and the frost octaves;
//! * `seafrost::scene_common` (`shaders/scene_common.wgsl`): group 0 of the lit passes and the
//!   shadow, sky, ambient and fog helpers that read it;
//! * `seafrost::frozen` (`frozen/frozen.wgsl`): the frost layer;
//! * `seafrost::medium` (`water/underwater/medium.wgsl`): the water as a medium (extinction,
//!   in-scatter, the light's falloff with depth) from the frame uniform;
//! * `seafrost::caustic_pattern` (`water/underwater/caustic_pattern.wgsl`): the caustics'
//!   moving pattern, for `water.caustics` and `water.god_rays`;
//! * `seafrost::waterline` (`water/underwater/waterline.wgsl`): the animated surface's height
//!   above a point, from the displacement texture, as physics has it;
//! * `seafrost::shore` (`water/shore/shore.wgsl`): the shore waves from their two textures,
//!   as `seafrost_ocean::shore::ShoreWaves::sample` has them on the CPU;
//! * `seafrost::water` (`water/water_common.wgsl`): the water's uniform, the group-1 bindings
//!   its vertex stage reads and the displaced surface point, for `water.surface` and
//!   `water.rollers`;
//! * `seafrost::roller` (`water/rollers/profile.wgsl`): a rolling wave's cross-section, as
//!   `water::rollers::cpu::section` has it on the CPU;
//! * `seafrost::swash` (`water/swash/level.wgsl`): the swash's cycle on the beach, as
//!   `water::swash::cpu` has it;
//! * `seafrost_ocean::sines`: seafrost-ocean's sum of sines, its uniform at the water pass's
//!   group 1, binding 9.
//!
//! Entry points are never imported (naga_oil keeps only the top-level shader's), so a
//! full-screen pass declares its own three-line `vs_fullscreen` that calls
//! `fullscreen_vertex`. naga_oil renames imported items (`lumaX_naga_oil_mod_X…X`); the
//! top-level shader's own names, its entry points and its pipeline-overridable constants keep
//! theirs.
//!
//! The composed [`naga::Module`] goes to wgpu as IR (`wgpu::ShaderSource::Naga`), not as WGSL
//! written back by naga: the module that the tests validate is exactly the one that every
//! backend translates (SPIR-V for Vulkan, GLSL for GL), `override` constants stay in the IR
//! for wgpu to set per pipeline on every backend, and nothing is parsed twice.

mod layout;

#[cfg(test)]
pub(crate) use layout::rust_layout;
pub use layout::{StructLayout, check_layout, undecorated, wgsl_struct_layout};

use naga_oil::compose::{
    ComposableModuleDescriptor, Composer, NagaModuleDescriptor, ShaderLanguage, ShaderType,
};
use std::collections::HashMap;
use std::sync::{LazyLock, Mutex};

/// The shared modules of this crate, in the order they are added to the composer (a module's
/// imports come before it): the file (relative to `crates/seafrost/src`) and its WGSL.
pub const MODULES: &[(&str, &str)] = &[
    ("shaders/common.wgsl", include_str!("common.wgsl")),
    ("shaders/frame.wgsl", include_str!("frame.wgsl")),
    ("shaders/lighting.wgsl", include_str!("lighting.wgsl")),
    ("noise/noise.wgsl", include_str!("../noise/noise.wgsl")),
    (
        "shaders/scene_common.wgsl",
        include_str!("scene_common.wgsl"),
    ),
    ("frozen/frozen.wgsl", include_str!("../frozen/frozen.wgsl")),
    (
        "water/underwater/medium.wgsl",
        include_str!("../water/underwater/medium.wgsl"),
    ),
    (
        "water/underwater/caustic_pattern.wgsl",
        include_str!("../water/underwater/caustic_pattern.wgsl"),
    ),
    (
        "water/underwater/waterline.wgsl",
        include_str!("../water/underwater/waterline.wgsl"),
    ),
    (
        "water/shore/shore.wgsl",
        include_str!("../water/shore/shore.wgsl"),
    ),
    (
        "water/water_common.wgsl",
        include_str!("../water/water_common.wgsl"),
    ),
    (
        "water/rollers/profile.wgsl",
        include_str!("../water/rollers/profile.wgsl"),
    ),
    (
        "water/swash/level.wgsl",
        include_str!("../water/swash/level.wgsl"),
    ),
];

/// Import path of seafrost-ocean's sum of sines (`seafrost_ocean::SINES_WGSL`).
pub const SINES_MODULE: &str = "seafrost_ocean::sines";
/// Where the composer binds the sines' uniform: the water pass's group 1, binding 9.
pub const SINES_BINDING: (u32, u32) = (1, 9);

/// A shader that does not compose: an unknown import, a WGSL error or a naga validation error.
/// Our own shaders are fixed at build time, so this is a bug; the message has the source.
#[derive(Debug, Clone, thiserror::Error)]
#[error("shader `{label}` does not compose:\n{message}")]
pub struct ShaderError {
    pub label: String,
    pub message: String,
}

struct State {
    composer: Composer,
    /// Composed modules by source text: renderers are created often (tests, resizes).
    cache: HashMap<String, naga::Module>,
}

impl State {
    fn new() -> Result<State, ShaderError> {
        let mut composer = Composer::default();
        let sines = format!(
            "#define_import_path {SINES_MODULE}\n{}",
            seafrost_ocean::sines_wgsl_with_binding(SINES_BINDING.0, SINES_BINDING.1)
        );
        let all = MODULES.iter().copied().chain(std::iter::once((
            "seafrost-ocean/src/sines.wgsl",
            sines.as_str(),
        )));
        for (file, source) in all {
            let added = composer.add_composable_module(ComposableModuleDescriptor {
                source,
                file_path: file,
                language: ShaderLanguage::Wgsl,
                ..Default::default()
            });
            if let Err(e) = added {
                return Err(ShaderError {
                    label: file.to_owned(),
                    message: e.emit_to_string(&composer),
                });
            }
        }
        Ok(State {
            composer,
            cache: HashMap::new(),
        })
    }
}

static STATE: LazyLock<Mutex<Result<State, ShaderError>>> =
    LazyLock::new(|| Mutex::new(State::new()));

/// Compose the top-level WGSL shader `source` (named `label` in messages) with the shared
/// modules it imports, and validate it with naga. The result is what pipelines are built from.
pub fn compose_module(label: &str, source: &str) -> Result<naga::Module, ShaderError> {
    let mut guard = STATE.lock().unwrap_or_else(|e| e.into_inner());
    let state = guard.as_mut().map_err(|e| e.clone())?;
    if let Some(m) = state.cache.get(source) {
        return Ok(m.clone());
    }
    let module = state
        .composer
        .make_naga_module(NagaModuleDescriptor {
            source,
            file_path: label,
            shader_type: ShaderType::Wgsl,
            ..Default::default()
        })
        .map_err(|e| ShaderError {
            label: label.to_owned(),
            message: e.emit_to_string(&state.composer),
        })?;
    state.cache.insert(source.to_owned(), module.clone());
    Ok(module)
}

/// The import path a shared module's WGSL declares (`#define_import_path`), if any.
pub fn import_path(source: &str) -> Option<&str> {
    source.lines().find_map(|l| {
        l.trim()
            .strip_prefix("#define_import_path")
            .map(|p| p.trim())
            .filter(|p| !p.is_empty())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shared_module_names_itself() {
        for (file, source) in MODULES {
            let path = import_path(source).unwrap_or_else(|| panic!("{file}: no import path"));
            assert!(path.starts_with("seafrost::"), "{file}: {path}");
        }
    }

    /// The composer reports a missing import as an error, with the name, not a panic.
    #[test]
    fn an_unknown_import_is_an_error() {
        let e = compose_module(
            "bad",
            "#import seafrost::nowhere::thing\n@fragment fn fs() -> @location(0) vec4f { return vec4f(thing); }\n",
        )
        .unwrap_err();
        assert!(e.message.contains("seafrost::nowhere"), "{e}");
        let e = compose_module("bad", "fn f() -> f32 { return undefined_name; }\n").unwrap_err();
        assert!(e.message.contains("undefined_name"), "{e}");
    }

    /// An item from a shared module works under its own name, and the composed module keeps
    /// the top-level shader's entry points and overridable constants as they are written.
    #[test]
    fn imports_resolve_and_top_level_names_stay() {
        let m = compose_module(
            "test",
            "#import seafrost::common::{FullscreenOut, fullscreen_vertex, luma}\n\
             override K: f32 = 1.0;\n\
             @vertex fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut { return fullscreen_vertex(i); }\n\
             @fragment fn fs_main(in: FullscreenOut) -> @location(0) vec4f { return vec4f(luma(vec3f(in.uv, K))); }\n",
        )
        .unwrap();
        let eps: Vec<&str> = m.entry_points.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(eps, ["vs_fullscreen", "fs_main"]);
        let ov: Vec<Option<&str>> = m.overrides.iter().map(|(_, o)| o.name.as_deref()).collect();
        assert_eq!(ov, [Some("K")]);
        assert!(
            m.functions
                .iter()
                .any(|(_, f)| f.name.as_deref().map(undecorated) == Some("luma"))
        );
    }
}
