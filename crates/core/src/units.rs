//! Unit conversions to SI, each defined once with its source. A constant `A_PER_B` is the number
//! of A in one B: multiply a value in B by it to get A (`5.0 * MPS_PER_MPH` is 5 mph in m/s).
//!
//! Exact values are those of the international yard and pound agreement (1959: 1 ft = 0.3048 m,
//! 1 lb = 0.45359237 kg), the US survey foot (1200/3937 m, Mendenhall Order 1893), the
//! international nautical mile (1852 m, 1929) and the International Table BTU
//! (1055.05585262 J, 5th International Conference on the Properties of Steam, 1956), as in
//! NIST Special Publication 811 (2008), appendix B.

/// Metres in one international foot (exact, 1959).
pub const M_PER_FT: f64 = 0.3048;
/// Metres in one US survey foot, 1200/3937 m (exact; GeoTIFF unit 9003, PROJ `us-ft`).
pub const M_PER_US_FT: f64 = 1200.0 / 3937.0;
/// Metres in one international nautical mile (exact).
pub const M_PER_NMI: f64 = 1852.0;
/// Kilograms in one avoirdupois pound (exact, 1959).
pub const KG_PER_LB: f64 = 0.453_592_37;
/// Metres per second in one mile per hour: 1609.344 m / 3600 s (exact).
pub const MPS_PER_MPH: f64 = 0.447_04;
/// Metres per second in one knot: 1852 m / 3600 s (exact; 0.514444...).
pub const MPS_PER_KT: f64 = M_PER_NMI / 3600.0;
/// Metres per second in one kilometre per hour: 1000 m / 3600 s (exact).
pub const MPS_PER_KMH: f64 = 1.0 / 3.6;
/// kg/m^2 in one US short ton per acre: 907.18474 kg / 4046.8564224 m^2 (exact).
pub const KG_M2_PER_TON_ACRE: f64 = 907.184_74 / 4_046.856_422_4;
/// kg/m^2 in one lb/ft^2: 0.45359237 kg / 0.09290304 m^2 (exact).
pub const KG_M2_PER_LB_FT2: f64 = 0.453_592_37 / 0.092_903_04;
/// kg/m^3 in one lb/ft^3: 0.45359237 kg / 0.028316846592 m^3 (exact; 16.0185).
pub const KG_M3_PER_LB_FT3: f64 = 0.453_592_37 / 0.028_316_846_592;
/// J/kg in one BTU (International Table) per lb: 1055.05585262 J / 0.45359237 kg (exact).
pub const J_KG_PER_BTU_LB: f64 = 1_055.055_852_62 / 0.453_592_37;
/// kg/m^2 of water in one coverage level (GPC, US gallons per 100 ft^2): 0.4075 L/m^2, the
/// value the US Forest Service's drop tests use (1 L/m^2 of water = 1 kg/m^2).
pub const KG_M2_PER_GPC: f64 = 0.4075;

/// 10-m over 20-ft (6.1 m) open wind speed, the convention of the weather streams' 20-ft winds
/// (both heights above the vegetation): Turner & Lawson (1978), "Weather in the Canadian Forest
/// Fire Danger Rating System", Canadian Forestry Service BC-X-177. A convention between two
/// measuring heights, not an exact unit: it lives here so that one value is used everywhere.
pub const U10_OVER_U20FT: f64 = 1.15;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_units_agree_with_their_published_values() {
        // NIST SP 811 appendix B.8 / B.9 (rounded there to 7 digits).
        assert!((MPS_PER_KT - 0.514_444_4).abs() < 1e-7);
        assert!((KG_M2_PER_LB_FT2 - 4.882_428).abs() < 1e-6);
        assert!((KG_M3_PER_LB_FT3 - 16.018_46).abs() < 1e-5);
        assert!((J_KG_PER_BTU_LB - 2_326.0).abs() < 1e-9);
        assert!((KG_M2_PER_TON_ACRE - 0.224_170_2).abs() < 1e-7);
        assert!((M_PER_US_FT - 0.304_800_6).abs() < 1e-7);
    }
}
