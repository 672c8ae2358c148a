//! How a cell burnt: surface, passive or active crown fire, or buildings (FlamMap's and
//! FARSITE's fire type, with structures).

/// How a cell burnt, decided when it ignited (FlamMap's and FARSITE's fire type).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[repr(u8)]
pub enum FireType {
    /// Never ignited.
    #[default]
    None = 0,
    /// A surface fire: the surface fuel burns, the canopy (if any) does not.
    Surface = 1,
    /// A passive crown fire: single trees or groups torch, the crown fire is not self-sustained.
    Passive = 2,
    /// An active crown fire: the canopy burns as a continuous front. A hand-set crown fuel bed
    /// (no canopy description, the crown bed the model is calibrated on) burns this way.
    Active = 3,
    /// Buildings burning building to building (Hamada's law, [`crate::hamada`]).
    Structure = 4,
}

impl FireType {
    /// The fire type stored as byte `b`.
    #[inline(always)]
    pub fn from_u8(b: u8) -> Self {
        match b {
            1 => FireType::Surface,
            2 => FireType::Passive,
            3 => FireType::Active,
            4 => FireType::Structure,
            _ => FireType::None,
        }
    }

    /// True for passive and active crown fire (the cells that loft embers).
    pub fn is_crown(self) -> bool {
        matches!(self, FireType::Passive | FireType::Active)
    }
}
