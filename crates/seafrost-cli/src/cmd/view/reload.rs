//! Hot reload: the viewer watches the scene file and every file it reads (the look schedule, its
//! look files, their `.cube` LUTs, glTF files and images) and reloads when one changes.
//!
//! The files come from a light read of the TOML ([`dependencies`]), not from the loader, so a
//! file that fails to parse still has its dependencies watched. Each file's folder is watched
//! (not the file): editors save by writing a new file and renaming it over the old one, which a
//! watch on the file itself would lose. Events are debounced ([`QUIET`]): an editor's save is
//! several events, and the reload waits until they have stopped.
//!
//! What a change reloads is decided by the viewer (`Viewer::apply_reload`): a change of the
//! scene file itself rebuilds the scene and the renderer; a change of looks or LUTs only
//! replaces the grade. The camera and the clock are kept either way, and a file that fails to
//! load leaves the last good state, with its file:line:column error in the panel.

use notify::{RecommendedWatcher, RecursiveMode, Watcher};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

/// How long the files must stay quiet before a reload.
pub const QUIET: Duration = Duration::from_millis(150);

/// What changed, once the files were quiet for [`QUIET`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Change {
    /// The scene file itself (everything is rebuilt).
    Scene,
    /// Only files the scene reads (looks, LUTs, glTF, images).
    Dependencies(Vec<PathBuf>),
}

/// Watches a scene file and the files it names.
pub struct Reloader {
    scene: PathBuf,
    files: BTreeSet<PathBuf>,
    dirs: BTreeSet<PathBuf>,
    watcher: RecommendedWatcher,
    rx: Receiver<notify::Result<notify::Event>>,
    /// Files changed since the last reload, and when the last event came.
    changed: BTreeSet<PathBuf>,
    last_event: Option<Instant>,
}

fn absolute(p: &Path) -> PathBuf {
    std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())
}

impl Reloader {
    /// Watch `scene` (a scene file on disk) and its dependencies.
    pub fn new(scene: &Path) -> Result<Reloader, String> {
        let (tx, rx) = channel();
        let watcher = notify::recommended_watcher(move |ev| {
            let _ = tx.send(ev);
        })
        .map_err(|e| format!("cannot watch files for changes: {e}"))?;
        let mut r = Reloader {
            scene: absolute(scene),
            files: BTreeSet::new(),
            dirs: BTreeSet::new(),
            watcher,
            rx,
            changed: BTreeSet::new(),
            last_event: None,
        };
        r.refresh();
        Ok(r)
    }

    /// The files watched now.
    #[cfg(test)]
    pub fn files(&self) -> &BTreeSet<PathBuf> {
        &self.files
    }

    /// Re-read the list of files (after a reload: the scene may name new ones) and watch their
    /// folders.
    pub fn refresh(&mut self) {
        let mut files: BTreeSet<PathBuf> = dependencies(&self.scene).into_iter().collect();
        files.insert(self.scene.clone());
        let dirs: BTreeSet<PathBuf> = files
            .iter()
            .filter_map(|f| f.parent().map(Path::to_path_buf))
            .filter(|d| d.is_dir())
            .collect();
        for d in dirs.difference(&self.dirs) {
            if let Err(e) = self.watcher.watch(d, RecursiveMode::NonRecursive) {
                log::warn!("cannot watch {}: {e}", d.display());
            }
        }
        for d in self.dirs.difference(&dirs) {
            let _ = self.watcher.unwatch(d);
        }
        self.files = files;
        self.dirs = dirs;
    }

    /// Collect the events so far; once they have been quiet for [`QUIET`], say what changed.
    pub fn poll(&mut self) -> Option<Change> {
        while let Ok(ev) = self.rx.try_recv() {
            let Ok(ev) = ev else { continue };
            if matches!(ev.kind, notify::EventKind::Access(_)) {
                continue;
            }
            for p in ev.paths {
                let p = absolute(&p);
                if self.files.contains(&p) {
                    self.changed.insert(p);
                    self.last_event = Some(Instant::now());
                }
            }
        }
        let quiet = self.last_event.is_some_and(|t| t.elapsed() >= QUIET);
        if !quiet || self.changed.is_empty() {
            return None;
        }
        self.last_event = None;
        let changed = std::mem::take(&mut self.changed);
        Some(if changed.contains(&self.scene) {
            Change::Scene
        } else {
            Change::Dependencies(changed.into_iter().collect())
        })
    }
}

