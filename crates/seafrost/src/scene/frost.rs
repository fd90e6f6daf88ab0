//! An object's frost: the data the scene holds ([`Frost`], its [`FreezeSchedule`]). How the
//! frost layer is rendered lives in `crate::frozen`, which re-exports these types.

/// Which "up" the snow follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SnowSpace {
    /// World +y: snow stays on top whatever the object does.
    #[default]
    World,
    /// The object's own +y: snow rides on a rotating object's top.
    Object,
}

/// How a [`FreezeSchedule`] drives the frost amount over time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FreezeMode {
    /// Clear until `start`, frozen after `start + duration`.
    #[default]
    Freeze,
    /// Frozen until `start`, clear after `start + duration`.
    Thaw,
    /// From `start`: freeze for `duration`, hold frozen for `hold`, thaw for `duration`, hold
    /// clear for `hold`, and again.
    Loop,
}

crate::settings_choice!(SnowSpace {
    World = "world",
    Object = "object",
});

crate::settings_choice!(FreezeMode {
    Freeze = "freeze",
    Thaw = "thaw",
    Loop = "loop",
});

crate::settings_struct! {
    /// A dynamic freeze: scales an object's frost amount by a factor in [0, 1] over scene time
    /// (`schedule = { mode, start, duration, hold }` of an object's `frost`).
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct FreezeSchedule in "schedule" {
        /// Freeze, thaw, or loop.
        pub mode: FreezeMode = FreezeMode::Freeze => "mode";
        /// Scene time (s) when the transition starts.
        pub start: f32 = 0.0 => "start (s)", range(-1e6, 1e6);
        /// Seconds a freeze (or thaw) takes.
        pub duration: f32 = 4.0 => "duration (s)", range(0.01, 1e5);
        /// Loop only: seconds held frozen and held clear.
        pub hold: f32 = 2.0 => "hold (s)", range(0.0, 1e5);
    }
}

impl FreezeSchedule {
    /// The factor at scene time `t`: 0 clear, 1 fully frozen, linear during a transition.
    pub fn factor(&self, t: f32) -> f32 {
        let d = self.duration.max(1e-3);
        let ramp = ((t - self.start) / d).clamp(0.0, 1.0);
        match self.mode {
            FreezeMode::Freeze => ramp,
            FreezeMode::Thaw => 1.0 - ramp,
            FreezeMode::Loop => {
                if t <= self.start {
                    return 0.0;
                }
                let h = self.hold.max(0.0);
                let u = (t - self.start).rem_euclid(2.0 * (d + h));
                if u < d {
                    u / d
                } else if u < d + h {
                    1.0
                } else if u < 2.0 * d + h {
                    1.0 - (u - d - h) / d
                } else {
                    0.0
                }
            }
        }
    }

    pub fn validate(&self) -> Result<(), String> {
        crate::schema::check_at(self, "freeze")
    }
}

crate::settings_struct! {
    /// An object's frost: the one switch ([`Frost::amount`]), and optionally how it changes
    /// (`frost = { amount, snow_space, schedule }` on a scene file's object).
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Frost in "frost" {
        /// Frost amount: 0 = not frozen, 1 = fully frozen. With a schedule, the amount when the
        /// schedule's factor is 1.
        pub amount: f32 = 0.0 => "frozen", range(0.0, 1.0);
        /// Which up the snow follows.
        pub snow_space: SnowSpace = SnowSpace::World => "snow follows";
    }
    nested {
        /// A dynamic freeze or thaw; `None` = constant `amount`.
        pub schedule: Option<FreezeSchedule> = None;
    }
}

impl Frost {
    /// Fully frozen, world-space snow, no animation.
    pub fn frozen() -> Frost {
        Frost {
            amount: 1.0,
            ..Default::default()
        }
    }

    /// Frozen by `schedule` (amount 1 when its factor is 1).
    pub fn scheduled(schedule: FreezeSchedule) -> Frost {
        Frost {
            amount: 1.0,
            schedule: Some(schedule),
            ..Default::default()
        }
    }

    /// The amount at scene time `t` (before the material's and the global settings).
    pub fn amount_at(&self, t: f32) -> f32 {
        self.amount * self.schedule.map_or(1.0, |s| s.factor(t))
    }

    pub fn validate(&self) -> Result<(), String> {
        crate::schema::check_at(self, "")?;
        if let Some(s) = &self.schedule {
            s.validate()?;
        }
        Ok(())
    }
}
