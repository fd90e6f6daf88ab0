//! `[render.water]` of a scene file: [`WaterDesc`], every key optional, written over the
//! renderer's [`WaterSettings`] (absent keys keep their values), then range-checked by
//! [`WaterSettings::validate`]. Nested: `[render.water.ocean]` ([`OceanDesc`], the simulation,
//! [`OceanParams`]), `[render.water.grid]` ([`GridDesc`], [`super::grid::GridShape`]) and
//! `detail_layers` (exactly 4 tables `{ scale, velocity, weight }`, [`DetailLayerDesc`]).

use super::{DetailLayer, WaterSettings};
use crate::schema::{Key, KeySeed, Overrides};
use seafrost_ocean::{Cutoff, OceanParams, Spectrum, Spreading};
use serde::{Deserialize, Serialize};

/// `[render.water.grid]`, see [`super::grid::GridShape`].
pub type GridDesc = Overrides<super::grid::GridShape>;

/// One of the 4 `detail_layers`: absent keys keep that layer's values.
pub type DetailLayerDesc = Overrides<DetailLayer>;

/// `spectrum = "phillips" | "jonswap" | "tma"` of `[render.water.ocean]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpectrumKind {
    Phillips,
    Jonswap,
    Tma,
}

impl SpectrumKind {
    pub fn of(s: &Spectrum) -> SpectrumKind {
        match s {
            Spectrum::Phillips { .. } => SpectrumKind::Phillips,
            Spectrum::Jonswap { .. } => SpectrumKind::Jonswap,
            Spectrum::Tma { .. } => SpectrumKind::Tma,
        }
    }
    /// The spectrum of this kind with its default parameters.
    pub fn default_spectrum(self) -> Spectrum {
        match self {
            SpectrumKind::Phillips => Spectrum::phillips(),
            SpectrumKind::Jonswap => Spectrum::jonswap(),
            SpectrumKind::Tma => Spectrum::tma(),
        }
    }
}

/// `spreading = "positive_cos_squared" | "mitsuyasu" | "hasselmann" | "donelan_banner"` (JONSWAP
/// and TMA).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpreadingKind {
    PositiveCosSquared,
    Mitsuyasu,
    Hasselmann,
    DonelanBanner,
}

impl SpreadingKind {
    pub fn of(s: &Spreading) -> SpreadingKind {
        match s {
            Spreading::PositiveCosSquared => SpreadingKind::PositiveCosSquared,
            Spreading::Mitsuyasu { .. } => SpreadingKind::Mitsuyasu,
            Spreading::Hasselmann { .. } => SpreadingKind::Hasselmann,
            Spreading::DonelanBanner => SpreadingKind::DonelanBanner,
        }
    }
    /// This spreading with no swell.
    pub fn default_spreading(self) -> Spreading {
        match self {
            SpreadingKind::PositiveCosSquared => Spreading::PositiveCosSquared,
            SpreadingKind::Mitsuyasu => Spreading::Mitsuyasu { swell: 0.0 },
            SpreadingKind::Hasselmann => Spreading::Hasselmann { swell: 0.0 },
            SpreadingKind::DonelanBanner => Spreading::DonelanBanner,
        }
    }
}

/// `cutoff = "auto" | "off" | LENGTH` (metres) of `[render.water.ocean]`, see [`Cutoff`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CutoffDesc(pub Cutoff);

impl Serialize for CutoffDesc {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.0 {
            Cutoff::Auto => s.serialize_str("auto"),
            Cutoff::Off => s.serialize_str("off"),
            Cutoff::Length(l) => s.serialize_f64(l),
        }
    }
}

impl<'de> Deserialize<'de> for CutoffDesc {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<CutoffDesc, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = CutoffDesc;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("\"auto\", \"off\" or a length in metres")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<CutoffDesc, E> {
                match v {
                    "auto" => Ok(CutoffDesc(Cutoff::Auto)),
                    "off" => Ok(CutoffDesc(Cutoff::Off)),
                    _ => Err(E::invalid_value(serde::de::Unexpected::Str(v), &self)),
                }
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<CutoffDesc, E> {
                Ok(CutoffDesc(Cutoff::Length(v)))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<CutoffDesc, E> {
                Ok(CutoffDesc(Cutoff::Length(v as f64)))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<CutoffDesc, E> {
                Ok(CutoffDesc(Cutoff::Length(v as f64)))
            }
        }
        d.deserialize_any(V)
    }
}

/// `[render.water.ocean]`: the simulation ([`OceanParams`]); checked by
/// [`OceanParams::validate`]. `spectrum` picks the spectrum (a different kind than the current
/// one starts from that kind's defaults); `amplitude` and `against_wind` belong to
/// `"phillips"`, `fetch`, `gamma`, `spreading` (and `swell`, for `"mitsuyasu"` and
/// `"hasselmann"`) to `"jonswap"` and `"tma"`: a key of another spectrum is an error.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OceanDesc {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub size: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub patch: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_speed: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_dir: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<SpectrumKind>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub against_wind: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fetch: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spreading: Option<SpreadingKind>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub swell: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub choppiness: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cutoff: Option<CutoffDesc>,
    /// Water depth (m) for the dispersion relation (and TMA); absent: the current value
    /// (default deep water); `inf` is deep water.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depth: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gravity: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Loop period (s); absent: the current value (default no loop).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub loop_period: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub threads: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity: Option<bool>,
}

