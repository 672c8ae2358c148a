//! Per-cell energy kernels of paper eq 5: heating under radiation with evaporation held at T_ev,
//! cooling by eqs 6-7 when no radiation arrives, fuel consumption, and water from drops.
//!
//! Heat fluxes are per unit ground area (W/m^2); rho is the dry load (kg/m^2), so the bed's heat
//! capacity is rho (C_s + H_mu C_l) J/(m^2 K). Within one call the flux is constant, so every
//! phase (sensible heating, evaporation, heating to ignition) is integrated exactly and the
//! moment of ignition is found inside the step, not rounded to its end.

use crate::params::Params;

/// Result of heating an unburnt cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heated {
    /// New temperature, K.
    pub temp_k: f32,
    /// New moisture, kg/kg.
    pub moisture: f32,
    /// Seconds into the interval at which T reached T_ig, if it did.
    pub ignited_after_s: Option<f32>,
}

/// Heat a cell at flux `q_w_m2` for `dur_s` (eq 5 with p_r > 0: no loss term). Water is heated
/// with the fuel to T_ev, then T is held at T_ev while `rho dH/dt L_ev` takes all the flux, then the
/// dry fuel heats to T_ig. Requires `moisture > 0 => temp_k <= T_ev`.
pub fn heat(p: &Params, temp_k: f32, moisture: f32, rho: f32, q_w_m2: f32, dur_s: f32) -> Heated {
    debug_assert!(q_w_m2 > 0.0 && dur_s >= 0.0 && rho > 0.0);
    let (mut t, mut h, mut left) = (temp_k, moisture, dur_s);
    let done = |t, h| Heated {
        temp_k: t,
        moisture: h,
        ignited_after_s: None,
    };
    if h > 0.0 {
        if t < p.t_evap_k {
            let c = rho * (p.c_fuel_j_kg_k + h * p.c_water_j_kg_k);
            let need = c * (p.t_evap_k - t) / q_w_m2;
            if need >= left {
                return done(t + q_w_m2 * left / c, h);
            }
            left -= need;
            t = p.t_evap_k;
        }
        let need = rho * h * p.l_evap_j_kg / q_w_m2;
        if need >= left {
            return done(t, h - q_w_m2 * left / (rho * p.l_evap_j_kg));
        }
        left -= need;
        h = 0.0;
    }
    let c = rho * p.c_fuel_j_kg_k;
    let need = c * (p.t_ignition_k - t).max(0.0) / q_w_m2;
    if need >= left {
        return done(t + q_w_m2 * left / c, h);
    }
    Heated {
        temp_k: p.t_ignition_k,
        moisture: 0.0,
        ignited_after_s: Some(dur_s - left + need),
    }
}

/// Cool for `dur_s` with no radiation received: `C dT/dt = h (T_a - T)` (eq 5 first term) solved
/// exactly, `h` the loss coefficient of eq 6 or 7 (W/(m^2 K)), `c_j_m2_k` the bed's heat capacity.
#[inline]
pub fn cool(p: &Params, temp_k: f32, h_w_m2_k: f32, c_j_m2_k: f32, dur_s: f32) -> f32 {
    p.t_ambient_k + (temp_k - p.t_ambient_k) * (-h_w_m2_k * dur_s / c_j_m2_k).exp()
}

/// Outcome of water landing on fuel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wetted {
    /// New temperature, K.
    pub temp_k: f32,
    /// New moisture, kg/kg.
    pub moisture: f32,
    /// Water flashed to steam, kg/m^2.
    pub evaporated_kg_m2: f32,
}

