//! One declaration per setting.
//!
//! A settings struct is written once, with [`settings_struct!`](crate::settings_struct): each
//! field's name (which is its scene-file key), doc comment, type, default, viewer label, range
//! and slider scale. The macro generates the struct, its `Default` and its [`Settings`]
//! implementation: a `const` table of [`Field`]s with accessors as fn pointers. From that one
//! table,
//! - [`check`] range-checks a value (the settings' `validate()`; cross-field rules stay explicit
//!   checks after it), with messages that name the setting (`camera_blur.shutter = 1.5 is out
//!   of range [0, 1]`);
//! - [`Overrides`] is the scene file's table of the struct (`[render.camera_blur]`): every key
//!   optional, unknown keys and wrong types rejected by the TOML parser with the span of the
//!   offending text, and written back out by `to_toml`; [`table`] reads and writes a whole
//!   struct the same way where it is a table of another file (the grade's look files);
//! - the viewer (`seafrost view`) takes each slider's range, scale, step and label.
//!
//! A field's type decides its [`Kind`] through [`Setting`]: `bool`, `u32`, `f32`, `[f32; N]`
//! (each element in the range), or an enum declared with
//! [`settings_choice!`](crate::settings_choice). Fields that are themselves tables (the water's
//! `ocean`, `grid`, `detail_layers`) are declared in the macro's `nested { ... }` part: they are
//! keys of the table ([`Settings::KEYS`]) but not [`Field`]s, and their owner handles them.
//!
//! This module is a low layer: it knows nothing of the renderer or its effects.

use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde::ser::{SerializeMap, SerializeSeq};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;
use std::marker::PhantomData;

/// What a setting holds (from its Rust type, see [`Setting`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Bool,
    /// A `u32` in `[min, max]`.
    Int,
    /// An `f32` in `[min, max]` (finite).
    Float,
    /// `[f32; len]`, each element in `[min, max]`.
    Floats(usize),
    /// One of these names (the scene file's spelling, snake_case).
    Choice(&'static [&'static str]),
}

/// A setting's current value, borrowed.
pub enum Ref<'a> {
    Bool(&'a bool),
    Int(&'a u32),
    Float(&'a f32),
    Floats(&'a [f32]),
    /// The index into the names of [`Kind::Choice`].
    Choice(usize),
}

/// A setting, borrowed mutably.
pub enum Mut<'a> {
    Bool(&'a mut bool),
    Int(&'a mut u32),
    Float(&'a mut f32),
    Floats(&'a mut [f32]),
    Choice(&'a mut dyn Choice),
}

/// An enum setting (see [`settings_choice!`](crate::settings_choice)).
pub trait Choice {
    fn index(&self) -> usize;
    /// `i` is an index into the names; others are ignored.
    fn set_index(&mut self, i: usize);
}

/// A type a setting can have.
pub trait Setting {
    const KIND: Kind;
    /// Names of a choice that are planned but not built: the scene file's reader refuses them
    /// with a message that says so (instead of "unknown variant").
    const PLANNED: &'static [&'static str] = &[];
    fn as_ref(&self) -> Ref<'_>;
    fn as_mut(&mut self) -> Mut<'_>;
}

impl Setting for bool {
    const KIND: Kind = Kind::Bool;
    fn as_ref(&self) -> Ref<'_> {
        Ref::Bool(self)
    }
    fn as_mut(&mut self) -> Mut<'_> {
        Mut::Bool(self)
    }
}

impl Setting for u32 {
    const KIND: Kind = Kind::Int;
    fn as_ref(&self) -> Ref<'_> {
        Ref::Int(self)
    }
    fn as_mut(&mut self) -> Mut<'_> {
        Mut::Int(self)
    }
}

impl Setting for f32 {
    const KIND: Kind = Kind::Float;
    fn as_ref(&self) -> Ref<'_> {
        Ref::Float(self)
    }
    fn as_mut(&mut self) -> Mut<'_> {
        Mut::Float(self)
    }
}

impl<const N: usize> Setting for [f32; N] {
    const KIND: Kind = Kind::Floats(N);
    fn as_ref(&self) -> Ref<'_> {
        Ref::Floats(self)
    }
    fn as_mut(&mut self) -> Mut<'_> {
        Mut::Floats(self)
    }
}

