//! Fire behaviour fuel models and canopy layers -> the fire model's fuel bed (rho, h_t, H_mu, q).
//!
//! # Tables
//! Surface fuel models are tabulated as their authors published them, in their units:
//! - Scott & Burgan (2005), "Standard Fire Behavior Fuel Models: A Comprehensive Set for Use with
//!   Rothermel's Surface Fire Spread Model", USDA FS RMRS-GTR-153, Table 7 (the 40 models, codes
//!   101-204): loads in US tons/acre, fuel-bed depth in feet, heat content in BTU/lb, dead fuel
//!   moisture of extinction in percent. Transcribed from BehavePlus/Behave
//!   (`firelab/behave`, `src/behave/fuelModels.cpp`, public domain), which states these values
//!   in tons/acre (the `*f` factors) as the paper does.
//! - Anderson (1982), "Aids to Determining Fuel Models for Estimating Fire Behavior", USDA FS
//!   GTR INT-122 (the 13 models): loads in lb/ft^2 as BehavePlus stores them (its conversion of
//!   Anderson's tons/acre), depth in feet, 8000 BTU/lb.
//! - Non-burnable codes 91-99 (NB1 urban, NB2 snow/ice, NB3 agriculture, NB8 water, NB9 bare;
//!   94-97 reserved, Scott & Burgan 2005 p. 8) and LANDFIRE's 256 (structures, Tubbs README).
//!
//! # Mapping to the fire model (DESIGN.md 4.1, `airattack_fire::FuelBed`)
//! - rho (dry load, kg/m^2) = surface load (1-h + 10-h + 100-h + live herbaceous + live woody)
//!   plus the canopy fuel load CFL = CBD x (CH - CBH) where a canopy is present (CC > 0, CBD > 0,
//!   CH > CBH): Scott & Reinhardt (2001), "Assessing crown fire potential by linking models of
//!   surface and crown fire behavior", USDA FS RMRS-RP-29, eq 3 (available canopy fuel = bulk
//!   density x canopy depth).
//! - h_t (fuel-bed thickness, the fire model's "mean tree height") = CH where a canopy is present
//!   (the bed then spans ground to crown top), else the surface fuel-bed depth.
//! - H_mu = mass-weighted moisture: sum(w_i M_i) / sum(w_i) over the dead classes (1-h, 10-h,
//!   100-h from the weather or the defaults), the herbaceous load (split into cured and live for
//!   dynamic models by the Scott & Burgan 2005 transfer, p. 9, as coded in Behave's
//!   `SurfaceFuelbedIntermediates::dynamicLoadTransfer`: all cured below 30 % herb moisture,
//!   fraction cured 1.333 - 1.11 M between 30 % and 120 %, none above; cured herb takes the 1-h
//!   moisture), live woody, and the canopy at the foliar moisture.
//! - q = mass-weighted heat of combustion: the model's heat content (8000 BTU/lb = 18.608 MJ/kg;
//!   9000 for GR6) for surface fuel, 18 000 kJ/kg for canopy fuel (Forestry Canada Fire Danger
//!   Group 1992, "Development and structure of the Canadian Forest Fire Behavior Prediction
//!   System", ST-X-3, the H of Byram's intensity, eq 69).
//!
//! # Surface fuel beds: fitted to Rothermel
//! The fire model (a crown-fire radiation CA) was calibrated on crown fuel beds. Taken at its
//! fuel-bed depth (0.06-1.8 m), a surface bed radiates from a flame face so low that eq 14 gives
//! it 0.1-3 m/min at a 15 m/s 10-m wind, against Rothermel's 10-60 m/min; and eq 16's
//! `exp(k_w V)` grows far more slowly with wind than Rothermel's `1 + phi_w`. So every burnable
//! cell without canopy fuel is fitted ([`surface_calibration`], with `airattack_fire::BedWind::Rothermel` as its wind law):
//! - [`rothermel`] computes Rothermel's (1972) model with Albini's (1976) revisions exactly as
//!   BehavePlus does (it reproduces BehavePlus's published GS4 test value 8.876216 ch/h to six
//!   digits), from the models' loads, depths, SAVRs (Behave's `fuelModels.cpp`), heat contents
//!   and extinction moistures at the run's reference moistures (the stream's mean dead moisture
//!   over the domain at the first ignition, the spec's live moistures);
//! - h_t is set so that the fire model's own no-wind rate (eqs 10-14 on the run's cell size) is
//!   Rothermel's R_0 (h_t is then the height of the radiating fuel face, 0.1-3.3 m on Tubbs);
//! - the fuel-bed wind of the cell is the speed V with `exp(k_w V) = 1 + phi_w(U_mid)`, U_mid the
//!   midflame wind from the 20-ft wind by Albini & Baughman's (1979) adjustment factor, so the
//!   head rate is Rothermel's at every wind (checked for GR2, GS2, SH5, TU5 and TL3 in
//!   `tests/landscape.rs`).
//!
//! What is not Rothermel's: slope enters by eq 17 (multiplied, not added to phi_w); moisture
//! changes after the fit act through eq 14's heat of ignition only (Rothermel's damping is
//! stronger); the flank shape follows Alexander's length-to-breadth for V (larger than the
//! 10-m wind over surface beds, so surface fires are more elongated at low wind); canopy cells
//! keep the crown fuel bed (no crown-fire initiation test).

pub use airattack_core::units::{
    J_KG_PER_BTU_LB, KG_M2_PER_LB_FT2, KG_M2_PER_TON_ACRE, M_PER_FT, U10_OVER_U20FT,
};
use serde::{Deserialize, Serialize};

/// Heat of combustion of canopy fuel, J/kg (FBP system, ST-X-3).
pub const CANOPY_HEAT_J_KG: f64 = 1.8e7;

/// Which code table a fuel raster uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FuelCodes {
    /// Scott & Burgan (2005) 40 models, codes 91-99 and 101-204 (LANDFIRE FBFM40).
    #[default]
    Sb40,
    /// Anderson (1982) 13 models, codes 1-13 and 91-99 (LANDFIRE FBFM13).
    Anderson13,
}

/// A surface fuel model in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceModel {
    /// Code as in the raster.
    pub code: i32,
    /// Short name (`GR2`, `FM10`, or `custom`).
    pub name: String,
    /// Dead 1-h load, kg/m^2.
    pub load_1h_kg_m2: f64,
    /// Dead 10-h load, kg/m^2.
    pub load_10h_kg_m2: f64,
    /// Dead 100-h load, kg/m^2.
    pub load_100h_kg_m2: f64,
    /// Live herbaceous load, kg/m^2.
    pub load_herb_kg_m2: f64,
    /// Live woody load, kg/m^2.
    pub load_woody_kg_m2: f64,
    /// Fuel-bed depth, m.
    pub depth_m: f64,
    /// Heat content, J/kg.
    pub heat_j_kg: f64,
    /// Dynamic model (herbaceous load transfers to dead as it cures).
    pub dynamic: bool,
    /// Dead fuel moisture of extinction, fraction (Rothermel's M_x; the fire model itself has
    /// no extinction moisture).
    pub dead_extinction: f64,
    /// Surface-area-to-volume ratio of the 1-h class, 1/m.
    pub savr_1h_per_m: f64,
    /// Surface-area-to-volume ratio of the live (and cured) herbaceous class, 1/m.
    pub savr_herb_per_m: f64,
    /// Surface-area-to-volume ratio of the live woody class, 1/m.
    pub savr_woody_per_m: f64,
}

