//! Embers in flight and the spot fires they start: the records the spotting stage
//! ([`crate::spotting`]) keeps in the state.

/// A spot fire: where and when an ember started a new fire, and where it came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotFire {
    /// Ignition time (the ember's landing time), s.
    pub t_s: f64,
    /// Landing point, east of the south-west corner, m.
    pub x_m: f32,
    /// Landing point, north of the south-west corner, m.
    pub y_m: f32,
    /// Interior cell (column, row) that launched the ember.
    pub source: (usize, usize),
    /// Straight-line distance from the source cell's centre to the landing point, m.
    pub distance_m: f32,
}

/// An ember in flight (launched, not yet landed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ember {
    /// Landing time, s.
    pub land_t_s: f64,
    /// Landing point, east, m.
    pub x_m: f32,
    /// Landing point, north, m.
    pub y_m: f32,
    /// Source cell (column, row).
    pub source: (usize, usize),
    /// Distance flown, m.
    pub distance_m: f32,
    /// The ember's random-stream key (its ignition draw uses it).
    pub key: u64,
}