impl OceanDesc {
    /// Write the given keys over `p`. Fails (naming the key, `water.ocean.KEY: ...`) on a key
    /// that the chosen spectrum or spreading does not have.
    pub fn apply(&self, p: &mut OceanParams) -> Result<(), String> {
        if let Some(v) = self.size {
            p.size = v as usize;
        }
        if let Some(v) = self.patch {
            p.patch = v;
        }
        if let Some(v) = self.wind_speed {
            p.wind_speed = v;
        }
        if let Some(v) = self.wind_dir {
            p.wind_dir = v;
        }
        if let Some(v) = self.choppiness {
            p.choppiness = v;
        }
        if let Some(v) = self.cutoff {
            p.cutoff = v.0;
        }
        if let Some(v) = self.depth {
            p.depth = Some(v);
        }
        if let Some(v) = self.gravity {
            p.gravity = v;
        }
        if let Some(v) = self.seed {
            p.seed = v;
        }
        if let Some(v) = self.loop_period {
            p.loop_period = Some(v);
        }
        if let Some(v) = self.threads {
            p.threads = v as usize;
        }
        if let Some(v) = self.velocity {
            p.velocity = v;
        }
        if let Some(k) = self.spectrum
            && SpectrumKind::of(&p.spectrum) != k
        {
            p.spectrum = k.default_spectrum();
        }
        let current = kind_name(SpectrumKind::of(&p.spectrum));
        let not_for = |key: &str, what: &str| {
            Err(format!(
                "water.ocean.{key}: only for {what}, not spectrum = \"{current}\""
            ))
        };
        match &mut p.spectrum {
            Spectrum::Phillips {
                amplitude,
                against_wind,
            } => {
                for (key, given) in [
                    ("fetch", self.fetch.is_some()),
                    ("gamma", self.gamma.is_some()),
                    ("spreading", self.spreading.is_some()),
                    ("swell", self.swell.is_some()),
                ] {
                    if given {
                        return not_for(key, "spectrum = \"jonswap\" or \"tma\"");
                    }
                }
                if let Some(v) = self.amplitude {
                    *amplitude = v;
                }
                if let Some(v) = self.against_wind {
                    *against_wind = v;
                }
            }
            Spectrum::Jonswap {
                fetch,
                gamma,
                spreading,
            }
            | Spectrum::Tma {
                fetch,
                gamma,
                spreading,
            } => {
                for (key, given) in [
                    ("amplitude", self.amplitude.is_some()),
                    ("against_wind", self.against_wind.is_some()),
                ] {
                    if given {
                        return not_for(key, "spectrum = \"phillips\"");
                    }
                }
                if let Some(v) = self.fetch {
                    *fetch = v;
                }
                if let Some(v) = self.gamma {
                    *gamma = v;
                }
                if let Some(k) = self.spreading
                    && SpreadingKind::of(spreading) != k
                {
                    *spreading = k.default_spreading();
                }
                match spreading {
                    Spreading::Mitsuyasu { swell } | Spreading::Hasselmann { swell } => {
                        if let Some(v) = self.swell {
                            *swell = v;
                        }
                    }
                    Spreading::PositiveCosSquared | Spreading::DonelanBanner => {
                        if self.swell.is_some() {
                            return Err("water.ocean.swell: only for spreading = \"mitsuyasu\" or \"hasselmann\"".into());
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// Every key, from `p` (`depth` and `loop_period` only when set).
    pub fn from_params(p: &OceanParams) -> OceanDesc {
        let mut d = OceanDesc {
            size: Some(p.size as u32),
            patch: Some(p.patch),
            wind_speed: Some(p.wind_speed),
            wind_dir: Some(p.wind_dir),
            spectrum: Some(SpectrumKind::of(&p.spectrum)),
            choppiness: Some(p.choppiness),
            cutoff: Some(CutoffDesc(p.cutoff)),
            depth: p.depth,
            gravity: Some(p.gravity),
            seed: Some(p.seed),
            loop_period: p.loop_period,
            threads: Some(p.threads as u32),
            velocity: Some(p.velocity),
            ..Default::default()
        };
        match p.spectrum {
            Spectrum::Phillips {
                amplitude,
                against_wind,
            } => {
                d.amplitude = Some(amplitude);
                d.against_wind = Some(against_wind);
            }
            Spectrum::Jonswap {
                fetch,
                gamma,
                spreading,
            }
            | Spectrum::Tma {
                fetch,
                gamma,
                spreading,
            } => {
                d.fetch = Some(fetch);
                d.gamma = Some(gamma);
                d.spreading = Some(SpreadingKind::of(&spreading));
                if let Spreading::Mitsuyasu { swell } | Spreading::Hasselmann { swell } = spreading
                {
                    d.swell = Some(swell);
                }
            }
        }
        d
    }
}

fn kind_name(k: SpectrumKind) -> &'static str {
    match k {
        SpectrumKind::Phillips => "phillips",
        SpectrumKind::Jonswap => "jonswap",
        SpectrumKind::Tma => "tma",
    }
}

/// `[render.water]` of a scene file, see [`WaterSettings`]: every key optional. The plain
/// keys are [`WaterSettings`]' schema; `ocean`, `grid` and `detail_layers` are tables of their
/// own.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WaterDesc {
    /// The plain keys (`reflection_scale = 0.25`, ...).
    pub settings: Overrides<WaterSettings>,
    /// `[render.water.ocean]`: the simulation.
    pub ocean: Option<OceanDesc>,
    /// `[render.water.grid]`: the camera-aligned grid.
    pub grid: Option<GridDesc>,
    /// Exactly 4 detail normal layers.
    pub detail_layers: Option<[DetailLayerDesc; 4]>,
}

impl WaterDesc {
    /// Write the given keys over `s`. Fails only on an ocean key that does not fit the
    /// chosen spectrum (see [`OceanDesc::apply`]); ranges are [`WaterSettings::validate`]'s
    /// job.
    pub fn apply(&self, s: &mut WaterSettings) -> Result<(), String> {
        self.settings.apply(s);
        if let Some(g) = &self.grid {
            g.apply(&mut s.grid);
        }
        if let Some(layers) = &self.detail_layers {
            for (d, l) in layers.iter().zip(s.detail_layers.iter_mut()) {
                d.apply(l);
            }
        }
        if let Some(o) = &self.ocean {
            o.apply(&mut s.ocean)?;
        }
        Ok(())
    }

    /// Every key, from `s` (for writing a scene file out).
    pub fn from_settings(s: &WaterSettings) -> WaterDesc {
        WaterDesc {
            settings: Overrides::from_settings(s),
            ocean: Some(OceanDesc::from_params(&s.ocean)),
            grid: Some(GridDesc::from_settings(&s.grid)),
            detail_layers: Some(
                s.detail_layers
                    .each_ref()
                    .map(DetailLayerDesc::from_settings),
            ),
        }
    }
}

impl Serialize for WaterDesc {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(None)?;
        self.settings.serialize_entries(&mut m)?;
        if let Some(o) = &self.ocean {
            m.serialize_entry("ocean", o)?;
        }
        if let Some(g) = &self.grid {
            m.serialize_entry("grid", g)?;
        }
        if let Some(l) = &self.detail_layers {
            m.serialize_entry("detail_layers", l)?;
        }
        m.end()
    }
}

/// Exactly 4 detail layers: serde's `[T; 4]` would ignore a fifth. Checked while the value
/// is read, so that the error points at the array.
struct FourLayers([DetailLayerDesc; 4]);

impl<'de> Deserialize<'de> for FourLayers {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<FourLayers, D::Error> {
        crate::schema::fixed::array(d).map(FourLayers)
    }
}

impl<'de> Deserialize<'de> for WaterDesc {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<WaterDesc, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = WaterDesc;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table of `water` settings")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<WaterDesc, A::Error> {
                let mut w = WaterDesc::default();
                while let Some(k) = map.next_key_seed(KeySeed::<WaterSettings>::new())? {
                    match k {
                        Key::Nested("ocean") => w.ocean = Some(map.next_value()?),
                        Key::Nested("grid") => w.grid = Some(map.next_value()?),
                        Key::Nested("detail_layers") => {
                            w.detail_layers = Some(map.next_value::<FourLayers>()?.0)
                        }
                        k => w.settings.read_entry(k, &mut map)?,
                    }
                }
                Ok(w)
            }
        }
        d.deserialize_map(V)
    }
}