/// Metres^-1 per foot^-1.
pub const PER_M_PER_PER_FT: f64 = 1.0 / M_PER_FT;
/// Default 1-h, herbaceous and woody SAVR for a custom model, 1/ft (BehavePlus's defaults).
const DEFAULT_SAVR_PER_FT: [f64; 3] = [2000.0, 1800.0, 1600.0];

/// What a code means.
#[derive(Clone, Debug, PartialEq)]
pub enum FuelClass {
    /// A burnable surface fuel model.
    Burnable(SurfaceModel),
    /// Non-burnable ground, with the reason.
    NonBurnable(&'static str),
    /// Buildings burning building to building (Hamada's law), with the combustible mass per
    /// unit of ground, kg/m^2.
    Structure(airattack_fire::hamada::Hamada, f64),
}

/// LANDFIRE's built-up codes: NB1 urban or suburban development (91) and structures (256).
pub const URBAN_CODES: [i32; 2] = [91, 256];

/// A row of the Scott & Burgan table: code, name, 1-h, 10-h, 100-h, live herb, live woody loads
/// (t/ac), depth (ft), dead extinction moisture (%), heat content (BTU/lb), dynamic, and the
/// surface-area-to-volume ratios of the 1-h, live herbaceous and live woody classes (1/ft;
/// 10-h and 100-h are 109 and 30 1/ft in every model).
type Sb40Row = (i32, &'static str, [f64; 5], f64, f64, f64, bool, [f64; 3]);

/// Scott & Burgan (2005) Table 7 (see [`Sb40Row`] for the columns).
#[rustfmt::skip]
const SB40: [Sb40Row; 40] = [
    (101, "GR1", [0.10, 0.0, 0.0, 0.30, 0.0], 0.4, 15.0, 8000.0, true, [2200.0, 2000.0, 1500.0]),
    (102, "GR2", [0.10, 0.0, 0.0, 1.00, 0.0], 1.0, 15.0, 8000.0, true, [2000.0, 1800.0, 1500.0]),
    (103, "GR3", [0.10, 0.40, 0.0, 1.50, 0.0], 2.0, 30.0, 8000.0, true, [1500.0, 1300.0, 1500.0]),
    (104, "GR4", [0.25, 0.0, 0.0, 1.90, 0.0], 2.0, 15.0, 8000.0, true, [2000.0, 1800.0, 1500.0]),
    (105, "GR5", [0.40, 0.0, 0.0, 2.50, 0.0], 1.5, 40.0, 8000.0, true, [1800.0, 1600.0, 1500.0]),
    (106, "GR6", [0.10, 0.0, 0.0, 3.40, 0.0], 1.5, 40.0, 9000.0, true, [2200.0, 2000.0, 1500.0]),
    (107, "GR7", [1.00, 0.0, 0.0, 5.40, 0.0], 3.0, 15.0, 8000.0, true, [2000.0, 1800.0, 1500.0]),
    (108, "GR8", [0.50, 1.00, 0.0, 7.30, 0.0], 4.0, 30.0, 8000.0, true, [1500.0, 1300.0, 1500.0]),
    (109, "GR9", [1.00, 1.00, 0.0, 9.00, 0.0], 5.0, 40.0, 8000.0, true, [1800.0, 1600.0, 1500.0]),
    (121, "GS1", [0.20, 0.0, 0.0, 0.50, 0.65], 0.9, 15.0, 8000.0, true, [2000.0, 1800.0, 1800.0]),
    (122, "GS2", [0.50, 0.50, 0.0, 0.60, 1.00], 1.5, 15.0, 8000.0, true, [2000.0, 1800.0, 1800.0]),
    (123, "GS3", [0.30, 0.25, 0.0, 1.45, 1.25], 1.8, 40.0, 8000.0, true, [1800.0, 1600.0, 1600.0]),
    (124, "GS4", [1.90, 0.30, 0.10, 3.40, 7.10], 2.1, 40.0, 8000.0, true, [1800.0, 1600.0, 1600.0]),
    (141, "SH1", [0.25, 0.25, 0.0, 0.15, 1.30], 1.0, 15.0, 8000.0, true, [2000.0, 1800.0, 1600.0]),
    (142, "SH2", [1.35, 2.40, 0.75, 0.0, 3.85], 1.0, 15.0, 8000.0, false, [2000.0, 1800.0, 1600.0]),
    (143, "SH3", [0.45, 3.00, 0.0, 0.0, 6.20], 2.4, 40.0, 8000.0, false, [1600.0, 1800.0, 1400.0]),
    (144, "SH4", [0.85, 1.15, 0.20, 0.0, 2.55], 3.0, 30.0, 8000.0, false, [2000.0, 1800.0, 1600.0]),
    (145, "SH5", [3.60, 2.10, 0.0, 0.0, 2.90], 6.0, 15.0, 8000.0, false, [750.0, 1800.0, 1600.0]),
    (146, "SH6", [2.90, 1.45, 0.0, 0.0, 1.40], 2.0, 30.0, 8000.0, false, [750.0, 1800.0, 1600.0]),
    (147, "SH7", [3.50, 5.30, 2.20, 0.0, 3.40], 6.0, 15.0, 8000.0, false, [750.0, 1800.0, 1600.0]),
    (148, "SH8", [2.05, 3.40, 0.85, 0.0, 4.35], 3.0, 40.0, 8000.0, false, [750.0, 1800.0, 1600.0]),
    (149, "SH9", [4.50, 2.45, 0.0, 1.55, 7.00], 4.4, 40.0, 8000.0, true, [750.0, 1800.0, 1500.0]),
    (161, "TU1", [0.20, 0.90, 1.50, 0.20, 0.90], 0.6, 20.0, 8000.0, true, [2000.0, 1800.0, 1600.0]),
    (162, "TU2", [0.95, 1.80, 1.25, 0.0, 0.20], 1.0, 30.0, 8000.0, false, [2000.0, 1800.0, 1600.0]),
    (163, "TU3", [1.10, 0.15, 0.25, 0.65, 1.10], 1.3, 30.0, 8000.0, true, [1800.0, 1600.0, 1400.0]),
    (164, "TU4", [4.50, 0.0, 0.0, 0.0, 2.00], 0.5, 12.0, 8000.0, false, [2300.0, 1800.0, 2000.0]),
    (165, "TU5", [4.00, 4.00, 3.00, 0.0, 3.00], 1.0, 25.0, 8000.0, false, [1500.0, 1800.0, 750.0]),
    (181, "TL1", [1.00, 2.20, 3.60, 0.0, 0.0], 0.2, 30.0, 8000.0, false, [2000.0, 1800.0, 1600.0]),
    (182, "TL2", [1.40, 2.30, 2.20, 0.0, 0.0], 0.2, 25.0, 8000.0, false, [2000.0, 1800.0, 1600.0]),
    (183, "TL3", [0.50, 2.20, 2.80, 0.0, 0.0], 0.3, 20.0, 8000.0, false, [2000.0, 1800.0, 1600.0]),
    (184, "TL4", [0.50, 1.50, 4.20, 0.0, 0.0], 0.4, 25.0, 8000.0, false, [2000.0, 1800.0, 1600.0]),
    (185, "TL5", [1.15, 2.50, 4.40, 0.0, 0.0], 0.6, 25.0, 8000.0, false, [2000.0, 1800.0, 1600.0]),
    (186, "TL6", [2.40, 1.20, 1.20, 0.0, 0.0], 0.3, 25.0, 8000.0, false, [2000.0, 1800.0, 1600.0]),
    (187, "TL7", [0.30, 1.40, 8.10, 0.0, 0.0], 0.4, 25.0, 8000.0, false, [2000.0, 1800.0, 1600.0]),
    (188, "TL8", [5.80, 1.40, 1.10, 0.0, 0.0], 0.3, 35.0, 8000.0, false, [1800.0, 1800.0, 1600.0]),
    (189, "TL9", [6.65, 3.30, 4.15, 0.0, 0.0], 0.6, 35.0, 8000.0, false, [1800.0, 1800.0, 1600.0]),
    (201, "SB1", [1.50, 3.00, 11.00, 0.0, 0.0], 1.0, 25.0, 8000.0, false, [2000.0, 1800.0, 1600.0]),
    (202, "SB2", [4.50, 4.25, 4.00, 0.0, 0.0], 1.0, 25.0, 8000.0, false, [2000.0, 1800.0, 1600.0]),
    (203, "SB3", [5.50, 2.75, 3.00, 0.0, 0.0], 1.2, 25.0, 8000.0, false, [2000.0, 1800.0, 1600.0]),
    (204, "SB4", [5.25, 3.50, 5.25, 0.0, 0.0], 2.7, 25.0, 8000.0, false, [2000.0, 1800.0, 1600.0]),
];

/// Anderson (1982) as stored by BehavePlus: code, name, 1-h, 10-h, 100-h, live herb, live woody
/// (lb/ft^2), depth (ft), dead extinction moisture (%), 1-h SAVR (1/ft; live classes 1500);
/// heat content 8000 BTU/lb; static.
type A13Row = (i32, &'static str, [f64; 5], f64, f64, f64);

/// See [`A13Row`].
#[rustfmt::skip]
const A13: [A13Row; 13] = [
    (1, "FM1", [0.034, 0.0, 0.0, 0.0, 0.0], 1.0, 12.0, 3500.0),
    (2, "FM2", [0.092, 0.046, 0.023, 0.023, 0.0], 1.0, 15.0, 3000.0),
    (3, "FM3", [0.138, 0.0, 0.0, 0.0, 0.0], 2.5, 25.0, 1500.0),
    (4, "FM4", [0.230, 0.184, 0.092, 0.0, 0.230], 6.0, 20.0, 2000.0),
    (5, "FM5", [0.046, 0.023, 0.0, 0.0, 0.092], 2.0, 20.0, 2000.0),
    (6, "FM6", [0.069, 0.115, 0.092, 0.0, 0.0], 2.5, 25.0, 1750.0),
    (7, "FM7", [0.052, 0.086, 0.069, 0.0, 0.017], 2.5, 40.0, 1750.0),
    (8, "FM8", [0.069, 0.046, 0.115, 0.0, 0.0], 0.2, 30.0, 2000.0),
    (9, "FM9", [0.134, 0.019, 0.007, 0.0, 0.0], 0.2, 25.0, 2500.0),
    (10, "FM10", [0.138, 0.092, 0.230, 0.0, 0.092], 1.0, 25.0, 2000.0),
    (11, "FM11", [0.069, 0.207, 0.253, 0.0, 0.0], 1.0, 15.0, 1500.0),
    (12, "FM12", [0.184, 0.644, 0.759, 0.0, 0.0], 2.3, 20.0, 1500.0),
    (13, "FM13", [0.322, 1.058, 1.288, 0.0, 0.0], 3.0, 25.0, 1500.0),
];

/// The meaning of non-burnable codes shared by both tables (Scott & Burgan 2005 p. 8), and
/// LANDFIRE's structure code 256.
fn non_burnable(code: i32) -> Option<&'static str> {
    Some(match code {
        91 => "NB1 urban or suburban development",
        92 => "NB2 snow or ice",
        93 => "NB3 agricultural field",
        94..=97 => "NB4-NB7 reserved non-burnable",
        98 => "NB8 open water",
        99 => "NB9 bare ground",
        256 => "LANDFIRE structure pixel",
        _ => return None,
    })
}

/// What `code` means in `table`; None for a code the table does not define.
pub fn lookup(table: FuelCodes, code: i32) -> Option<FuelClass> {
    if let Some(why) = non_burnable(code) {
        return Some(FuelClass::NonBurnable(why));
    }
    match table {
        FuelCodes::Sb40 => SB40.iter().find(|m| m.0 == code).map(
            |&(code, name, loads, depth_ft, mx, heat, dynamic, savr)| {
                FuelClass::Burnable(SurfaceModel {
                    code,
                    name: name.to_string(),
                    load_1h_kg_m2: loads[0] * KG_M2_PER_TON_ACRE,
                    load_10h_kg_m2: loads[1] * KG_M2_PER_TON_ACRE,
                    load_100h_kg_m2: loads[2] * KG_M2_PER_TON_ACRE,
                    load_herb_kg_m2: loads[3] * KG_M2_PER_TON_ACRE,
                    load_woody_kg_m2: loads[4] * KG_M2_PER_TON_ACRE,
                    depth_m: depth_ft * M_PER_FT,
                    heat_j_kg: heat * J_KG_PER_BTU_LB,
                    dynamic,
                    dead_extinction: mx / 100.0,
                    savr_1h_per_m: savr[0] * PER_M_PER_PER_FT,
                    savr_herb_per_m: savr[1] * PER_M_PER_PER_FT,
                    savr_woody_per_m: savr[2] * PER_M_PER_PER_FT,
                })
            },
        ),
        FuelCodes::Anderson13 => {
            A13.iter()
                .find(|m| m.0 == code)
                .map(|&(code, name, loads, depth_ft, mx, savr)| {
                    FuelClass::Burnable(SurfaceModel {
                        code,
                        name: name.to_string(),
                        load_1h_kg_m2: loads[0] * KG_M2_PER_LB_FT2,
                        load_10h_kg_m2: loads[1] * KG_M2_PER_LB_FT2,
                        load_100h_kg_m2: loads[2] * KG_M2_PER_LB_FT2,
                        load_herb_kg_m2: loads[3] * KG_M2_PER_LB_FT2,
                        load_woody_kg_m2: loads[4] * KG_M2_PER_LB_FT2,
                        depth_m: depth_ft * M_PER_FT,
                        heat_j_kg: 8000.0 * J_KG_PER_BTU_LB,
                        dynamic: false,
                        dead_extinction: mx / 100.0,
                        savr_1h_per_m: savr * PER_M_PER_PER_FT,
                        savr_herb_per_m: 1500.0 * PER_M_PER_PER_FT,
                        savr_woody_per_m: 1500.0 * PER_M_PER_PER_FT,
                    })
                })
        }
    }
}

/// Every code a table defines (burnable models, then 91-99 and 256).
pub fn codes(table: FuelCodes) -> Vec<i32> {
    let mut v: Vec<i32> = match table {
        FuelCodes::Sb40 => SB40.iter().map(|m| m.0).collect(),
        FuelCodes::Anderson13 => A13.iter().map(|m| m.0).collect(),
    };
    v.extend(91..=99);
    v.push(256);
    v
}

/// A user's replacement for one code (`[landscape.fuel_override.CODE]`): either
/// `non_burnable = true`, or surface-model values in SI units replacing those of the standard
/// model (every value is needed for a code the table does not define).
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FuelOverride {
    /// Treat the code as non-burnable.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub non_burnable: bool,
    /// Dead 1-h load, kg/m^2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_1h_kg_m2: Option<f64>,
    /// Dead 10-h load, kg/m^2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_10h_kg_m2: Option<f64>,
    /// Dead 100-h load, kg/m^2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_100h_kg_m2: Option<f64>,
    /// Live herbaceous load, kg/m^2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_herb_kg_m2: Option<f64>,
    /// Live woody load, kg/m^2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_woody_kg_m2: Option<f64>,
    /// Fuel-bed depth, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_m: Option<f64>,
    /// Heat content, J/kg (default 18.608 MJ/kg, 8000 BTU/lb).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heat_j_kg: Option<f64>,
    /// Dynamic herbaceous transfer (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamic: Option<bool>,
    /// Dead fuel moisture of extinction, percent (default 25).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dead_extinction_pct: Option<f64>,
    /// Surface-area-to-volume ratio of the 1-h class, 1/m (default 6562, 2000 1/ft).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub savr_1h_per_m: Option<f64>,
    /// Surface-area-to-volume ratio of the herbaceous class, 1/m (default 5906, 1800 1/ft).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub savr_herb_per_m: Option<f64>,
    /// Surface-area-to-volume ratio of the live woody class, 1/m (default 5249, 1600 1/ft).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub savr_woody_per_m: Option<f64>,
}

impl FuelOverride {
    /// Range checks; `field` is the override's dotted path for messages.
    pub fn check(&self, file: &str, field: &str) -> Result<(), crate::SimError> {
        use crate::error::check_range;
        for (name, v, hi) in [
            ("load_1h_kg_m2", self.load_1h_kg_m2, 20.0),
            ("load_10h_kg_m2", self.load_10h_kg_m2, 20.0),
            ("load_100h_kg_m2", self.load_100h_kg_m2, 20.0),
            ("load_herb_kg_m2", self.load_herb_kg_m2, 20.0),
            ("load_woody_kg_m2", self.load_woody_kg_m2, 20.0),
            ("depth_m", self.depth_m, 60.0),
            ("heat_j_kg", self.heat_j_kg, 3e7),
            ("dead_extinction_pct", self.dead_extinction_pct, 100.0),
            ("savr_1h_per_m", self.savr_1h_per_m, 4e4),
            ("savr_herb_per_m", self.savr_herb_per_m, 4e4),
            ("savr_woody_per_m", self.savr_woody_per_m, 4e4),
        ] {
            if let Some(v) = v {
                let lo = match name {
                    "heat_j_kg" => 1e6,
                    "dead_extinction_pct" => 5.0,
                    n if n.starts_with("savr") => 100.0,
                    _ => 0.0,
                };
                check_range(file, &format!("{field}.{name}"), v, lo, hi)?;
            }
        }
        Ok(())
    }

    /// The model this override makes of `base` (None for a code the table lacks); Err with the
    /// missing field name when a new code is not fully described.
    pub fn apply(&self, code: i32, base: Option<&FuelClass>) -> Result<FuelClass, &'static str> {
        if self.non_burnable {
            return Ok(FuelClass::NonBurnable(
                "non-burnable by the scenario's override",
            ));
        }
        let base = match base {
            Some(FuelClass::Burnable(m)) => Some(m.clone()),
            _ => None,
        };
        let b = base.as_ref();
        let get = |v: Option<f64>, f: fn(&SurfaceModel) -> f64| v.or(b.map(f));
        Ok(FuelClass::Burnable(SurfaceModel {
            code,
            name: b.map_or("custom".to_string(), |m| format!("{} (overridden)", m.name)),
            load_1h_kg_m2: get(self.load_1h_kg_m2, |m| m.load_1h_kg_m2).ok_or("load_1h_kg_m2")?,
            load_10h_kg_m2: get(self.load_10h_kg_m2, |m| m.load_10h_kg_m2).unwrap_or(0.0),
            load_100h_kg_m2: get(self.load_100h_kg_m2, |m| m.load_100h_kg_m2).unwrap_or(0.0),
            load_herb_kg_m2: get(self.load_herb_kg_m2, |m| m.load_herb_kg_m2).unwrap_or(0.0),
            load_woody_kg_m2: get(self.load_woody_kg_m2, |m| m.load_woody_kg_m2).unwrap_or(0.0),
            depth_m: get(self.depth_m, |m| m.depth_m).ok_or("depth_m")?,
            heat_j_kg: self
                .heat_j_kg
                .or(b.map(|m| m.heat_j_kg))
                .unwrap_or(8000.0 * J_KG_PER_BTU_LB),
            dynamic: self.dynamic.or(b.map(|m| m.dynamic)).unwrap_or(false),
            dead_extinction: self
                .dead_extinction_pct
                .map(|v| v / 100.0)
                .or(b.map(|m| m.dead_extinction))
                .unwrap_or(0.25),
            savr_1h_per_m: get(self.savr_1h_per_m, |m| m.savr_1h_per_m)
                .unwrap_or(DEFAULT_SAVR_PER_FT[0] * PER_M_PER_PER_FT),
            savr_herb_per_m: get(self.savr_herb_per_m, |m| m.savr_herb_per_m)
                .unwrap_or(DEFAULT_SAVR_PER_FT[1] * PER_M_PER_PER_FT),
            savr_woody_per_m: get(self.savr_woody_per_m, |m| m.savr_woody_per_m)
                .unwrap_or(DEFAULT_SAVR_PER_FT[2] * PER_M_PER_PER_FT),
        }))
    }
}

/// Fuel moistures that build H_mu, fractions of dry mass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moistures {
    /// 1-h dead.
    pub m1: f64,
    /// 10-h dead.
    pub m10: f64,
    /// 100-h dead.
    pub m100: f64,
    /// Live herbaceous.
    pub herb: f64,
    /// Live woody.
    pub woody: f64,
    /// Canopy foliage (foliar moisture content).
    pub foliar: f64,
}

