//! Widgets for settings declared with `seafrost::settings_struct!`: each takes its range, scale
//! (linear or logarithmic), step and label from the setting's schema
//! (`seafrost::schema`), so a slider cannot leave the range `validate` checks.
//!
//! The panel names settings by their scene-file key; a key that is not in the schema is a
//! programming error (a panic that the panel's tests, which run every section, catch).

use egui::{Slider, SliderClamping, Ui};
use seafrost::schema::{Field, Kind, Mut, Panel, Ref, Row, Settings};

/// The setting `key` of `S`.
pub fn field<S: Settings>(key: &str) -> &'static Field<S> {
    S::field(key).unwrap_or_else(|| panic!("`{}` has no setting `{key}`", S::PATH))
}

fn float_slider<'a, S>(v: &'a mut f32, f: &Field<S>, lo: f32, hi: f32, text: String) -> Slider<'a> {
    let mut s = Slider::new(v, lo..=hi)
        .clamping(SliderClamping::Always)
        .text(text);
    if let Some(smallest) = f.log {
        s = s.logarithmic(true).smallest_positive(smallest as f64);
    }
    if f.step > 0.0 {
        s = s.step_by(f.step as f64);
    }
    s
}

/// The widget of setting `key`: a checkbox, a slider over its range, or one slider per element
/// (`LABEL R`, `LABEL G`, `LABEL B` for three, `LABEL 0`, `LABEL 1`, ... otherwise).
pub fn ctl<S: Settings>(ui: &mut Ui, s: &mut S, key: &str) {
    let f = field::<S>(key);
    ctl_in(ui, s, key, f.min, f.max);
}

/// [`ctl`] with the slider's range narrowed to `[lo, hi]` within the declared one (for
/// cross-field rules such as `min_ev <= max_ev`).
pub fn ctl_in<S: Settings>(ui: &mut Ui, s: &mut S, key: &str, lo: f32, hi: f32) {
    let f = field::<S>(key);
    let (lo, hi) = (lo.max(f.min), hi.min(f.max));
    match (f.get_mut)(s) {
        Mut::Bool(v) => {
            hover(ui.checkbox(v, f.label), f);
        }
        Mut::Int(v) => {
            let r = f.int_range();
            let r = ui.add(
                Slider::new(v, *r.start()..=*r.end())
                    .clamping(SliderClamping::Always)
                    .text(f.label),
            );
            hover(r, f);
        }
        Mut::Float(v) => {
            hover(ui.add(float_slider(v, f, lo, hi, f.label.to_string())), f);
        }
        Mut::Floats(vs) => {
            let n = vs.len();
            for (i, v) in vs.iter_mut().enumerate() {
                let text = format!("{} {}", f.label, element_name(n, i));
                ui.add(float_slider(v, f, lo, hi, text));
            }
        }
        Mut::Choice(c) => {
            if let seafrost::schema::Kind::Choice(names) = f.kind {
                ui.horizontal(|ui| {
                    for (i, n) in names.iter().enumerate() {
                        if ui.radio(c.index() == i, *n).clicked() {
                            c.set_index(i);
                        }
                    }
                    ui.label(f.label);
                });
            }
        }
    }
}

/// Element `i` of the array setting `key`, over `[lo, hi]` within its declared range, labelled
/// `text(label)`.
pub fn elem_in<S: Settings>(
    ui: &mut Ui,
    s: &mut S,
    key: &str,
    i: usize,
    lo: f32,
    hi: f32,
    text: impl FnOnce(&str) -> String,
) {
    let f = field::<S>(key);
    let (lo, hi) = (lo.max(f.min), hi.min(f.max));
    if let Mut::Floats(vs) = (f.get_mut)(s)
        && let Some(v) = vs.get_mut(i)
    {
        ui.add(float_slider(v, f, lo, hi, text(f.label)));
    }
}