#[cfg(test)]
mod tests {
    use super::super::WaveModel;
    use super::*;

    /// Every field is in `[render.water]`: a value that differs from the default in every
    /// field survives `from_settings` → `apply`, for each spectrum. (A new field must be added
    /// to this literal, and then fails here until it is also in the table.)
    #[test]
    fn scene_file_table_carries_every_field() {
        let mut w = WaterSettings {
            enabled: false,
            model: WaveModel::Sines,
            sine_count: 17,
            time_scale: 0.5,
            ocean: OceanParams {
                size: 32,
                patch: 50.0,
                wind_speed: 4.0,
                wind_dir: [0.0, 1.0],
                spectrum: Spectrum::phillips(),
                choppiness: 0.5,
                cutoff: Cutoff::Length(0.05),
                depth: Some(30.0),
                gravity: 9.0,
                seed: 11,
                loop_period: Some(12.0),
                threads: 2,
                velocity: true,
            },
            grid: crate::water::grid::GridShape {
                columns: 64,
                rings: 99,
                inner_spacing: 0.5,
                far_radius: 5000.0,
                alpha: 0.5,
            },
            displacement_fade: [2.0, 10.0],
            absorption: [0.3, 0.2, 0.1],
            scatter_color: [0.01, 0.02, 0.03],
            crest_scatter: 2.0,
            soft_depth: 1.0,
            refraction: false,
            refraction_strength: 0.1,
            dispersion: false,
            dispersion_amount: 0.5,
            reflection_distortion: 0.1,
            reflection: false,
            reflection_scale: 0.25,
            reflection_blur: 3.0,
            reflection_max_age: 1.0,
            reflection_move: 2.0,
            reflection_turn: 5.0,
            reflection_min_size: 0.1,
            reflection_clip_offset: 0.5,
            foam_waves: false,
            foam_shore: false,
            foam_height: 1.5,
            foam_jacobian: 0.5,
            foam_shore_width: 2.0,
            foam_strength: 2.0,
            detail: false,
            detail_strength: 2.0,
            detail_layers: [
                DetailLayer {
                    scale: 0.5,
                    velocity: [0.1, 0.2],
                    weight: 0.5,
                },
                DetailLayer {
                    scale: 0.6,
                    velocity: [0.3, 0.4],
                    weight: 0.6,
                },
                DetailLayer {
                    scale: 0.7,
                    velocity: [0.5, -0.5],
                    weight: 0.7,
                },
                DetailLayer {
                    scale: 0.8,
                    velocity: [-0.1, -0.2],
                    weight: 0.8,
                },
            ],
            glitter_roughness: 0.2,
            caustics: false,
            caustics_intensity: 4.0,
            caustics_scale: 1.0,
            caustics_depth_fade: 1.0,
            caustics_dispersion: 0.1,
            wet_height: 1.0,
            wet_darkening: 0.5,
        };
        for spectrum in [
            Spectrum::Phillips {
                amplitude: 0.5,
                against_wind: 0.25,
            },
            Spectrum::Jonswap {
                fetch: 5000.0,
                gamma: 2.0,
                spreading: Spreading::Mitsuyasu { swell: 0.3 },
            },
            Spectrum::Tma {
                fetch: 7000.0,
                gamma: 1.5,
                spreading: Spreading::PositiveCosSquared,
            },
        ] {
            w.ocean.spectrum = spectrum;
            w.validate().unwrap();
            let mut back = WaterSettings::default();
            WaterDesc::from_settings(&w).apply(&mut back).unwrap();
            assert_eq!(back, w);
        }
    }