/// The files a scene file names, found by reading its TOML loosely (a file that does not parse
/// names nothing; the loader reports its error): `[grade] looks` (a schedule, and each
/// keyframe's `file` and inline `[lut] file`) or `look` (a look, and its `[lut] file`),
/// `[[gltf]] path` and `[[textures]] path`, each relative to the file that names it.
pub fn dependencies(scene: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let Some(doc) = read_toml(scene) else {
        return out;
    };
    let dir = scene.parent().unwrap_or(Path::new("."));
    let str_at = |v: &toml::Value, key: &str| v.get(key).and_then(|p| p.as_str()).map(String::from);
    for table in ["gltf", "textures"] {
        for e in doc
            .get(table)
            .and_then(|v| v.as_array())
            .into_iter()
            .flatten()
        {
            if let Some(p) = str_at(e, "path") {
                out.push(absolute(&dir.join(p)));
            }
        }
    }
    let grade = doc.get("grade");
    if let Some(look) = grade.and_then(|g| str_at(g, "look")) {
        look_and_lut(&absolute(&dir.join(look)), &mut out);
    }
    if let Some(looks) = grade.and_then(|g| str_at(g, "looks")) {
        let schedule = absolute(&dir.join(looks));
        out.push(schedule.clone());
        if let Some(s) = read_toml(&schedule) {
            let sdir = schedule.parent().unwrap_or(Path::new("."));
            for k in s
                .get("keyframe")
                .and_then(|v| v.as_array())
                .into_iter()
                .flatten()
            {
                if let Some(f) = str_at(k, "file") {
                    look_and_lut(&absolute(&sdir.join(f)), &mut out);
                }
                if let Some(lut) = k
                    .get("look")
                    .and_then(|l| l.get("lut"))
                    .and_then(|l| str_at(l, "file"))
                {
                    out.push(absolute(&sdir.join(lut)));
                }
            }
        }
    }
    out.sort();
    out.dedup();
    out
}

/// A look file and the `.cube` its `[lut]` names.
fn look_and_lut(look: &Path, out: &mut Vec<PathBuf>) {
    out.push(look.to_path_buf());
    let lut = read_toml(look).and_then(|l| l.get("lut")?.get("file")?.as_str().map(String::from));
    if let Some(lut) = lut {
        let dir = look.parent().unwrap_or(Path::new("."));
        out.push(absolute(&dir.join(lut)));
    }
}

fn read_toml(path: &Path) -> Option<toml::Value> {
    // The loaders apply the size limits; a file too big to be a scene is not read here either.
    let meta = std::fs::metadata(path).ok()?;
    if !meta.is_file() || meta.len() > 16 << 20 {
        return None;
    }
    toml::from_str(&std::fs::read_to_string(path).ok()?).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("seafrost-reload-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(d.join("looks")).unwrap();
        d
    }

    #[test]
    fn finds_the_schedule_its_looks_and_their_luts() {
        let d = dir("deps");
        std::fs::write(
            d.join("scene.toml"),
            "[grade]\nlooks = \"looks/cycle.toml\"\n\n[[gltf]]\npath = \"boat.glb\"\n",
        )
        .unwrap();
        std::fs::write(
            d.join("looks/cycle.toml"),
            "[[keyframe]]\nhour = 1.0\nfile = \"night.toml\"\n\n[[keyframe]]\nhour = 12.0\n[keyframe.look.lut]\nfile = \"inline.cube\"\n",
        )
        .unwrap();
        std::fs::write(d.join("looks/night.toml"), "[lut]\nfile = \"night.cube\"\n").unwrap();
        let deps = dependencies(&d.join("scene.toml"));
        let names: Vec<String> = deps
            .iter()
            .map(|p| p.strip_prefix(absolute(&d)).unwrap().display().to_string())
            .collect();
        assert_eq!(
            names,
            [
                "boat.glb",
                "looks/cycle.toml",
                "looks/inline.cube",
                "looks/night.cube",
                "looks/night.toml"
            ]
        );
    }

    #[test]
    fn a_broken_file_names_nothing() {
        let d = dir("broken");
        std::fs::write(d.join("scene.toml"), "[grade\nlook = ").unwrap();
        assert!(dependencies(&d.join("scene.toml")).is_empty());
        assert!(dependencies(&d.join("missing.toml")).is_empty());
    }

    /// A real watch: rewriting a look (as an editor does, by rename) reports it once the files
    /// are quiet; rewriting the scene reports the scene.
    #[test]
    fn reports_changes_after_they_settle() {
        let d = dir("watch");
        let scene = d.join("scene.toml");
        std::fs::write(&scene, "[grade]\nlook = \"looks/a.toml\"\n").unwrap();
        std::fs::write(d.join("looks/a.toml"), "[adjust]\nsaturation = 1.2\n").unwrap();
        let mut r = Reloader::new(&scene).unwrap();
        assert_eq!(r.files().len(), 2);
        assert_eq!(r.poll(), None);
        let tmp = d.join("looks/.a.toml.swp");
        std::fs::write(&tmp, "[adjust]\nsaturation = 0.5\n").unwrap();
        std::fs::rename(&tmp, d.join("looks/a.toml")).unwrap();
        let got = wait_for(&mut r);
        assert_eq!(
            got,
            Some(Change::Dependencies(vec![absolute(
                &d.join("looks/a.toml")
            )]))
        );
        std::fs::write(&scene, "[grade]\nlook = \"looks/a.toml\"\n# edited\n").unwrap();
        assert_eq!(wait_for(&mut r), Some(Change::Scene));
    }

    fn wait_for(r: &mut Reloader) -> Option<Change> {
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(10) {
            if let Some(c) = r.poll() {
                return Some(c);
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        None
    }
}
