//! Building-to-building fire spread in a built-up area: Hamada's (1951) empirical model.
//!
//! Hamada, M. (1951), "On fire spreading velocity in disasters" (Sagami Shobo, Tokyo), fitted
//! to the spread of Japanese urban conflagrations, gives the time for a fire to advance one
//! building pitch (a building's side a' plus the separation d' to the next) downwind, sideways
//! and upwind, as a function of the wind speed V (m/s), a', d' and the fraction c' of
//! fire-resistant buildings. It is the building-to-building law of most urban and
//! wildland-urban interface fire models (Iwami et al. 2004; Lee et al. 2008's review; the WIRC
//! SJSU `firebench` implementation, `Hamada_1`, whose form is used here). Each time, in minutes:
//!
//! ```text
//! t_d = [(1 - c')(3 + 0.375 a' + 8 d' / (25 + 2.5 V)) + c'(5 + 0.625 a' + 16 d' / (25 + 2.5 V))]
//!       / (1.5 (1 + 0.1 V + 0.007 V^2))                                   downwind
//! t_s = [(1 - c')(3 + 0.375 a' + 8 d' / (5 + 0.25 V)) + c'(5 + 0.625 a' + 16 d' / (5 + 0.25 V))]
//!       / (1 + 0.005 V^2)                                                   sideways
//! t_u = [(1 - c')(3 + 0.375 a' + 8 d' / (5 + 0.2 V))  + c'(5 + 0.625 a' + 16 d' / (5 + 0.2 V))]
//!       / (1 + 0.002 V^2)                                                   upwind
//! ```
//!
//! and the spread rate in each direction is (a' + d') / t. The first term of each bracket is
//! the time to involve a wooden building, the second a fire-resistant one; the d' terms the time
//! to cross the gap, shortened by the wind.

/// A built-up area as Hamada's model describes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hamada {
    /// Mean plan side of a building a', m.
    pub side_m: f32,
    /// Mean separation between neighbouring buildings d', m.
    pub separation_m: f32,
    /// Fraction of fire-resistant buildings c', 0-1.
    pub fire_resistant: f32,
}

/// Which way a building-to-building front moves relative to the wind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Heading {
    /// With the wind.
    Downwind,
    /// Across the wind.
    Sideways,
    /// Against the wind.
    Upwind,
}

impl Hamada {
    /// Minutes for the fire to advance one building pitch in direction `h` under a wind of
    /// `wind_mps` (the wind over the built-up area; Hamada used the city's surface wind).
    pub fn pitch_time_min(&self, h: Heading, wind_mps: f32) -> f32 {
        let v = wind_mps.max(0.0);
        let (a, d, c) = (self.side_m, self.separation_m, self.fire_resistant);
        let (gap, wind) = match h {
            Heading::Downwind => (25.0 + 2.5 * v, 1.5 * (1.0 + 0.1 * v + 0.007 * v * v)),
            Heading::Sideways => (5.0 + 0.25 * v, 1.0 + 0.005 * v * v),
            Heading::Upwind => (5.0 + 0.2 * v, 1.0 + 0.002 * v * v),
        };
        let wooden = 3.0 + 0.375 * a + 8.0 * d / gap;
        let resistant = 5.0 + 0.625 * a + 16.0 * d / gap;
        ((1.0 - c) * wooden + c * resistant) / wind
    }

    /// Spread rate in direction `h` under a wind of `wind_mps`, m/s.
    pub fn ros_mps(&self, h: Heading, wind_mps: f32) -> f32 {
        (self.side_m + self.separation_m) / (60.0 * self.pitch_time_min(h, wind_mps))
    }

    /// Check the description: a' and d' finite and positive (a' up to 200 m, d' up to 100 m),
    /// c' in [0, 1]. Returns the offending field, its value and what is allowed.
    pub fn check(&self) -> Result<(), (&'static str, f32, &'static str)> {
        let ok = |v: f32, lo: f32, hi: f32| v.is_finite() && v >= lo && v <= hi;
        if !ok(self.side_m, 1.0, 200.0) {
            return Err(("side_m", self.side_m, "a building side of 1 to 200 m"));
        }
        if !ok(self.separation_m, 0.0, 100.0) {
            return Err((
                "separation_m",
                self.separation_m,
                "a separation of 0 to 100 m",
            ));
        }
        if !ok(self.fire_resistant, 0.0, 1.0) {
            return Err((
                "fire_resistant",
                self.fire_resistant,
                "a fraction of 0 to 1",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HOMES: Hamada = Hamada {
        side_m: 10.0,
        separation_m: 3.0,
        fire_resistant: 0.0,
    };

    #[test]
    fn calm_wooden_town_matches_the_hand_value() {
        // t = (3 + 3.75 + 24 / 25) / 1.5 = 5.14 min: 13 m / 5.14 min = 2.53 m/min downwind.
        let t = HOMES.pitch_time_min(Heading::Downwind, 0.0);
        assert!((t - 7.71 / 1.5).abs() < 1e-3, "{t}");
        let r = HOMES.ros_mps(Heading::Downwind, 0.0) * 60.0;
        assert!((r - 13.0 / (7.71 / 1.5)).abs() < 1e-3, "{r}");
    }

    #[test]
    fn wind_speeds_the_head_and_barely_the_back() {
        let head0 = HOMES.ros_mps(Heading::Downwind, 0.0);
        let head10 = HOMES.ros_mps(Heading::Downwind, 10.0);
        let back10 = HOMES.ros_mps(Heading::Upwind, 10.0);
        let side10 = HOMES.ros_mps(Heading::Sideways, 10.0);
        // Downwind at 10 m/s: (3 + 3.75 + 24/50) / (1.5 * 2.7) = 1.785 min a pitch.
        assert!((head10 * 60.0 - 13.0 / (7.23 / 4.05)).abs() < 1e-3);
        assert!(head10 > 2.5 * head0);
        assert!(head10 > side10 && side10 > back10 && back10 > 0.0);
    }

    #[test]
    fn fire_resistant_buildings_and_wider_gaps_slow_the_spread() {
        let resistant = Hamada {
            fire_resistant: 0.6,
            ..HOMES
        };
        let sparse = Hamada {
            separation_m: 20.0,
            ..HOMES
        };
        for h in [Heading::Downwind, Heading::Sideways, Heading::Upwind] {
            let base = HOMES.pitch_time_min(h, 5.0);
            assert!(resistant.pitch_time_min(h, 5.0) > base);
            assert!(sparse.pitch_time_min(h, 5.0) > base);
        }
    }

    #[test]
    fn out_of_range_descriptions_are_refused_with_the_field() {
        assert!(HOMES.check().is_ok());
        let bad = Hamada {
            fire_resistant: 1.5,
            ..HOMES
        };
        assert_eq!(bad.check().unwrap_err().0, "fire_resistant");
        let bad = Hamada {
            side_m: f32::NAN,
            ..HOMES
        };
        assert_eq!(bad.check().unwrap_err().0, "side_m");
    }
}