    #[test]
    fn spectrum_keys_must_fit_the_spectrum() {
        let mut p = OceanParams::default();
        let d = OceanDesc {
            fetch: Some(1000.0),
            ..Default::default()
        };
        assert!(
            d.apply(&mut p)
                .unwrap_err()
                .starts_with("water.ocean.fetch:")
        );
        let d = OceanDesc {
            spectrum: Some(SpectrumKind::Jonswap),
            fetch: Some(1000.0),
            ..Default::default()
        };
        d.apply(&mut p).unwrap();
        assert!(matches!(
            p.spectrum,
            Spectrum::Jonswap {
                fetch: 1000.0,
                gamma: 3.3,
                ..
            }
        ));
        let d = OceanDesc {
            swell: Some(1.0),
            ..Default::default()
        };
        assert!(
            d.apply(&mut p)
                .unwrap_err()
                .starts_with("water.ocean.swell:")
        );
        let d = OceanDesc {
            spreading: Some(SpreadingKind::Hasselmann),
            swell: Some(1.0),
            ..Default::default()
        };
        d.apply(&mut p).unwrap();
        assert!(matches!(
            p.spectrum,
            Spectrum::Jonswap {
                spreading: Spreading::Hasselmann { swell: 1.0 },
                ..
            }
        ));
        let d = OceanDesc {
            amplitude: Some(1.0),
            ..Default::default()
        };
        assert!(
            d.apply(&mut p)
                .unwrap_err()
                .starts_with("water.ocean.amplitude:")
        );
    }
}