/// A cell's fuel split into the parts whose moisture differs, kg/m^2 (f32 like the grids).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CellLoads {
    /// Dead fuel at the 1-h moisture (1-h plus cured herbaceous).
    pub dead_1h: f32,
    /// Dead 10-h.
    pub dead_10h: f32,
    /// Dead 100-h.
    pub dead_100h: f32,
    /// Water held by the live fuels (live herb, live woody, canopy), kg/m^2.
    pub live_water: f32,
    /// Total dry load rho, kg/m^2.
    pub total: f32,
}

impl CellLoads {
    /// H_mu for dead moistures m1, m10, m100 (fractions), kg/kg.
    #[inline]
    pub fn moisture(&self, m1: f32, m10: f32, m100: f32) -> f32 {
        if self.total <= 0.0 {
            return 0.0;
        }
        (self.dead_1h * m1 + self.dead_10h * m10 + self.dead_100h * m100 + self.live_water)
            / self.total
    }
}

/// The fuel bed of one cell: fire-model values and the split for later moisture updates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellBed {
    /// h_t, m.
    pub thickness_m: f64,
    /// rho, kg/m^2.
    pub load_kg_m2: f64,
    /// H_mu, kg/kg.
    pub moisture: f64,
    /// q, J/kg.
    pub heat_j_kg: f64,
    /// The loads by moisture class.
    pub loads: CellLoads,
    /// True when canopy fuel is part of the bed.
    pub crown: bool,
}