/// Water `w_kg_m2` at T_a lands on fuel at `temp_k` (energy conserved, no loss): the fuel's heat
/// above T_ev warms the water to T_ev and evaporates what it can; what is left stays as moisture
/// with the bed held at T_ev. On fuel at or below T_ev the water simply mixes in.
pub fn wet(p: &Params, temp_k: f32, moisture: f32, rho: f32, w_kg_m2: f32) -> Wetted {
    let cw = p.c_water_j_kg_k;
    let mix =
        |c_fuel: f32, t: f32| (c_fuel * t + w_kg_m2 * cw * p.t_ambient_k) / (c_fuel + w_kg_m2 * cw);
    if temp_k <= p.t_evap_k || moisture > 0.0 {
        let c = rho * (p.c_fuel_j_kg_k + moisture * cw);
        return Wetted {
            temp_k: mix(c, temp_k),
            moisture: moisture + w_kg_m2 / rho,
            evaporated_kg_m2: 0.0,
        };
    }
    let c = rho * p.c_fuel_j_kg_k;
    let above = c * (temp_k - p.t_evap_k);
    let warm = w_kg_m2 * cw * (p.t_evap_k - p.t_ambient_k);
    if above <= warm {
        return Wetted {
            temp_k: mix(c, temp_k),
            moisture: w_kg_m2 / rho,
            evaporated_kg_m2: 0.0,
        };
    }
    let spare = above - warm;
    let ev = (spare / p.l_evap_j_kg).min(w_kg_m2);
    if ev < w_kg_m2 {
        Wetted {
            temp_k: p.t_evap_k,
            moisture: (w_kg_m2 - ev) / rho,
            evaporated_kg_m2: ev,
        }
    } else {
        let t = p.t_evap_k + (spare - ev * p.l_evap_j_kg) / c;
        Wetted {
            temp_k: t,
            moisture: 0.0,
            evaporated_kg_m2: ev,
        }
    }
}

/// Result of burning for an interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Burnt {
    /// New load, kg/m^2.
    pub load_kg_m2: f32,
    /// Fuel consumed, kg/m^2.
    pub consumed_kg_m2: f32,
    /// Seconds into the interval at which the load reached rho_ext, if it did.
    pub out_after_s: Option<f32>,
}

