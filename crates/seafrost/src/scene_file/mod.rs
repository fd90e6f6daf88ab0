//! The TOML scene file format, and the embedded default scene ([`island`]).
//!
//! A scene file is a TOML document that deserialises into [`SceneFile`] (every table rejects
//! unknown keys) and is then *built* by [`build_scene`] into a [`Loaded`]: the [`Scene`] (what is
//! drawn: procedural meshes and textures generated, glTF files imported, names resolved to
//! indices, every value range-checked) and the [`RenderSettings`] (how it is rendered: the
//! `[render]` table, and the looks by hour of `[grade]`). The embedded default scene is built
//! through the same path ([`island::island_desc`]), which is how `island.toml` and
//! [`island::island`] stay the same scene. See `scenes/README.md` for the format by example.
//!
//! This module sits above the renderer in the crate's layers (`docs/ARCHITECTURE.md`): a scene
//! file holds both the scene and render settings, so its loader needs both; [`crate::scene`]
//! itself knows nothing of rendering.
//!
//! Errors say where: syntax, unknown keys and wrong types come from the TOML parser with the
//! byte span of the offending text; range errors, unknown names and failed imports carry the
//! dotted path of the value (`objects.3.scale`), which is looked up in the document's span
//! tree ([`toml::de::DeTable`]). Both become [`SceneError::Parse`] with a 1-based line and
//! column.
//!
//! Growth: each subsystem owns one top-level table (`[sun]`, `[camera]`, `[sea]`, `[render]`,
//! ...). Renderer settings are `[render.NAME]` tables of [`RenderDesc`], which comes with
//! `RenderSettings` from one list (`render/settings.rs`): a new effect's table needs nothing
//! here. `version = 1` may be given; any other version is
//! rejected, so an incompatible change can bump it.

mod build;
mod buoyant;
mod check;
mod desc;
pub mod island;
mod locate;
mod render;
mod write;

pub use build::{build_mesh, build_scene};
pub use desc::*;
pub use locate::{line_col, span_of};
pub use render::*;
pub use write::to_toml;

use crate::limits::{AssetDir, FileError, FileKind, PathPolicy, read_text};
use crate::render::RenderSettings;
use crate::scene::{Scene, SceneError};
use locate::located;
use std::path::Path;

/// A built scene file: what is drawn, and how the file asks for it to be rendered.
#[derive(Clone, Debug, Default)]
pub struct Loaded {
    pub scene: Scene,
    /// The `[render]` table over the defaults, with `[grade]`'s looks in
    /// [`RenderSettings::grade`]; the defaults when the file has neither.
    pub settings: RenderSettings,
}

/// The scene file format version this code reads.
pub const FORMAT_VERSION: u32 = 1;

/// The project's looks (`looks/*.toml`) compiled into the binary, by file name.
pub fn embedded_look(file_name: &str) -> Option<&'static str> {
    match file_name {
        "day-cycle.toml" => Some(include_str!("../../../../looks/day-cycle.toml")),
        "day.toml" => Some(include_str!("../../../../looks/day.toml")),
        "night.toml" => Some(include_str!("../../../../looks/night.toml")),
        "sunset.toml" => Some(include_str!("../../../../looks/sunset.toml")),
        "crysis.toml" => Some(include_str!("../../../../looks/crysis.toml")),
        _ => None,
    }
}

/// A build error: the dotted path of the offending value (`objects.3.scale`) and a message.
#[derive(Clone, Debug, PartialEq)]
pub struct DescError {
    pub path: String,
    pub message: String,
}

pub(super) fn derr(path: impl Into<String>, message: impl Into<String>) -> DescError {
    DescError {
        path: path.into(),
        message: message.into(),
    }
}

/// Where glTF files and images come from while building.
#[derive(Clone, Copy)]
pub enum Assets<'a> {
    /// Files relative to this folder (the scene file's), under its policy on paths.
    Dir(&'a AssetDir),
    /// Only the project's embedded assets, looked up by file name (for the built-in scene).
    Embedded,
}

/// The project's own assets compiled into the binary, by file name.
pub fn embedded_asset(file_name: &str) -> Option<&'static [u8]> {
    match file_name {
        "flag.glb" => Some(include_bytes!("../../../../assets/flag.glb")),
        _ => None,
    }
}

/// Read and build a scene file. Paths inside it are relative to its folder and must stay in
/// it ([`PathPolicy::Confined`]); see [`load_scene_with`] for other policies.
pub fn load_scene(path: &Path) -> Result<Loaded, SceneError> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    load_scene_with(path, &AssetDir::new(dir, PathPolicy::Confined))
}

/// Read and build a scene file whose paths are resolved by `assets` (its `dir` should be the
/// scene file's folder; its `root` and policy say where they may lead).
///
/// The file is read by [`crate::limits::read_text`]: a regular file within the size limit
/// of scene files, UTF-8 (an error gives the line and column of the first bad byte).
pub fn load_scene_with(path: &Path, assets: &AssetDir) -> Result<Loaded, SceneError> {
    let (text, name) = read_scene_text(path)?;
    parse_scene_with(&text, &name, assets)
}

/// Read a scene file and build only its `[grade]` looks, with the errors [`load_scene_with`]
/// would give for them: for a viewer that reloads a changed look or LUT without rebuilding the
/// scene.
pub fn load_grade_with(
    path: &Path,
    assets: &AssetDir,
) -> Result<Option<crate::post::grade::LookSchedule>, SceneError> {
    let (text, name) = read_scene_text(path)?;
    let file = parse_scene_file(&text, &name)?;
    check::grade(&file.grade, &Assets::Dir(assets)).map_err(|e| located(&text, &name, &e))
}

/// A scene file's text and its name for messages.
fn read_scene_text(path: &Path) -> Result<(String, String), SceneError> {
    let name = path.display().to_string();
    let text = read_text(path, FileKind::Scene).map_err(|e| match e {
        FileError::NotUtf8 { line, column } => SceneError::Parse {
            path: name.clone(),
            line,
            column,
            message: "not UTF-8 text".into(),
        },
        e => SceneError::Io {
            path: name.clone(),
            error: e.into(),
        },
    })?;
    Ok((text, name))
}

/// Parse and build scene-file text. `path_for_messages` names the file in errors; relative
/// paths resolve against `base_dir` and must stay inside it.
pub fn parse_scene(
    text: &str,
    path_for_messages: &str,
    base_dir: &Path,
) -> Result<Loaded, SceneError> {
    parse_scene_with(
        text,
        path_for_messages,
        &AssetDir::new(base_dir, PathPolicy::Confined),
    )
}

/// [`parse_scene`] with paths resolved by `assets`.
pub fn parse_scene_with(
    text: &str,
    path_for_messages: &str,
    assets: &AssetDir,
) -> Result<Loaded, SceneError> {
    let file = parse_scene_file(text, path_for_messages)?;
    build_scene(&file, Assets::Dir(assets)).map_err(|e| located(text, path_for_messages, &e))
}

/// Parse scene-file text into its description without building it.
pub fn parse_scene_file(text: &str, path_for_messages: &str) -> Result<SceneFile, SceneError> {
    toml::from_str::<SceneFile>(text).map_err(|e| {
        let (line, column) = e.span().map(|s| line_col(text, s.start)).unwrap_or((1, 1));
        SceneError::Parse {
            path: path_for_messages.into(),
            line,
            column,
            message: e.message().trim().to_string(),
        }
    })
}