/// Canopy of a cell in SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Canopy {
    /// Canopy cover, percent.
    pub cover_pct: f64,
    /// Canopy height CH, m.
    pub height_m: f64,
    /// Canopy base height CBH, m.
    pub base_m: f64,
    /// Canopy bulk density CBD, kg/m^3.
    pub bulk_density_kg_m3: f64,
}

impl Canopy {
    /// Available canopy fuel load CBD x (CH - CBH), kg/m^2 (Scott & Reinhardt 2001), 0 where no
    /// canopy.
    pub fn fuel_load_kg_m2(&self) -> f64 {
        if self.cover_pct > 0.0 && self.bulk_density_kg_m3 > 0.0 && self.height_m > self.base_m {
            self.bulk_density_kg_m3 * (self.height_m - self.base_m.max(0.0))
        } else {
            0.0
        }
    }
}

/// The fire-model fuel bed of a burnable surface model under an optional canopy.
pub fn cell_bed(m: &SurfaceModel, canopy: &Canopy, w: &Moistures) -> CellBed {
    // Dynamic models: cured herbaceous load moves to the dead 1-h class (Scott & Burgan 2005).
    let cured = cured_fraction(m, w.herb);
    let herb_dead = m.load_herb_kg_m2 * cured;
    let herb_live = m.load_herb_kg_m2 - herb_dead;
    let dead_1h = m.load_1h_kg_m2 + herb_dead;
    let surface = dead_1h + m.load_10h_kg_m2 + m.load_100h_kg_m2 + herb_live + m.load_woody_kg_m2;
    let cfl = canopy.fuel_load_kg_m2();
    let total = surface + cfl;
    let live_water = herb_live * w.herb + m.load_woody_kg_m2 * w.woody + cfl * w.foliar;
    let loads = CellLoads {
        dead_1h: dead_1h as f32,
        dead_10h: m.load_10h_kg_m2 as f32,
        dead_100h: m.load_100h_kg_m2 as f32,
        live_water: live_water as f32,
        total: total as f32,
    };
    let moisture = if total > 0.0 {
        (dead_1h * w.m1 + m.load_10h_kg_m2 * w.m10 + m.load_100h_kg_m2 * w.m100 + live_water)
            / total
    } else {
        0.0
    };
    let heat = if total > 0.0 {
        (surface * m.heat_j_kg + cfl * CANOPY_HEAT_J_KG) / total
    } else {
        m.heat_j_kg
    };
    CellBed {
        thickness_m: if cfl > 0.0 {
            canopy.height_m
        } else {
            m.depth_m
        },
        load_kg_m2: total,
        moisture,
        heat_j_kg: heat,
        loads,
        crown: cfl > 0.0,
    }
}