/// One setting of a settings struct `S`.
pub struct Field<S: 'static> {
    /// The field's name: its scene-file key, and the last part of its name in messages.
    pub key: &'static str,
    /// The viewer's label.
    pub label: &'static str,
    /// The field's doc comment.
    pub doc: &'static str,
    pub kind: Kind,
    /// A choice's planned names ([`Setting::PLANNED`]), refused as not built yet.
    pub planned: &'static [&'static str],
    /// Range of `Int`, `Float` and `Floats` (each element); unbounded when not declared.
    pub min: f32,
    pub max: f32,
    /// Logarithmic slider, with this smallest positive value.
    pub log: Option<f32>,
    /// Slider step; 0: continuous (integers step by 1).
    pub step: f32,
    pub get: for<'a> fn(&'a S) -> Ref<'a>,
    pub get_mut: for<'a> fn(&'a mut S) -> Mut<'a>,
}

impl<S> Field<S> {
    /// The declared range as `f32` (for sliders).
    pub fn range(&self) -> std::ops::RangeInclusive<f32> {
        self.min..=self.max
    }
    /// The declared range as `u32` (for integer sliders).
    pub fn int_range(&self) -> std::ops::RangeInclusive<u32> {
        (self.min.max(0.0) as u32)..=(self.max.min(u32::MAX as f32) as u32)
    }
    /// The first line of the doc comment.
    pub fn summary(&self) -> &'static str {
        self.doc.lines().next().unwrap_or("").trim()
    }

    fn out_of_range(&self, name: &str, v: impl fmt::Display) -> String {
        format!("{name} = {v} is out of range [{}, {}]", self.min, self.max)
    }

    /// Range-check this field of `s`; `path` prefixes the key in the message.
    pub fn check(&self, s: &S, path: &str) -> Result<(), String> {
        let name = || {
            if path.is_empty() {
                self.key.to_string()
            } else {
                format!("{path}.{}", self.key)
            }
        };
        let ok = |v: f32| v.is_finite() && v >= self.min && v <= self.max;
        match (self.get)(s) {
            Ref::Bool(_) | Ref::Choice(_) => Ok(()),
            Ref::Int(&v) => {
                if (v as f64) >= self.min as f64 && (v as f64) <= self.max as f64 {
                    Ok(())
                } else {
                    Err(self.out_of_range(&name(), v))
                }
            }
            Ref::Float(&v) => {
                if ok(v) {
                    Ok(())
                } else {
                    Err(self.out_of_range(&name(), v))
                }
            }
            Ref::Floats(vs) => {
                for (i, &v) in vs.iter().enumerate() {
                    if !ok(v) {
                        return Err(self.out_of_range(&format!("{}[{i}]", name()), v));
                    }
                }
                Ok(())
            }
        }
    }
}

/// A settings struct declared with [`settings_struct!`](crate::settings_struct).
pub trait Settings: Default + Sized + 'static {
    /// Its name in messages, the dotted path under `render` (`camera_blur`, `water.grid`).
    const PATH: &'static str;
    /// Every key of its scene-file table: the fields', then the nested tables'.
    const KEYS: &'static [&'static str];
    const FIELDS: &'static [Field<Self>];
    /// The key that a bare value stands for, when the table may be written as one value
    /// (`antialiasing = "fxaa"` for `[antialiasing] mode = "fxaa"`); None: tables only.
    const SHORTHAND: Option<&'static str> = None;

    /// The field named `key`.
    fn field(key: &str) -> Option<&'static Field<Self>> {
        Self::FIELDS.iter().find(|f| f.key == key)
    }
}

/// Range-check every field of `s`; the message names the setting as `PATH.key`.
pub fn check<S: Settings>(s: &S) -> Result<(), String> {
    check_at(s, S::PATH)
}

/// [`check`], naming the settings `path` (`water.detail_layers[2]`).
pub fn check_at<S: Settings>(s: &S, path: &str) -> Result<(), String> {
    S::FIELDS.iter().try_for_each(|f| f.check(s, path))
}

// ---------------------------------------------------------------------------------------------
// The viewer's panel

