//! U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), the seven layers below 86 km geometric.
//!
//! Temperature is piecewise linear in geopotential height H = r0 z / (r0 + z) with
//! r0 = 6 356 766 m; pressure follows the hydrostatic equation layer by layer (the isothermal
//! layers exponentially); density is the ideal-gas p M / (R T). Constants are the workspace's
//! (`airattack_core::consts`): g0, M_air, R, T_std, p_std. The 1976 standard uses
//! R* = 8.31432 J/(mol K); the CODATA value here differs by 1.7e-5, far inside any check.

use airattack_core::consts::{G0, M_AIR, P_STD, R_GAS, T_STD};

/// Effective Earth radius for geopotential height, m (US 1976).
const R0_M: f64 = 6_356_766.0;
/// Ratio of specific heats of air.
const GAMMA_AIR: f64 = 1.4;

/// Layer bases (geopotential m) and lapse rates (K/m) of US 1976 up to 84.852 km.
const LAYERS: [(f64, f64); 7] = [
    (0.0, -0.0065),
    (11_000.0, 0.0),
    (20_000.0, 0.001),
    (32_000.0, 0.0028),
    (47_000.0, 0.0),
    (51_000.0, -0.0028),
    (71_000.0, -0.002),
];
/// Top of the modelled range, geopotential m.
const H_TOP_M: f64 = 84_852.0;

/// Air properties at one altitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AirState {
    /// Temperature, K.
    pub temperature_k: f64,
    /// Pressure, Pa.
    pub pressure_pa: f64,
    /// Density, kg/m^3.
    pub density_kgpm3: f64,
    /// Speed of sound, m/s.
    pub sound_speed_mps: f64,
}

/// Geopotential height (m) of a geometric altitude (m).
#[inline]
pub fn geopotential_m(z_m: f64) -> f64 {
    R0_M * z_m / (R0_M + z_m)
}

/// Layer base temperatures and pressures, computed once from the sea-level values.
fn layer_bases() -> [(f64, f64); 7] {
    let mut out = [(T_STD, P_STD); 7];
    let k = G0 * M_AIR / R_GAS;
    for i in 1..7 {
        let (h0, l) = LAYERS[i - 1];
        let (t0, p0) = out[i - 1];
        let dh = LAYERS[i].0 - h0;
        let t1 = t0 + l * dh;
        let p1 = if l == 0.0 {
            p0 * (-k * dh / t0).exp()
        } else {
            p0 * (t1 / t0).powf(-k / l)
        };
        out[i] = (t1, p1);
    }
    out
}

/// US 1976 standard atmosphere at geometric altitude `z_m` above mean sea level, clamped to
/// [-5 km, 86 km] (the model's range; below sea level the first layer is extended).
/// (Inlined: a caller that needs only the density drops the rest.)
#[inline]
pub fn isa(z_m: f64) -> AirState {
    // Sea-level fast path for the troposphere, which is where aircraft fly: no table needed.
    let h = geopotential_m(z_m.clamp(-5000.0, 86_000.0)).min(H_TOP_M);
    let k = G0 * M_AIR / R_GAS;
    let (t, p) = if h < LAYERS[1].0 {
        let t = T_STD + LAYERS[0].1 * h;
        (t, P_STD * (t / T_STD).powf(-k / LAYERS[0].1))
    } else {
        let bases = layer_bases();
        let i = LAYERS.iter().rposition(|&(hb, _)| h >= hb).unwrap_or(0);
        let (hb, l) = LAYERS[i];
        let (tb, pb) = bases[i];
        let t = tb + l * (h - hb);
        let p = if l == 0.0 {
            pb * (-k * (h - hb) / tb).exp()
        } else {
            pb * (t / tb).powf(-k / l)
        };
        (t, p)
    };
    AirState {
        temperature_k: t,
        pressure_pa: p,
        density_kgpm3: p * M_AIR / (R_GAS * t),
        sound_speed_mps: (GAMMA_AIR * R_GAS * t / M_AIR).sqrt(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sea_level_values_are_the_standard_ones() {
        let a = isa(0.0);
        assert!((a.temperature_k - 288.15).abs() < 1e-12);
        assert!((a.pressure_pa - 101_325.0).abs() < 1e-9);
        assert!(
            (a.density_kgpm3 - 1.2250).abs() < 1e-4,
            "{}",
            a.density_kgpm3
        );
        assert!(
            (a.sound_speed_mps - 340.294).abs() < 1e-2,
            "{}",
            a.sound_speed_mps
        );
    }

    #[test]
    fn tabulated_altitudes_match_us1976_to_table_precision() {
        // US 1976 tables (geometric altitude): z, T, p, rho.
        let rows = [
            (5_000.0, 255.676, 5.4048e4, 7.3643e-1),
            (11_000.0, 216.774, 2.2700e4, 3.6480e-1),
            (20_000.0, 216.650, 5.5293e3, 8.8910e-2),
            (30_000.0, 226.509, 1.1970e3, 1.8410e-2),
        ];
        for (z, t, p, rho) in rows {
            let a = isa(z);
            assert!(
                (a.temperature_k - t).abs() < 2e-3,
                "T at {z}: {}",
                a.temperature_k
            );
            assert!(
                ((a.pressure_pa - p) / p).abs() < 2e-4,
                "p at {z}: {}",
                a.pressure_pa
            );
            assert!(((a.density_kgpm3 - rho) / rho).abs() < 2e-4, "rho at {z}");
        }
    }

    #[test]
    fn pressure_falls_monotonically_and_layers_join_continuously() {
        let mut last = f64::INFINITY;
        for i in 0..860 {
            let p = isa(i as f64 * 100.0).pressure_pa;
            assert!(p < last);
            last = p;
        }
        for &(hb, _) in &LAYERS[1..] {
            // Geometric altitude of the layer base, then either side of it.
            let z = R0_M * hb / (R0_M - hb);
            let (a, b) = (isa(z - 1e-6), isa(z + 1e-6));
            assert!((a.temperature_k - b.temperature_k).abs() < 1e-6);
            assert!(((a.pressure_pa - b.pressure_pa) / a.pressure_pa).abs() < 1e-8);
        }
    }
}