/// Fraction of a dynamic model's herbaceous load that is cured at live herbaceous moisture
/// `herb` (fraction): Scott & Burgan (2005) p. 9, as coded in Behave
/// (`SurfaceFuelbedIntermediates::dynamicLoadTransfer`); 0 for static models.
pub fn cured_fraction(m: &SurfaceModel, herb: f64) -> f64 {
    if !(m.dynamic && m.load_herb_kg_m2 > 0.0) {
        return 0.0;
    }
    let f = if herb < 0.30 {
        1.0
    } else if herb <= 1.20 {
        1.333 - 1.11 * herb
    } else {
        0.0
    };
    f.clamp(0.0, 1.0)
}

/// Rothermel's (1972) surface fire spread model for one fuel model and its moistures, with
/// Albini's (1976) revisions, as BehavePlus codes it (`firelab/behave`,
/// `SurfaceFuelbedIntermediates`, `SurfaceFireReactionIntensity`, `SurfaceFireSpread`):
/// characteristic SAVR and packing ratio weighted by surface area, net loads weighted by
/// size-class bins, live moisture of extinction from the dead-to-live fine fuel ratio, total
/// mineral 5.55 %, effective mineral 1 %, particle density 32 lb/ft^3.
///
/// It is the reference the fire model's surface fuel beds are calibrated on (see
/// [`surface_calibration`]); [`Rothermel::ros_mps`] is checked against BehavePlus's own test
/// value in this module's tests.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rothermel {
    /// No-wind, no-slope rate of spread R_0, m/s.
    pub r0_mps: f64,
    /// Wind coefficient C (beta/beta_op)^-E of phi_w = C' U^B, U the midflame wind in ft/min.
    pub wind_c: f64,
    /// Wind exponent B.
    pub wind_b: f64,
    /// Slope coefficient 5.275 beta^-0.3 of phi_s = k tan^2.
    pub slope_k: f64,
    /// Reaction intensity I_R, W/m^2.
    pub reaction_w_m2: f64,
    /// Anderson's (1969) flame residence time t_r = 384 / sigma min (sigma the characteristic
    /// SAVR in 1/ft), s: the heat per unit area of the flaming front is H_A = I_R t_r.
    pub residence_s: f64,
}

impl Rothermel {
    /// Wind factor phi_w at midflame wind `u_mps` (m/s).
    pub fn phi_wind(&self, u_mps: f64) -> f64 {
        let u_ft_min = u_mps.max(0.0) / M_PER_FT * 60.0;
        self.wind_c * u_ft_min.powf(self.wind_b)
    }

    /// Heat per unit area of the flaming front, `H_A = I_R t_r` (Rothermel 1972, Anderson 1969;
    /// Scott & Reinhardt 2001 eq 6), J/m^2: Byram's intensity is H_A R.
    pub fn heat_per_area_j_m2(&self) -> f64 {
        self.reaction_w_m2 * self.residence_s
    }

    /// Head rate of spread with midflame wind `u_mps` (m/s) upslope on a slope of tangent
    /// `tan_slope`: R_0 (1 + phi_w + phi_s), m/s (no wind limit: Andrews, Cruz & Rothermel 2013
    /// found it too restrictive).
    pub fn ros_mps(&self, u_mps: f64, tan_slope: f64) -> f64 {
        self.r0_mps * (1.0 + self.phi_wind(u_mps) + self.slope_k * tan_slope * tan_slope)
    }
}