/// One row of a settings struct's section in the viewer's panel (`seafrost view`). Rows name
/// settings by key; each widget takes its kind, range, scale and label from the schema. The
/// library declares the layout beside the settings (no UI code here); the viewer draws it.
#[derive(Clone, Copy, Debug)]
pub enum Row {
    /// These settings, one widget each: a checkbox, a slider, sliders per element, or radio
    /// buttons for a choice.
    Keys(&'static [&'static str]),
    /// `rows`, enabled only while the `bool` setting `key` is `on`.
    When {
        key: &'static str,
        on: bool,
        rows: &'static [Row],
    },
    /// A heading over the rows after it.
    Heading(&'static str),
    /// Element `i` of each of these array settings, for every `i` in turn, labelled
    /// `PREFIX i LABEL` (the two droplet layers' scale and depth).
    Elements {
        keys: &'static [&'static str],
        prefix: &'static str,
    },
    /// An integer setting that takes powers of two within its range, capped at the device's
    /// largest texture.
    PowerOfTwo(&'static str),
    /// An integer setting as one radio button per value.
    Radio(&'static str),
    /// Two settings with `min <= max`: each slider's range stops at the other's value.
    Ordered(&'static str, &'static str),
}

/// A settings struct's section in the viewer's panel: its title and its rows. Declared in the
/// effect's folder, with its settings.
pub trait Panel: Settings {
    const TITLE: &'static str;
    const ROWS: &'static [Row];

    /// Every key the rows draw a widget for (a `When`'s switch is drawn by its own row).
    fn row_keys() -> Vec<&'static str> {
        fn walk(rows: &[Row], out: &mut Vec<&'static str>) {
            for r in rows {
                match *r {
                    Row::Keys(k) | Row::Elements { keys: k, .. } => out.extend_from_slice(k),
                    Row::When { rows, .. } => walk(rows, out),
                    Row::PowerOfTwo(k) | Row::Radio(k) => out.push(k),
                    Row::Ordered(a, b) => out.extend([a, b]),
                    Row::Heading(_) => {}
                }
            }
        }
        let mut out = Vec::new();
        walk(Self::ROWS, &mut out);
        out
    }
}

/// What visits the panel sections of a settings collection in order (the viewer does, with
/// `RenderSettings::panels`).
pub trait PanelVisitor {
    fn section<P: Panel>(&mut self, settings: &mut P);
}

// ---------------------------------------------------------------------------------------------
// Scene-file tables

/// One value of an [`Overrides`] table.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Bool(bool),
    Int(u32),
    Float(f32),
    Floats(Vec<f32>),
    /// Index into the names of [`Kind::Choice`].
    Choice(usize),
}

impl Value {
    /// The value of a field of `s`.
    pub fn of<S>(f: &Field<S>, s: &S) -> Value {
        match (f.get)(s) {
            Ref::Bool(v) => Value::Bool(*v),
            Ref::Int(v) => Value::Int(*v),
            Ref::Float(v) => Value::Float(*v),
            Ref::Floats(v) => Value::Floats(v.to_vec()),
            Ref::Choice(i) => Value::Choice(i),
        }
    }

    /// Write into a field of `s` (a value of another kind is ignored; [`ValueSeed`] only
    /// makes values of the field's kind).
    pub fn write<S>(&self, f: &Field<S>, s: &mut S) {
        match ((f.get_mut)(s), self) {
            (Mut::Bool(d), Value::Bool(v)) => *d = *v,
            (Mut::Int(d), Value::Int(v)) => *d = *v,
            (Mut::Float(d), Value::Float(v)) => *d = *v,
            (Mut::Floats(d), Value::Floats(v)) if d.len() == v.len() => d.copy_from_slice(v),
            (Mut::Choice(d), Value::Choice(i)) => d.set_index(*i),
            _ => {}
        }
    }
}

/// The scene-file table of a settings struct `S` (`[render.camera_blur]`): every key optional,
/// absent keys keep the settings' values. Ranges are checked on the settings it is applied to.
pub struct Overrides<S> {
    /// (index into `S::FIELDS`, value), ordered by index.
    entries: Vec<(usize, Value)>,
    _s: PhantomData<fn() -> S>,
}

impl<S> Default for Overrides<S> {
    fn default() -> Self {
        Overrides {
            entries: Vec::new(),
            _s: PhantomData,
        }
    }
}

impl<S> Clone for Overrides<S> {
    fn clone(&self) -> Self {
        Overrides {
            entries: self.entries.clone(),
            _s: PhantomData,
        }
    }
}

