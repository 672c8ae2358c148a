//! The rates of the models: the base tick (the aircraft step) and how many ticks each fire and air
//! step spans. [`crate::coupler::World::tick`] sets the order; this sets the rates.

/// Rates of the models: the one place that sets them (the order is
/// [`crate::coupler::World::tick`]'s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Schedule {
    /// Base tick = aircraft step, s.
    pub tick_s: f64,
    /// Fire step every this many ticks.
    pub fire_every: u64,
    /// Air step every this many ticks.
    pub air_every: u64,
}

/// Aircraft step, s: the production step of the 6-DOF models (RK4), the flight scenarios' 0.01 s:
/// at 0.02 s the helicopter doublet check lands 1.18 % off dt -> 0, past VALIDATION.md's 1 %.
pub const AIRCRAFT_DT_S: f64 = 0.01;

impl Schedule {
    /// The schedule for fire step `fire_dt_s` and air step `air_dt_s` (rounded to whole ticks).
    pub fn new(fire_dt_s: f64, air_dt_s: f64) -> Self {
        let every = |dt: f64| ((dt / AIRCRAFT_DT_S).round() as u64).max(1);
        Self {
            tick_s: AIRCRAFT_DT_S,
            fire_every: every(fire_dt_s),
            air_every: every(air_dt_s),
        }
    }

    /// True when the fire steps at the end of tick number `tick` (counted from 1).
    pub fn fire_due(&self, tick: u64) -> bool {
        tick % self.fire_every == 0
    }

    /// True when the air steps at the end of tick number `tick` (counted from 1).
    pub fn air_due(&self, tick: u64) -> bool {
        tick % self.air_every == 0
    }

    /// The fire step, s.
    pub fn fire_dt_s(&self) -> f64 {
        self.tick_s * self.fire_every as f64
    }

    /// The air step, s.
    pub fn air_dt_s(&self) -> f64 {
        self.tick_s * self.air_every as f64
    }

    /// True on the ticks whose aircraft state goes into the tracks (once a second).
    pub fn records_track(&self, tick: u64) -> bool {
        tick % (1.0 / self.tick_s).round().max(1.0) as u64 == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_whole_ticks_and_due_on_their_multiples() {
        let s = Schedule::new(2.0, 4.0);
        assert_eq!((s.fire_every, s.air_every), (200, 400));
        assert!((s.fire_dt_s() - 2.0).abs() < 1e-12 && (s.air_dt_s() - 4.0).abs() < 1e-12);
        assert!(!s.fire_due(199) && s.fire_due(200) && s.fire_due(400));
        assert!(!s.air_due(200) && s.air_due(400));
        assert!(s.records_track(0) && s.records_track(100) && !s.records_track(50));
        let tiny = Schedule::new(0.001, 0.0);
        assert_eq!((tiny.fire_every, tiny.air_every), (1, 1));
    }
}