/// Rothermel's model for surface model `m` at moistures `w` (the canopy is not part of it);
/// None when the bed is too wet to burn (the dead fuel at or above its extinction moisture and
/// no live fuel that carries fire) or has no fuel.
pub fn rothermel(m: &SurfaceModel, w: &Moistures) -> Option<Rothermel> {
    const RHO_P: f64 = 32.0; // lb/ft^3
    const S_T: f64 = 0.0555;
    const S_E: f64 = 0.010;
    let lb = |kg_m2: f64| kg_m2 / KG_M2_PER_LB_FT2;
    let ft = |per_m: f64| per_m / PER_M_PER_PER_FT;
    let btu = m.heat_j_kg / J_KG_PER_BTU_LB;
    let cured = cured_fraction(m, w.herb);
    // (load lb/ft^2, SAVR 1/ft, moisture fraction) per class.
    let dead = [
        (lb(m.load_1h_kg_m2), ft(m.savr_1h_per_m), w.m1),
        (lb(m.load_10h_kg_m2), 109.0, w.m10),
        (lb(m.load_100h_kg_m2), 30.0, w.m100),
        (lb(m.load_herb_kg_m2) * cured, ft(m.savr_herb_per_m), w.m1),
    ];
    let live = [
        (
            lb(m.load_herb_kg_m2) * (1.0 - cured),
            ft(m.savr_herb_per_m),
            w.herb,
        ),
        (lb(m.load_woody_kg_m2), ft(m.savr_woody_per_m), w.woody),
    ];
    let depth_ft = m.depth_m / M_PER_FT;
    let area = |c: &[(f64, f64, f64)]| c.iter().map(|p| p.0 * p.1 / RHO_P).sum::<f64>();
    let (a_dead, a_live) = (area(&dead), area(&live));
    let a_total = a_dead + a_live;
    if a_total <= 0.0 || depth_ft <= 0.0 {
        return None;
    }
    // Size-class bin of a SAVR for the net-load weights (Albini 1976).
    let bin = |s: f64| match s {
        s if s >= 1200.0 => 0,
        s if s >= 192.0 => 1,
        s if s >= 96.0 => 2,
        s if s >= 48.0 => 3,
        s if s >= 16.0 => 4,
        _ => 5,
    };
    struct Cat {
        frac: f64,
        savr: f64,
        heat: f64,
        moisture: f64,
        net_load: f64,
        sink: f64,
    }
    let category = |c: &[(f64, f64, f64)], a_cat: f64| -> Cat {
        if a_cat <= 0.0 {
            return Cat {
                frac: 0.0,
                savr: 0.0,
                heat: 0.0,
                moisture: 0.0,
                net_load: 0.0,
                sink: 0.0,
            };
        }
        let f: Vec<f64> = c.iter().map(|p| p.0 * p.1 / RHO_P / a_cat).collect();
        let mut g = [0.0f64; 6];
        for (p, fi) in c.iter().zip(&f) {
            g[bin(p.1)] += fi;
        }
        let mut out = Cat {
            frac: a_cat / a_total,
            savr: 0.0,
            heat: 0.0,
            moisture: 0.0,
            net_load: 0.0,
            sink: 0.0,
        };
        for (p, fi) in c.iter().zip(&f) {
            out.savr += fi * p.1;
            out.heat += fi * btu;
            out.moisture += fi * p.2;
            if p.0 > 0.0 {
                out.net_load += g[bin(p.1)] * p.0 * (1.0 - S_T);
                out.sink += fi * (-138.0 / p.1).exp() * (250.0 + 1116.0 * p.2);
            }
        }
        out
    };
    let (cd, cl) = (category(&dead, a_dead), category(&live, a_live));
    let sigma = cd.frac * cd.savr + cl.frac * cl.savr;
    let total_load: f64 = dead.iter().chain(&live).map(|p| p.0).sum();
    let rho_b = total_load / depth_ft;
    let beta = rho_b / RHO_P;
    let beta_op = 3.348 * sigma.powf(-0.8189);
    let ratio = beta / beta_op;
    // Live moisture of extinction (Rothermel 1972 with Albini 1976).
    let fine_dead: f64 = dead.iter().map(|p| p.0 * (-138.0 / p.1).exp()).sum();
    let fine_dead_m: f64 = dead.iter().map(|p| p.0 * (-138.0 / p.1).exp() * p.2).sum();
    let fine_live: f64 = live.iter().map(|p| p.0 * (-500.0 / p.1).exp()).sum();
    let mx_dead = m.dead_extinction;
    let mx_live = if fine_live > 0.0 && fine_dead > 0.0 {
        (2.9 * fine_dead / fine_live * (1.0 - fine_dead_m / fine_dead / mx_dead) - 0.226)
            .max(mx_dead)
    } else {
        mx_dead
    };
    let damp = |mf: f64, mx: f64| {
        let r = mf / mx;
        if r >= 1.0 {
            return 0.0;
        }
        (1.0 - 2.59 * r + 5.11 * r * r - 3.52 * r * r * r).max(0.0)
    };
    let eta_s = (0.174 * S_E.powf(-0.19)).min(1.0);
    let gamma_max = sigma.powf(1.5) / (495.0 + 0.0594 * sigma.powf(1.5));
    let a = 133.0 * sigma.powf(-0.7913);
    let gamma = gamma_max * ratio.powf(a) * (a * (1.0 - ratio)).exp();
    // BTU/ft^2/min.
    let i_r = gamma
        * eta_s
        * (cd.net_load * cd.heat * damp(cd.moisture, mx_dead)
            + cl.net_load * cl.heat * damp(cl.moisture, mx_live));
    if i_r <= 0.0 || !i_r.is_finite() {
        return None;
    }
    let xi = ((0.792 + 0.681 * sigma.sqrt()) * (beta + 0.1)).exp() / (192.0 + 0.2595 * sigma);
    let sink = rho_b * (cd.frac * cd.sink + cl.frac * cl.sink);
    let r0_ft_min = i_r * xi / sink;
    let c = 7.47 * (-0.133 * sigma.powf(0.55)).exp();
    let b = 0.02526 * sigma.powf(0.54);
    let e = 0.715 * (-3.59e-4 * sigma).exp();
    Some(Rothermel {
        r0_mps: r0_ft_min * M_PER_FT / 60.0,
        wind_c: c * ratio.powf(-e),
        wind_b: b,
        slope_k: 5.275 * beta.powf(-0.3),
        reaction_w_m2: i_r * J_KG_PER_BTU_LB * 0.453_592_37 / 0.092_903_04 / 60.0,
        residence_s: 384.0 / sigma * 60.0,
    })
}

/// Wind adjustment factor, midflame over 20-ft wind (Albini & Baughman 1979 as BehavePlus
/// applies it, `WindAdjustmentFactor`): sheltered by a canopy when cover x crown ratio / 3 is
/// at least 0.05 and the canopy is at least 6 ft tall, `0.555 / (sqrt(f H) ln((20 + 0.36 H) /
/// (0.13 H)))`; otherwise unsheltered, `1.83 / ln((20 + 0.36 d) / (0.13 d))` with the fuel-bed
/// depth d (H, d in ft; f the crown fill fraction).
pub fn wind_adjustment_factor(
    depth_m: f64,
    cover_pct: f64,
    canopy_height_m: f64,
    crown_ratio: f64,
) -> f64 {
    let f = cover_pct / 100.0 * crown_ratio / 3.0;
    let h = canopy_height_m / M_PER_FT;
    if cover_pct > 0.0 && f >= 0.05 && h >= 6.0 {
        0.555 / ((f * h).sqrt() * ((20.0 + 0.36 * h) / (0.13 * h)).ln())
    } else {
        let d = depth_m / M_PER_FT;
        if d > 0.0 {
            (1.83 / ((20.0 + 0.36 * d) / (0.13 * d)).ln()).min(1.0)
        } else {
            1.0
        }
    }
}

/// A surface fuel bed fitted to Rothermel's rate of spread.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceFit {
    /// h_t of the bed, m: the height of the radiating fuel face whose eq-14 rate (eqs 10-14 on
    /// the domain's cells) is Rothermel's R_0.
    pub thickness_m: f64,
    /// Load multiplier applied to rho (1 unless the view-factor table's 0.5-m levels leave a gap
    /// at R_0; then within 1/sqrt(2)..sqrt(2)).
    pub load_scale: f64,
    /// Rothermel's model at the reference moistures.
    pub rothermel: Rothermel,
    /// The fire model's no-wind rate with the fitted bed, m/s (equals R_0 up to bisection).
    pub ros0_mps: f64,
}

/// The fire model's no-wind, no-slope rate of spread (eq 2 with eq 14) of a bed of thickness
/// `h_m`, load `rho` and moisture `h_mu` on cells of `cell_m`, m/s: computed by the fire crate
/// itself on a one-cell bed, so the view-factor table and its levels are exactly the run's.
pub fn fire_model_ros0(
    params: &airattack_fire::Params,
    cell_m: f64,
    h_m: f64,
    rho: f64,
    h_mu: f64,
) -> f64 {
    use airattack_core::{terrain::TerrainShape, Dims2, Terrain};
    let d = Dims2::new(1, 1);
    let t = Terrain::synthetic(d, cell_m, &TerrainShape::Flat { base_m: 0.0 });
    let bed = airattack_fire::FuelBed::uniform(
        &t,
        airattack_fire::CellFuel {
            thickness_m: h_m as f32,
            load_kg_m2: rho as f32,
            moisture: h_mu as f32,
            heat_j_kg: 1.86e7,
        },
    );
    let sc = airattack_fire::Scratch::new(&bed, params);
    sc.ros0_mps(d.idx(0, 0), params) as f64
}