impl<S> PartialEq for Overrides<S> {
    fn eq(&self, o: &Self) -> bool {
        self.entries == o.entries
    }
}

impl<S: Settings> fmt::Debug for Overrides<S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut m = f.debug_map();
        for (i, v) in &self.entries {
            m.entry(&S::FIELDS[*i].key, v);
        }
        m.finish()
    }
}

impl<S: Settings> Overrides<S> {
    /// Write the given keys over `s`.
    pub fn apply(&self, s: &mut S) {
        for (i, v) in &self.entries {
            v.write(&S::FIELDS[*i], s);
        }
    }

    /// Every key, from `s` (for writing a scene file out).
    pub fn from_settings(s: &S) -> Self {
        Overrides {
            entries: S::FIELDS
                .iter()
                .enumerate()
                .map(|(i, f)| (i, Value::of(f, s)))
                .collect(),
            _s: PhantomData,
        }
    }

    /// The value given for `key`.
    pub fn get(&self, key: &str) -> Option<&Value> {
        let i = S::FIELDS.iter().position(|f| f.key == key)?;
        self.entries.iter().find(|(j, _)| *j == i).map(|(_, v)| v)
    }

    /// Give `key` the value `v` (of the field's kind). False for a key that is not a field.
    pub fn set(&mut self, key: &str, v: Value) -> bool {
        match S::FIELDS.iter().position(|f| f.key == key) {
            Some(i) => {
                self.insert(i, v);
                true
            }
            None => false,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    fn insert(&mut self, i: usize, v: Value) {
        match self.entries.binary_search_by_key(&i, |(j, _)| *j) {
            Ok(at) => self.entries[at].1 = v,
            Err(at) => self.entries.insert(at, (i, v)),
        }
    }

    /// Serialize the entries into a map being written (for tables with nested keys).
    pub fn serialize_entries<M: SerializeMap>(&self, m: &mut M) -> Result<(), M::Error> {
        for (i, v) in &self.entries {
            let f = &S::FIELDS[*i];
            m.serialize_entry(f.key, &Entry(f.kind, v))?;
        }
        Ok(())
    }

    /// Read one value of a map being visited, for the key `key` that [`KeySeed`] returned
    /// (for tables with nested keys).
    pub fn read_entry<'de, A: MapAccess<'de>>(
        &mut self,
        key: Key,
        map: &mut A,
    ) -> Result<(), A::Error> {
        match key {
            Key::Field(i) => {
                let f = &S::FIELDS[i];
                let v = map.next_value_seed(ValueSeed(f.kind, f.planned))?;
                self.insert(i, v);
                Ok(())
            }
            Key::Nested(k) => Err(de::Error::custom(format!(
                "`{k}` is a table of its own here"
            ))),
        }
    }
}

struct Entry<'a>(Kind, &'a Value);

impl Serialize for Entry<'_> {
    fn serialize<Z: Serializer>(&self, s: Z) -> Result<Z::Ok, Z::Error> {
        match (self.1, self.0) {
            (Value::Bool(v), _) => s.serialize_bool(*v),
            (Value::Int(v), _) => s.serialize_u32(*v),
            (Value::Float(v), _) => s.serialize_f32(*v),
            (Value::Floats(v), _) => {
                let mut q = s.serialize_seq(Some(v.len()))?;
                for x in v {
                    q.serialize_element(x)?;
                }
                q.end()
            }
            (Value::Choice(i), Kind::Choice(names)) => {
                s.serialize_str(names.get(*i).copied().unwrap_or_default())
            }
            (Value::Choice(i), _) => s.serialize_u64(*i as u64),
        }
    }
}

impl<S: Settings> Serialize for Overrides<S> {
    fn serialize<Z: Serializer>(&self, s: Z) -> Result<Z::Ok, Z::Error> {
        let mut m = s.serialize_map(Some(self.entries.len()))?;
        self.serialize_entries(&mut m)?;
        m.end()
    }
}