/// Consume fuel for `dur_s` by `d rho/dt = -k rho` (eq 5, k = phi_rho phi_wt A e^(-E/(R T_c)))
/// down to `rho_ext`.
pub fn burn(rho: f32, rho_ext: f32, k_per_s: f32, dur_s: f32) -> Burnt {
    let next = rho * (-k_per_s * dur_s).exp();
    if next > rho_ext {
        Burnt {
            load_kg_m2: next,
            consumed_kg_m2: rho - next,
            out_after_s: None,
        }
    } else {
        let t_out = (rho / rho_ext).max(1.0).ln() / k_per_s;
        Burnt {
            load_kg_m2: rho_ext,
            consumed_kg_m2: rho - rho_ext,
            out_after_s: Some(t_out.min(dur_s)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p() -> Params {
        Params::default()
    }

    // Hand-computed energy bookkeeping of one cell: rho = 2 kg/m^2, H = 0.1, q = 50 kW/m^2.
    //  1. to T_ev:  2 (1700 + 0.1*4186) * 75 / 50e3 = 6.356 s  (C = 4237.2 J/(m^2 K))
    //  2. boil off: 2 * 0.1 * 2.257e6 / 50e3       = 9.028 s
    //  3. to T_ig:  2 * 1700 * 225 / 50e3          = 15.300 s
    //  total 30.684 s, equal to Q_ig / q of eq 14 (1,534,190 J/m^2 / 50e3 W/m^2).
    #[test]
    fn one_cell_heats_boils_and_ignites_at_the_hand_computed_times() {
        let p = p();
        let r = heat(&p, 298.15, 0.1, 2.0, 50e3, 6.0);
        assert!((r.temp_k - (298.15 + 50e3 * 6.0 / 4237.2)).abs() < 1e-3 && r.moisture == 0.1);
        let r = heat(&p, 298.15, 0.1, 2.0, 50e3, 10.0);
        assert_eq!(r.temp_k, p.t_evap_k);
        let boiled = 50e3 * (10.0 - 6.3559) / (2.0 * 2.257e6);
        assert!((r.moisture - (0.1 - boiled)).abs() < 1e-5, "{}", r.moisture);
        let r = heat(&p, 298.15, 0.1, 2.0, 50e3, 40.0);
        let t = r.ignited_after_s.unwrap();
        assert!((t - 30.684).abs() < 2e-3, "ignition at {t}");
        assert!((t - p.q_ignition_j_m2(2.0, 0.1) / 50e3).abs() < 2e-3);
    }

    #[test]
    fn heating_in_pieces_equals_heating_at_once() {
        let p = p();
        let mut s = (298.15, 0.3);
        let mut ign = None;
        for n in 0..100 {
            let r = heat(&p, s.0, s.1, 1.5, 30e3, 1.0);
            s = (r.temp_k, r.moisture);
            if let Some(t) = r.ignited_after_s {
                ign = Some(n as f32 + t);
                break;
            }
        }
        let whole = heat(&p, 298.15, 0.3, 1.5, 30e3, 200.0)
            .ignited_after_s
            .unwrap();
        assert!((ign.unwrap() - whole).abs() < 0.01, "{ign:?} vs {whole}");
    }

    #[test]
    fn cooling_decays_exponentially_toward_ambient() {
        let p = p();
        let t = cool(&p, 398.15, 330.0, 3400.0, 3400.0 / 330.0);
        assert!((t - (298.15 + 100.0 / std::f32::consts::E)).abs() < 1e-3);
    }

    // Water on burning fuel: rho = 2, T = T_c = 1398.15 K.
    // Heat above T_ev: 2*1700*1025 = 3,485,000 J/m^2; warming 1 kg of water to T_ev takes
    // 4186*75 = 313,950 J, boiling it 2,257,000 J.
    #[test]
    fn light_water_flashes_off_and_leaves_the_fuel_hot() {
        let p = p();
        let w = wet(&p, p.t_flame_k, 0.0, 2.0, 0.5);
        assert_eq!(w.moisture, 0.0);
        assert_eq!(w.evaporated_kg_m2, 0.5);
        let want = p.t_evap_k + (3_485_000.0 - 0.5 * (313_950.0 + 2_257_000.0)) / 3400.0;
        assert!((w.temp_k - want).abs() < 0.05, "{} vs {want}", w.temp_k);
        assert!(w.temp_k > p.t_ignition_k);
    }

    #[test]
    fn heavy_water_is_only_partly_boiled_and_holds_the_bed_at_t_ev() {
        let p = p();
        let w = wet(&p, p.t_flame_k, 0.0, 2.0, 2.0);
        let ev = (3_485_000.0 - 2.0 * 313_950.0) / 2.257e6;
        assert!((w.evaporated_kg_m2 - ev).abs() < 1e-4);
        assert_eq!(w.temp_k, p.t_evap_k);
        assert!((w.moisture - (2.0 - ev) / 2.0).abs() < 1e-5);
    }

    #[test]
    fn water_on_cold_fuel_mixes_and_conserves_energy() {
        let p = p();
        let w = wet(&p, 350.0, 0.1, 2.0, 1.0);
        let c0 = 2.0 * (1700.0 + 0.1 * 4186.0);
        let e0 = c0 * (350.0 - 298.15);
        let e1 = (c0 + 4186.0) * (w.temp_k - 298.15);
        assert!((e0 - e1).abs() < 0.5);
        assert!((w.moisture - 0.6).abs() < 1e-6);
    }

    #[test]
    fn burning_stops_at_the_residual_load_at_the_eq9_time() {
        let r = burn(2.0, 0.2, 0.0384, 100.0);
        assert_eq!(r.load_kg_m2, 0.2);
        assert!((r.consumed_kg_m2 - 1.8).abs() < 1e-6);
        assert!((r.out_after_s.unwrap() - (10f32).ln() / 0.0384).abs() < 1e-3);
        let r = burn(2.0, 0.2, 0.0384, 10.0);
        assert!(r.out_after_s.is_none() && (r.load_kg_m2 - 2.0 * (-0.384f32).exp()).abs() < 1e-6);
    }
}
