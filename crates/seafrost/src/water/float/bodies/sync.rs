//! What the bodies' state was made from, and what a change of it keeps: the scene's dynamic
//! objects, the shore's swell, the wave field's settings and the water
//! ([`super::Bodies::prepare_with_wake`] calls these first).

use super::{Bodies, ShoreKey, Track, Twin, TwinKey, animated};
use crate::scene::{Buoyant, Follow, Scene};
use crate::water::float::wake::WakeConfig;
use crate::water::interaction::InteractionSettings;
use glam::Mat4;

impl Bodies {
    /// Rebuild the tracks if the scene's dynamic objects changed; keep them, and the fields,
    /// where free bodies released after every step taken were only added.
    pub(super) fn sync_scene(&mut self, scene: &Scene) {
        let sig: Vec<(usize, Buoyant, Mat4)> = scene
            .objects
            .iter()
            .enumerate()
            .filter_map(|(i, o)| {
                let b = o.floating.as_ref()?.dynamic?;
                Some((i, b, animated(scene, i, 0.0)))
            })
            .collect();
        if sig == self.signature {
            return;
        }
        let track = |&(object, b, m): &(usize, Buoyant, Mat4)| Track {
            object,
            b,
            scale: m.to_scale_rotation_translation().0,
            runs: Vec::new(),
        };
        // Free bodies added to the same scene (the viewer's dropped crate), none released
        // before the step the runs have reached: nothing simulated so far felt them (a free
        // body pushes nothing before its release), so the runs and fields go on, as a cold
        // start would have simulated them, and only the new bodies start.
        let reached = self
            .tracks
            .iter()
            .flat_map(|t| &t.runs)
            .map(|r| r.step)
            .max();
        let n = self.signature.len();
        let added = sig.len() > n && sig[..n] == self.signature[..];
        let new: Vec<Track> = sig[n.min(sig.len())..].iter().map(track).collect();
        if added
            && new.iter().all(|t| {
                t.b.follow == Follow::Free && reached.is_none_or(|j| t.release_step() >= j)
            })
        {
            self.tracks.extend(new);
        } else {
            self.tracks = sig.iter().map(track).collect();
            // (a free body's pushes are in the fields)
            self.fields.clear();
        }
        self.signature = sig;
    }

    /// Near the beach, let the twin's waves be the drawn ones: faded toward the waterline, with
    /// the shore's swell (`shore`: the renderer's `ShoreField` waves and hand-over depth; None:
    /// the deep-water waves everywhere). A change restarts every body.
    pub fn set_shore(&mut self, shore: Option<ShoreKey>) {
        let (same, identical) = match (&self.shore, &shore) {
            (None, None) => (true, true),
            (Some(a), Some(b)) if a.1 == b.1 => {
                let same = std::sync::Arc::ptr_eq(&a.0, &b.0);
                // (a rebuilt renderer's shore, made from the same terrain and settings)
                (same, same || a.0.identical(&b.0))
            }
            _ => (false, false),
        };
        if same {
            return;
        }
        self.shore = shore;
        if !identical {
            for tr in &mut self.tracks {
                tr.runs.clear();
            }
        }
    }

    /// Rebuild the field's configuration (and restart every body) if its settings changed.
    pub(super) fn sync_wake(&mut self, s: Option<&InteractionSettings>) {
        if self.wake.as_ref().map(|c| &c.settings) == s {
            return;
        }
        self.wake = s.map(WakeConfig::new);
        self.fields.clear();
        for tr in &mut self.tracks {
            tr.runs.clear();
        }
    }

    pub(super) fn sync_water(&mut self, key: TwinKey) {
        if self.twin.as_ref().map(|(k, _)| k) == Some(&key) {
            return;
        }
        let twin = match Twin::new(&key) {
            Ok(t) => t,
            Err(e) => {
                self.error = Some(e);
                Twin::Flat
            }
        };
        self.twin = Some((key, twin));
        for tr in &mut self.tracks {
            tr.runs.clear();
        }
    }
}