impl<'de, S: Settings> Deserialize<'de> for Overrides<S> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<S>(PhantomData<fn() -> S>);
        impl<'de, S: Settings> Visitor<'de> for V<S> {
            type Value = Overrides<S>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                write!(f, "a table of `{}` settings", S::PATH)
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Overrides<S>, A::Error> {
                let mut o = Overrides::default();
                while let Some(k) = map.next_key_seed(KeySeed::<S>::new())? {
                    o.read_entry(k, &mut map)?;
                }
                Ok(o)
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Overrides<S>, E> {
                let i = S::SHORTHAND
                    .and_then(|k| S::FIELDS.iter().position(|f| f.key == k))
                    .ok_or_else(|| E::invalid_type(de::Unexpected::Str(v), &self))?;
                let f = &S::FIELDS[i];
                let Kind::Choice(names) = f.kind else {
                    return Err(E::invalid_type(de::Unexpected::Str(v), &self));
                };
                let c = ChoiceVisitor(names, f.planned).visit_str(v)?;
                let mut o = Overrides::default();
                o.insert(i, Value::Choice(c));
                Ok(o)
            }
        }
        if S::SHORTHAND.is_some() {
            d.deserialize_any(V(PhantomData))
        } else {
            d.deserialize_map(V(PhantomData))
        }
    }
}

/// A whole settings struct as a table inside a serde type, through [`Overrides`]: every key
/// optional (absent keys keep the declared defaults), unknown keys and wrong types are the
/// parser's errors, and every field is written out. For structs without nested tables; ranges
/// are not checked here (that is [`check`]'s job, after reading). Use it on the field as
/// `#[serde(with = "seafrost::schema::table")]`.
pub mod table {
    use super::{Overrides, Settings};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Settings, Z: Serializer>(s: &S, z: Z) -> Result<Z::Ok, Z::Error> {
        Overrides::from_settings(s).serialize(z)
    }

    pub fn deserialize<'de, S: Settings, D: Deserializer<'de>>(d: D) -> Result<S, D::Error> {
        let mut s = S::default();
        Overrides::<S>::deserialize(d)?.apply(&mut s);
        Ok(s)
    }
}

/// A key of `S`'s table, as [`KeySeed`] reads it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Key {
    /// Index into `S::FIELDS`.
    Field(usize),
    /// A nested table's key.
    Nested(&'static str),
}

/// Reads a key of `S`'s table; an unknown key is serde's "unknown field" error (located at the
/// key by the TOML parser).
pub struct KeySeed<S>(PhantomData<fn() -> S>);

impl<S> KeySeed<S> {
    pub fn new() -> Self {
        KeySeed(PhantomData)
    }
}

impl<S> Default for KeySeed<S> {
    fn default() -> Self {
        Self::new()
    }
}

impl<'de, S: Settings> DeserializeSeed<'de> for KeySeed<S> {
    type Value = Key;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Key, D::Error> {
        struct V<S>(PhantomData<fn() -> S>);
        impl<S: Settings> Visitor<'_> for V<S> {
            type Value = Key;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a setting's name")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Key, E> {
                if let Some(i) = S::FIELDS.iter().position(|f| f.key == v) {
                    return Ok(Key::Field(i));
                }
                match S::KEYS.iter().find(|k| **k == v) {
                    Some(k) => Ok(Key::Nested(k)),
                    None => Err(E::unknown_field(v, S::KEYS)),
                }
            }
        }
        d.deserialize_identifier(V::<S>(PhantomData))
    }
}

/// Reads one value of a field of this kind.
pub struct ValueSeed(pub Kind, pub &'static [&'static str]);

impl<'de> DeserializeSeed<'de> for ValueSeed {
    type Value = Value;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        match self.0 {
            Kind::Bool => bool::deserialize(d).map(Value::Bool),
            Kind::Int => u32::deserialize(d).map(Value::Int),
            Kind::Float => f32::deserialize(d).map(Value::Float),
            Kind::Floats(n) => d.deserialize_seq(FloatsVisitor(n)).map(Value::Floats),
            Kind::Choice(names) => d
                .deserialize_str(ChoiceVisitor(names, self.1))
                .map(Value::Choice),
        }
    }
}

/// Fixed-length arrays that refuse extra elements. serde's `[T; N]` reads N elements and
/// ignores the rest, so `position = [10, 4, 10, "junk"]` was read as `[10, 4, 10]`; these read
/// the whole array and give its length when it is wrong. Used with
/// `#[serde(deserialize_with = "fixed::array")]` (and `fixed::option`, `fixed::vec`).
pub mod fixed {
    use serde::de::Error;
    use serde::{Deserialize, Deserializer};