/// Element `i` of the array setting `key`, labelled `text(label)`.
pub fn elem<S: Settings>(
    ui: &mut Ui,
    s: &mut S,
    key: &str,
    i: usize,
    text: impl FnOnce(&str) -> String,
) {
    let f = field::<S>(key);
    elem_in(ui, s, key, i, f.min, f.max, text);
}

/// Each of `keys`, in order.
pub fn ctls<S: Settings>(ui: &mut Ui, s: &mut S, keys: &[&str]) {
    for k in keys {
        ctl(ui, s, k);
    }
}

/// The setting's doc, first line, as the widget's tooltip.
fn hover<S>(r: egui::Response, f: &Field<S>) {
    let doc = f.summary();
    if !doc.is_empty() {
        r.on_hover_text(doc);
    }
}

fn element_name(n: usize, i: usize) -> String {
    if n == 3 {
        ["R", "G", "B"][i].to_string()
    } else {
        i.to_string()
    }
}

/// The section of `P` as its folder declares it ([`seafrost::schema::Panel`]): each row's
/// widgets from the schema. `max_texture` caps [`Row::PowerOfTwo`] settings.
pub fn panel<P: Panel>(ui: &mut Ui, s: &mut P, max_texture: u32) {
    rows(ui, s, P::ROWS, max_texture);
}

fn rows<S: Settings>(ui: &mut Ui, s: &mut S, rows_: &[Row], max_texture: u32) {
    for r in rows_ {
        match *r {
            Row::Keys(keys) => ctls(ui, s, keys),
            Row::When {
                key,
                on,
                rows: inner,
            } => {
                let enabled = matches!((field::<S>(key).get)(s), Ref::Bool(v) if *v == on);
                ui.add_enabled_ui(enabled, |ui| rows(ui, s, inner, max_texture));
            }
            Row::Heading(text) => {
                ui.strong(text);
            }
            Row::Elements { keys, prefix } => {
                let n = keys
                    .iter()
                    .map(|k| match field::<S>(k).kind {
                        Kind::Floats(n) => n,
                        _ => 1,
                    })
                    .min()
                    .unwrap_or(0);
                for i in 0..n {
                    for k in keys {
                        elem(ui, s, k, i, |l| format!("{prefix} {i} {l}"));
                    }
                }
            }
            Row::PowerOfTwo(key) => {
                let f = field::<S>(key);
                let r = f.int_range();
                let (lo, hi) = (*r.start(), (*r.end()).min(max_texture));
                if let Mut::Int(v) = (f.get_mut)(s) {
                    pow2_combo(ui, key, v, lo, hi, f.label);
                }
            }
            Row::Radio(key) => {
                let f = field::<S>(key);
                let r = f.int_range();
                if let Mut::Int(v) = (f.get_mut)(s) {
                    ui.horizontal(|ui| {
                        for n in r {
                            ui.radio_value(v, n, n.to_string());
                        }
                        ui.label(f.label);
                    });
                }
            }
            Row::Ordered(lo_key, hi_key) => {
                let value = |s: &S, k: &str| match (field::<S>(k).get)(s) {
                    Ref::Float(v) => *v,
                    _ => f32::NAN,
                };
                // min <= max is part of validity: each slider's range stops at the other.
                let hi = value(s, hi_key);
                ctl_in(ui, s, lo_key, f32::NEG_INFINITY, hi);
                let lo = value(s, lo_key);
                ctl_in(ui, s, hi_key, lo, f32::INFINITY);
            }
        }
    }
}

/// A choice among powers of two in `lo..=hi` (capped at the device limit).
fn pow2_combo(ui: &mut Ui, id: &str, v: &mut u32, lo: u32, hi: u32, text: &str) {
    ui.horizontal(|ui| {
        egui::ComboBox::from_id_salt(id)
            .selected_text(format!("{v}²"))
            .show_ui(ui, |ui| {
                let mut r = lo.max(1);
                while r <= hi {
                    ui.selectable_value(v, r, format!("{r}²"));
                    r *= 2;
                }
            });
        ui.label(text);
    });
}
