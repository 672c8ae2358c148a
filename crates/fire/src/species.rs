//! Tree species of BehavePlus's torching-tree spotting model (Albini 1979), with the constants
//! of their flame height and duration.

use serde::{Deserialize, Serialize};

/// Tree species of BehavePlus's torching-tree spotting model (Albini 1979, Table 1 and 2 as
/// coded in firelab/behave `src/behave/spot.cpp`, `Spot::initializeMembers`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
#[allow(missing_docs)] // reason: the variants are the species' common names
pub enum TreeSpecies {
    EngelmannSpruce,
    #[default]
    DouglasFir,
    SubalpineFir,
    WesternHemlock,
    PonderosaPine,
    LodgepolePine,
    WesternWhitePine,
    GrandFir,
    BalsamFir,
    SlashPine,
    LongleafPine,
    PondPine,
    ShortleafPine,
    LoblollyPine,
}

impl TreeSpecies {
    /// Steady flame height of one torching tree, z_F = a DBH^b (ft, DBH in inches).
    pub(crate) fn flame_height_coeffs(self) -> (f64, f64) {
        use TreeSpecies::*;
        match self {
            EngelmannSpruce | DouglasFir | SubalpineFir | WesternHemlock => (15.7, 0.451),
            PonderosaPine | LodgepolePine | WesternWhitePine => (12.9, 0.453),
            GrandFir | BalsamFir => (16.5, 0.515),
            SlashPine | LongleafPine | PondPine | ShortleafPine | LoblollyPine => (2.71, 1.0),
        }
    }

    /// Steady flame duration of one torching tree, t_F = a DBH^b (min, DBH in inches).
    pub(crate) fn flame_duration_coeffs(self) -> (f64, f64) {
        use TreeSpecies::*;
        match self {
            EngelmannSpruce | PonderosaPine | LodgepolePine => (12.6, -0.256),
            DouglasFir | SubalpineFir | WesternWhitePine | GrandFir | BalsamFir => (10.7, -0.278),
            WesternHemlock => (6.30, -0.249),
            SlashPine | LongleafPine => (11.9, -0.389),
            PondPine | ShortleafPine => (7.91, -0.344),
            LoblollyPine => (13.5, -0.544),
        }
    }
}