    fn exact<T, E: Error, const N: usize>(v: Vec<T>) -> Result<[T; N], E> {
        let n = v.len();
        v.try_into()
            .map_err(|_| E::invalid_length(n, &format!("an array of {N}").as_str()))
    }

    pub fn array<'de, D, T, const N: usize>(d: D) -> Result<[T; N], D::Error>
    where
        D: Deserializer<'de>,
        T: Deserialize<'de>,
    {
        exact(Vec::<T>::deserialize(d)?)
    }

    pub fn option<'de, D, T, const N: usize>(d: D) -> Result<Option<[T; N]>, D::Error>
    where
        D: Deserializer<'de>,
        T: Deserialize<'de>,
    {
        Ok(Some(exact(Vec::<T>::deserialize(d)?)?))
    }

    pub fn vec<'de, D, T, const N: usize>(d: D) -> Result<Vec<[T; N]>, D::Error>
    where
        D: Deserializer<'de>,
        T: Deserialize<'de>,
    {
        Vec::<Vec<T>>::deserialize(d)?
            .into_iter()
            .map(exact)
            .collect()
    }
}

struct FloatsVisitor(usize);

impl<'de> Visitor<'de> for FloatsVisitor {
    type Value = Vec<f32>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "an array of length {}", self.0)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<f32>, A::Error> {
        let mut v = Vec::with_capacity(self.0);
        while let Some(x) = seq.next_element::<f32>()? {
            v.push(x);
        }
        if v.len() != self.0 {
            return Err(de::Error::invalid_length(v.len(), &self));
        }
        Ok(v)
    }
}

/// A choice's names, and its planned names (refused as not built yet).
struct ChoiceVisitor(&'static [&'static str], &'static [&'static str]);

impl Visitor<'_> for ChoiceVisitor {
    type Value = usize;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("one of ")?;
        for (i, n) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "\"{n}\"")?;
        }
        Ok(())
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<usize, E> {
        if self.1.contains(&v) {
            let mut built = String::new();
            for (i, n) in self.0.iter().enumerate() {
                built += &format!("{}\"{n}\"", if i > 0 { ", " } else { "" });
            }
            return Err(E::custom(format!(
                "\"{v}\" is not built yet; one of {built}"
            )));
        }
        self.0
            .iter()
            .position(|n| *n == v)
            .ok_or_else(|| E::unknown_variant(v, self.0))
    }
}

// ---------------------------------------------------------------------------------------------
// Declaration