/// Fit the fire-model bed of surface model `m` at moistures `w` (no canopy fuel) on cells of
/// `cell_m` to Rothermel: the thickness h_t is found by bisection so that the fire model's
/// no-wind rate equals Rothermel's R_0 (the rate grows with h_t through the flame face h_f0 =
/// `flame_height_ratio` h_t and its view factor). The view-factor table quantises h_t in 0.5-m
/// levels, so the rate jumps where the level changes; where R_0 falls in such a jump the nearer
/// side is taken and rho is scaled to close it (eq 14's rate is inversely proportional to rho).
/// None when Rothermel's bed does not burn at `w`.
pub fn surface_calibration(
    m: &SurfaceModel,
    w: &Moistures,
    cell_m: f64,
    params: &airattack_fire::Params,
) -> Option<SurfaceFit> {
    let roth = rothermel(m, w)?;
    let bed = cell_bed(m, &Canopy::default(), w);
    if bed.load_kg_m2 <= 0.0 {
        return None;
    }
    let (h, load_scale) = fit_thickness(roth.r0_mps, bed.load_kg_m2, bed.moisture, cell_m, params);
    Some(SurfaceFit {
        thickness_m: h,
        load_scale,
        ros0_mps: roth.r0_mps,
        rothermel: roth,
    })
}