/// Declares a settings struct once: the struct, its `Default` and its
/// [`Settings`](crate::schema::Settings) schema.
///
/// ```ignore
/// seafrost::settings_struct! {
///     /// Doc of the struct.
///     #[derive(Clone, Debug, PartialEq)]
///     pub struct BlurSettings in "blur" {
///         /// Doc of the field (also the schema's doc).
///         pub enabled: bool = true => "enabled";
///         /// Taps per pass.
///         pub samples: u32 = 8 => "taps per pass", range(2, 16);
///         /// Longest blur.
///         pub max_length: f32 = 0.25 => "longest blur", range(0.001, 0.5), log(1e-6);
///     }
///     nested {
///         /// A table of its own, handled by the owner.
///         pub grid: GridShape = GridShape::default();
///     }
/// }
/// ```
/// `in "path" shorthand "key"` lets the scene file give the table as one value, the choice
/// `key` (`antialiasing = "fxaa"` for `[antialiasing] mode = "fxaa"`).
/// After `=>`: the viewer's label; then optionally `range(min, max)` (inclusive; for `u32`,
/// `f32` and each element of `[f32; N]`), `log(smallest_positive)` (a logarithmic slider) and
/// `step(s)`, in that order.
#[macro_export]
macro_rules! settings_struct {
    (
        $(#[$sm:meta])*
        pub struct $name:ident in $path:literal $(shorthand $sh:literal)? {
            $(
                $(#[doc = $doc:literal])*
                pub $f:ident : $t:ty = $def:expr => $label:literal
                    $(, range($lo:expr, $hi:expr))?
                    $(, log($sp:expr))?
                    $(, step($st:expr))?
                ;
            )*
        }
        $(
            nested {
                $(
                    $(#[doc = $ndoc:literal])*
                    pub $nf:ident : $nt:ty = $ndef:expr;
                )*
            }
        )?
    ) => {
        $(#[$sm])*
        pub struct $name {
            $( $(#[doc = $doc])* pub $f: $t, )*
            $($( $(#[doc = $ndoc])* pub $nf: $nt, )*)?
        }

        impl Default for $name {
            fn default() -> Self {
                $name {
                    $( $f: $def, )*
                    $($( $nf: $ndef, )*)?
                }
            }
        }

        impl $crate::schema::Settings for $name {
            const PATH: &'static str = $path;
            const SHORTHAND: Option<&'static str> = $crate::__settings_or!($( Some($sh) )? ; None);
            const KEYS: &'static [&'static str] = &[
                $( stringify!($f), )*
                $($( stringify!($nf), )*)?
            ];
            const FIELDS: &'static [$crate::schema::Field<Self>] = &[
                $(
                    $crate::schema::Field {
                        key: stringify!($f),
                        label: $label,
                        doc: concat!($($doc, "\n",)*),
                        kind: <$t as $crate::schema::Setting>::KIND,
                        planned: <$t as $crate::schema::Setting>::PLANNED,
                        min: $crate::__settings_or!($( ($lo) as f32 )? ; f32::NEG_INFINITY),
                        max: $crate::__settings_or!($( ($hi) as f32 )? ; f32::INFINITY),
                        log: $crate::__settings_or!($( Some(($sp) as f32) )? ; None),
                        step: $crate::__settings_or!($( ($st) as f32 )? ; 0.0),
                        get: |s| $crate::schema::Setting::as_ref(&s.$f),
                        get_mut: |s| $crate::schema::Setting::as_mut(&mut s.$f),
                    },
                )*
            ];
        }
    };
}

/// `$v` when given, else `$d` (for [`settings_struct!`]).
#[macro_export]
#[doc(hidden)]
macro_rules! __settings_or {
    (; $d:expr) => {
        $d
    };
    ($v:expr ; $d:expr) => {
        $v
    };
}

/// Makes a fieldless enum a setting: `settings_choice!(Tonemapper { AcesFitted = "aces_fitted",
/// Hable = "hable" })`. The names are the scene file's (keep them equal to serde's). A trailing
/// `planned ["taa"]` names choices that are not built yet: the reader refuses them, saying so.
#[macro_export]
macro_rules! settings_choice {
    ($t:ty { $($v:ident = $n:literal),* $(,)? } $(planned [$($p:literal),* $(,)?])?) => {
        impl $crate::schema::Choice for $t {
            fn index(&self) -> usize {
                let all = [$(<$t>::$v),*];
                all.iter().position(|x| x == self).unwrap_or(0)
            }
            fn set_index(&mut self, i: usize) {
                let all = [$(<$t>::$v),*];
                if let Some(v) = all.get(i) {
                    *self = *v;
                }
            }
        }
        impl $crate::schema::Setting for $t {
            const KIND: $crate::schema::Kind =
                $crate::schema::Kind::Choice(&[$($n),*]);
            const PLANNED: &'static [&'static str] = &[$($($p),*)?];
            fn as_ref(&self) -> $crate::schema::Ref<'_> {
                $crate::schema::Ref::Choice($crate::schema::Choice::index(self))
            }
            fn as_mut(&mut self) -> $crate::schema::Mut<'_> {
                $crate::schema::Mut::Choice(self)
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Mode {
        A,
        B,
    }
    crate::settings_choice!(Mode { A = "a", B = "b" });

    crate::settings_struct! {
        /// A test struct.
        #[derive(Clone, Debug, PartialEq)]
        pub struct T in "t" {
            /// On.
            pub on: bool = true => "on";
            /// Count.
            pub n: u32 = 3 => "count", range(1, 8);
            /// Amount.
            pub x: f32 = 0.5 => "amount", range(0.0, 1.0), log(1e-3);
            /// Colour.
            pub c: [f32; 3] = [0.1, 0.2, 0.3] => "colour", range(0.0, 1.0);
            pub mode: Mode = Mode::A => "mode";
        }
        nested {
            /// Not a field.
            pub inner: Vec<u8> = Vec::new();
        }
    }

    #[test]
    fn declaration_gives_defaults_and_schema() {
        let t = T::default();
        assert_eq!(
            (t.on, t.n, t.x, t.c, t.mode),
            (true, 3, 0.5, [0.1, 0.2, 0.3], Mode::A)
        );
        assert_eq!(T::KEYS, ["on", "n", "x", "c", "mode", "inner"]);
        let x = T::field("x").unwrap();
        assert_eq!(
            (x.min, x.max, x.log, x.label),
            (0.0, 1.0, Some(1e-3), "amount")
        );
        assert_eq!(x.doc.trim(), "Amount.");
        assert_eq!(T::field("c").unwrap().kind, Kind::Floats(3));
        assert_eq!(T::field("mode").unwrap().kind, Kind::Choice(&["a", "b"]));
        assert!(T::field("inner").is_none());
    }

    #[test]
    fn check_names_the_setting() {
        let mut t = T::default();
        check(&t).unwrap();
        t.n = 9;
        assert_eq!(check(&t).unwrap_err(), "t.n = 9 is out of range [1, 8]");
        t.n = 1;
        t.c[1] = 2.0;
        assert_eq!(check(&t).unwrap_err(), "t.c[1] = 2 is out of range [0, 1]");
        t.c[1] = 0.5;
        t.x = f32::NAN;
        assert!(check_at(&t, "a.b").unwrap_err().starts_with("a.b.x = NaN"));
    }

    #[test]
    fn overrides_round_trip_through_toml() {
        let o: Overrides<T> = toml::from_str("x = 0.25\nmode = \"b\"\nc = [1, 0.5, 0]\n").unwrap();
        let mut t = T::default();
        o.apply(&mut t);
        assert_eq!((t.x, t.mode, t.c, t.n), (0.25, Mode::B, [1.0, 0.5, 0.0], 3));
        let all = Overrides::from_settings(&t);
        let text = toml::to_string(&all).unwrap();
        let back: Overrides<T> = toml::from_str(&text).unwrap();
        assert_eq!(back, all);
        let mut u = T::default();
        back.apply(&mut u);
        assert_eq!(u, t);
    }

    #[derive(serde::Serialize, serde::Deserialize, Debug, Default, PartialEq)]
    #[serde(default)]
    struct Outer {
        #[serde(with = "super::table")]
        t: U,
    }

    crate::settings_struct! {
        #[derive(Clone, Debug, PartialEq)]
        pub struct U in "u" {
            pub x: f32 = 0.5 => "x", range(0.0, 1.0);
            pub c: [f32; 2] = [0.1, 0.2] => "c";
        }
    }

    #[test]
    fn whole_tables_take_the_declared_defaults() {
        let o: Outer = toml::from_str("[t]\nc = [1, 2]\n").unwrap();
        assert_eq!((o.t.x, o.t.c), (0.5, [1.0, 2.0]));
        let o: Outer = toml::from_str("").unwrap();
        assert_eq!(o.t, U::default());
        let text = toml::to_string(&o).unwrap();
        assert_eq!(text, "[t]\nx = 0.5\nc = [0.1, 0.2]\n");
        assert_eq!(toml::from_str::<Outer>(&text).unwrap(), o);
        let e = toml::from_str::<Outer>("[t]\ny = 1\n").unwrap_err();
        assert!(e.message().contains("unknown field `y`"), "{e}");
        assert_eq!(e.span().map(|s| s.start), Some(4), "{e}");
    }

    #[test]
    fn bad_tables_are_serde_errors() {
        let e = toml::from_str::<Overrides<T>>("y = 1\n").unwrap_err();
        assert!(e.message().contains("unknown field `y`"), "{e}");
        let e = toml::from_str::<Overrides<T>>("inner = 1\n").unwrap_err();
        assert!(e.message().contains("inner"), "{e}");
        let e = toml::from_str::<Overrides<T>>("on = \"yes\"\n").unwrap_err();
        assert!(e.message().contains("invalid type"), "{e}");
        let e = toml::from_str::<Overrides<T>>("c = [1, 2]\n").unwrap_err();
        assert!(e.message().contains("length"), "{e}");
        let e = toml::from_str::<Overrides<T>>("mode = \"c\"\n").unwrap_err();
        assert!(e.message().contains("unknown variant"), "{e}");
        let e = toml::from_str::<Overrides<T>>("n = -1\n").unwrap_err();
        assert!(e.span().is_some(), "{e}");
    }
}