/// The fire-model bed thickness h_t (by bisection) and load scale that give a bed of load `rho`
/// and moisture `h_mu` on cells of `cell_m` the no-wind rate `target_mps` (see
/// [`surface_calibration`]): (h_t m, load scale).
pub fn fit_thickness(
    target_mps: f64,
    rho: f64,
    h_mu: f64,
    cell_m: f64,
    params: &airattack_fire::Params,
) -> (f64, f64) {
    let target = target_mps;
    let ros = |h: f64| fire_model_ros0(params, cell_m, h, rho, h_mu);
    let (mut lo, mut hi) = (0.0, 1e-3);
    while ros(hi) < target {
        lo = hi;
        hi *= 2.0;
        if hi > 200.0 {
            break;
        }
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if ros(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let (r_lo, r_hi) = (ros(lo), ros(hi));
    // Take the side nearer R_0 (in ratio) and scale the load to land on it.
    let (h, r) = if r_lo > 0.0 && (target / r_lo) < (r_hi / target) {
        (lo, r_lo)
    } else {
        (hi, r_hi)
    };
    (h, r / target)
}

/// Feet per minute in one metre per second.
const FT_MIN_PER_MPS: f64 = 60.0 / M_PER_FT;

/// Scott & Reinhardt's (2001) torching index: the 20-ft open wind (m/s) at which the surface
/// fire of `surface` (Rothermel's model at its moistures, heading upslope on a slope of tangent
/// `tan_slope` with midflame-over-20-ft wind adjustment `waf`) reaches Van Wagner's critical
/// intensity `i0_kw_m`: `H_A R_0 (1 + phi_w + phi_s) = I_0` solved for the wind (RMRS-RP-29 eq
/// 18). 0 when the fire torches without wind; None when the bed does not burn.
pub fn torching_index_mps(
    surface: &Rothermel,
    waf: f64,
    tan_slope: f64,
    i0_kw_m: f64,
) -> Option<f64> {
    let h_a = surface.heat_per_area_j_m2();
    if !(h_a > 0.0 && surface.r0_mps > 0.0 && waf > 0.0) {
        return None;
    }
    let r_needed = i0_kw_m * 1000.0 / h_a;
    let phi_w = r_needed / surface.r0_mps - 1.0 - surface.slope_k * tan_slope * tan_slope;
    Some(wind_for_phi(surface, phi_w) / waf)
}

/// The midflame wind (m/s) at which Rothermel's wind factor is `phi_w`: `(phi_w / C')^(1/B)`
/// (U in ft/min); 0 for `phi_w <= 0`.
fn wind_for_phi(r: &Rothermel, phi_w: f64) -> f64 {
    if phi_w <= 0.0 || r.wind_c <= 0.0 {
        return 0.0;
    }
    (phi_w / r.wind_c).powf(1.0 / r.wind_b) / FT_MIN_PER_MPS
}

/// Scott & Reinhardt's (2001) crowning index, O'_active: the 20-ft open wind (m/s) at which
/// Rothermel's (1991) active crown rate, 3.34 x fuel model 10's rate at midflame wind 0.4 x
/// U20 on flat ground (`fm10`: Rothermel's model of Anderson's FM10 at the stand's dead and
/// live moistures), equals Van Wagner's R'_a = 3 / CBD (RMRS-RP-29 eq 20; BehavePlus's
/// `Crown::calculateCrownFireActiveWindSpeed`). None without canopy bulk density.
pub fn crowning_index_mps(fm10: &Rothermel, cbd_kg_m3: f64) -> Option<f64> {
    if !(cbd_kg_m3 > 0.0 && fm10.r0_mps > 0.0) {
        return None;
    }
    let r_active = airattack_fire::crown::critical_active_ros_m_min(cbd_kg_m3) / 60.0;
    let phi_w = r_active / 3.34 / fm10.r0_mps - 1.0;
    Some(wind_for_phi(fm10, phi_w) / 0.4)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sb40_table_has_the_forty_models_and_converts_units() {
        let burnable = codes(FuelCodes::Sb40)
            .into_iter()
            .filter(|&c| matches!(lookup(FuelCodes::Sb40, c), Some(FuelClass::Burnable(_))))
            .count();
        assert_eq!(burnable, 40);
        let Some(FuelClass::Burnable(gr2)) = lookup(FuelCodes::Sb40, 102) else {
            panic!("GR2 is burnable");
        };
        // 0.10 + 1.00 t/ac = 1.10 x 0.224170 kg/m^2; 1.0 ft = 0.3048 m; 8000 BTU/lb = 18.608 MJ/kg.
        let total = gr2.load_1h_kg_m2 + gr2.load_herb_kg_m2;
        assert!((total - 0.246_587).abs() < 1e-5, "{total}");
        assert!((gr2.depth_m - 0.3048).abs() < 1e-12);
        assert!((gr2.heat_j_kg - 1.860_8e7).abs() < 1e3, "{}", gr2.heat_j_kg);
        assert!(matches!(
            lookup(FuelCodes::Sb40, 98),
            Some(FuelClass::NonBurnable(_))
        ));
        assert!(matches!(
            lookup(FuelCodes::Sb40, 256),
            Some(FuelClass::NonBurnable(_))
        ));
        assert_eq!(lookup(FuelCodes::Sb40, 150), None);
        assert_eq!(lookup(FuelCodes::Sb40, 5), None);
    }

    #[test]
    fn anderson13_table_matches_anderson_tons_per_acre() {
        // Anderson (1982): model 4 (chaparral) 5.01 t/ac 1-h, 6 ft; BehavePlus stores 0.230 lb/ft^2.
        let Some(FuelClass::Burnable(m)) = lookup(FuelCodes::Anderson13, 4) else {
            panic!("FM4 is burnable");
        };
        assert!((m.load_1h_kg_m2 / KG_M2_PER_TON_ACRE - 5.01).abs() < 0.01);
        assert!((m.depth_m - 6.0 * 0.3048).abs() < 1e-12);
        assert_eq!(lookup(FuelCodes::Anderson13, 101), None);
        assert_eq!(codes(FuelCodes::Anderson13).len(), 13 + 9 + 1);
    }

    #[test]
    fn canopy_adds_cbd_times_crown_depth_and_raises_the_bed_to_canopy_height() {
        let Some(FuelClass::Burnable(sh2)) = lookup(FuelCodes::Sb40, 142) else {
            panic!("SH2 is burnable");
        };
        let w = Moistures {
            m1: 0.06,
            m10: 0.07,
            m100: 0.08,
            herb: 0.3,
            woody: 0.6,
            foliar: 0.9,
        };
        let canopy = Canopy {
            cover_pct: 75.0,
            height_m: 37.5,
            base_m: 0.6,
            bulk_density_kg_m3: 0.16,
        };
        let bed = cell_bed(&sh2, &canopy, &w);
        let surface = (1.35 + 2.40 + 0.75 + 3.85) * KG_M2_PER_TON_ACRE;
        let cfl = 0.16 * (37.5 - 0.6);
        assert!((bed.load_kg_m2 - (surface + cfl)).abs() < 1e-9);
        assert_eq!(bed.thickness_m, 37.5);
        assert!(bed.crown);
        let want_h = ((1.35 * 0.06 + 2.40 * 0.07 + 0.75 * 0.08 + 3.85 * 0.6) * KG_M2_PER_TON_ACRE
            + cfl * 0.9)
            / (surface + cfl);
        assert!((bed.moisture - want_h).abs() < 1e-9);
        assert!((bed.loads.moisture(0.06, 0.07, 0.08) as f64 - want_h).abs() < 1e-6);
        let bare = cell_bed(&sh2, &Canopy::default(), &w);
        assert!((bare.thickness_m - 0.3048).abs() < 1e-12 && !bare.crown);
    }

    #[test]
    fn dynamic_grass_cures_by_the_scott_burgan_transfer() {
        let Some(FuelClass::Burnable(gr2)) = lookup(FuelCodes::Sb40, 102) else {
            panic!("GR2 is burnable");
        };
        let at = |herb| {
            let w = Moistures {
                m1: 0.05,
                m10: 0.06,
                m100: 0.07,
                herb,
                woody: 0.6,
                foliar: 0.9,
            };
            cell_bed(&gr2, &Canopy::default(), &w)
        };
        // Fully cured at 30 %: all fuel at the 1-h moisture.
        assert!((at(0.3).moisture - 0.05).abs() < 1e-9);
        // At 75 %: cured fraction 1.333 - 1.11 x 0.75 = 0.5005.
        let f: f64 = 1.333 - 1.11 * 0.75;
        let l1 = 0.10 * KG_M2_PER_TON_ACRE;
        let lh = 1.00 * KG_M2_PER_TON_ACRE;
        let want = ((l1 + f * lh) * 0.05 + (1.0 - f) * lh * 0.75) / (l1 + lh);
        assert!((at(0.75).moisture - want).abs() < 1e-9);
        // Above 120 % nothing is cured.
        assert!(at(1.5).loads.dead_1h as f64 - l1 < 1e-6);
    }

    #[test]
    fn overrides_replace_values_or_define_new_codes() {
        let base = lookup(FuelCodes::Sb40, 102);
        let o = FuelOverride {
            depth_m: Some(2.0),
            ..FuelOverride::default()
        };
        let Ok(FuelClass::Burnable(m)) = o.apply(102, base.as_ref()) else {
            panic!("override keeps GR2 burnable");
        };
        assert_eq!(m.depth_m, 2.0);
        assert!((m.load_herb_kg_m2 - 1.0 * KG_M2_PER_TON_ACRE).abs() < 1e-12);
        let new = FuelOverride {
            load_1h_kg_m2: Some(0.5),
            ..FuelOverride::default()
        };
        assert_eq!(new.apply(500, None).unwrap_err(), "depth_m");
        let nb = FuelOverride {
            non_burnable: true,
            ..FuelOverride::default()
        };
        assert!(matches!(
            nb.apply(102, base.as_ref()),
            Ok(FuelClass::NonBurnable(_))
        ));
    }
    /// BehavePlus's own test of the surface module (`firelab/behave`,
    /// `src/testBehave/testBehave.cpp`, "Test upslope oriented mode, 5 mph 20 foot upslope
    /// wind"): GS4 at 6/7/8 % dead, 60 % herb, 90 % woody moisture, 5 mph 20-ft wind upslope on a
    /// 30 % slope, 50 % canopy cover 30 ft tall with crown ratio 0.5: 8.876216 ch/h.
    #[test]
    fn rothermel_reproduces_behaveplus_gs4_test_value() {
        let Some(FuelClass::Burnable(gs4)) = lookup(FuelCodes::Sb40, 124) else {
            panic!("GS4 is burnable");
        };
        let w = Moistures {
            m1: 0.06,
            m10: 0.07,
            m100: 0.08,
            herb: 0.60,
            woody: 0.90,
            foliar: 1.0,
        };
        let r = rothermel(&gs4, &w).expect("GS4 burns");
        let waf = wind_adjustment_factor(gs4.depth_m, 50.0, 30.0 * M_PER_FT, 0.5);
        let ros = r.ros_mps(waf * 5.0 * 0.447_04, 0.30);
        let ch_h = ros / 20.1168 * 3600.0;
        assert!((ch_h - 8.876216).abs() < 1e-5, "{ch_h} ch/h");
    }
    #[test]
    fn rothermel_refuses_a_bed_past_extinction_and_the_fit_matches_r0() {
        let Some(FuelClass::Burnable(gr2)) = lookup(FuelCodes::Sb40, 102) else {
            panic!("GR2 is burnable");
        };
        let at = |m1: f64| Moistures {
            m1,
            m10: m1 + 0.01,
            m100: m1 + 0.02,
            herb: 0.3,
            woody: 0.6,
            foliar: 1.0,
        };
        // Fully cured GR2 at 20 % dead moisture, above its 15 % extinction moisture: no fire.
        assert!(rothermel(&gr2, &at(0.20)).is_none());
        assert!(surface_calibration(&gr2, &at(0.20), 60.0, &Default::default()).is_none());
        // Wetter fuel spreads slower; the fit lands on R_0 on every cell size.
        let (dry, wet) = (
            rothermel(&gr2, &at(0.04)).unwrap(),
            rothermel(&gr2, &at(0.10)).unwrap(),
        );
        assert!(
            wet.r0_mps < 0.7 * dry.r0_mps,
            "{} {}",
            wet.r0_mps,
            dry.r0_mps
        );
        let p = airattack_fire::Params::default();
        for a in [10.0, 30.0, 60.0, 120.0] {
            let f = surface_calibration(&gr2, &at(0.06), a, &p).unwrap();
            assert!(
                (f.ros0_mps / f.rothermel.r0_mps - 1.0).abs() < 1e-6,
                "{a}: {f:?}"
            );
            assert!(f.load_scale > 0.7 && f.load_scale < 1.42, "{a}: {f:?}");
            let bed = cell_bed(&gr2, &Canopy::default(), &at(0.06));
            let r = fire_model_ros0(
                &p,
                a,
                f.thickness_m,
                bed.load_kg_m2 * f.load_scale,
                bed.moisture,
            );
            assert!((r / f.rothermel.r0_mps - 1.0).abs() < 1e-4, "{a}: {r}");
        }
    }
}
