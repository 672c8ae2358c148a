//! The `[landscape]` table: the rasters (or one LCP) of terrain, fuel models and canopy, their
//! CRS, nodata values, fuel-code overrides and the moistures the fuel models are set at.

use crate::error::{check_range, SimError};
use crate::fuel_models::lookup;
use crate::fuel_models::FuelCodes;
use crate::fuel_models::FuelOverride;
use crate::fuel_models::Moistures;
use airattack_io::proj::MapCrs;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The `[landscape]` table of a scenario.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LandscapeSpec {
    /// A FARSITE/FlamMap landscape file holding every layer (path relative to the scenario
    /// file). Exclusive with the individual rasters.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lcp: Option<String>,
    /// Elevation raster (GeoTIFF or ESRI ASCII grid), m unless `dem_scale` says otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dem: Option<String>,
    /// Fuel model code raster (codes of `fuel_codes`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fuel: Option<String>,
    /// Canopy cover raster, percent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cc: Option<String>,
    /// Canopy height raster (LANDFIRE: 10 x m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ch: Option<String>,
    /// Canopy base height raster (LANDFIRE: 10 x m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cbh: Option<String>,
    /// Canopy bulk density raster (LANDFIRE: 100 x kg/m^3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cbd: Option<String>,
    /// Metres per stored DEM unit (default 1; 0.3048 for feet).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dem_scale: Option<f64>,
    /// Percent per stored canopy-cover unit (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cc_scale: Option<f64>,
    /// Metres per stored canopy-height unit (default 0.1, LANDFIRE's 10 x m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ch_scale: Option<f64>,
    /// Metres per stored canopy-base-height unit (default 0.1, LANDFIRE's 10 x m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cbh_scale: Option<f64>,
    /// kg/m^3 per stored bulk-density unit (default 0.01, LANDFIRE's 100 x kg/m^3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cbd_scale: Option<f64>,
    /// The fuel code table: `sb40` (Scott & Burgan 2005, default) or `anderson13`.
    #[serde(default)]
    pub fuel_codes: FuelCodes,
    /// Replacements for fuel codes, keyed by code: `[landscape.fuel_override.142]`.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub fuel_override: BTreeMap<String, FuelOverride>,
    /// CRS of rasters that declare none (an ASCII grid or LCP without a `.prj`): `EPSG:nnnn`,
    /// a `+proj=` string or WKT.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crs: Option<String>,
    /// The nodata value of rasters that declare none (LCP files: -9999 by convention). Without
    /// it such a GeoTIFF or ASCII grid is refused.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nodata: Option<f64>,
    /// 1-h dead fuel moisture, percent, where no weather stream gives it. Default 6 (Scott &
    /// Burgan 2005 moisture scenario D2, "low dead fuel moisture").
    #[serde(default = "d_m1")]
    pub moisture_1h_pct: f64,
    /// 10-h dead fuel moisture, percent. Default 7 (D2).
    #[serde(default = "d_m10")]
    pub moisture_10h_pct: f64,
    /// 100-h dead fuel moisture, percent. Default 8 (D2).
    #[serde(default = "d_m100")]
    pub moisture_100h_pct: f64,
    /// Live herbaceous moisture, percent. Default 30 (L1, fully cured).
    #[serde(default = "d_herb")]
    pub moisture_herb_pct: f64,
    /// Live woody moisture, percent. Default 60 (L1).
    #[serde(default = "d_woody")]
    pub moisture_woody_pct: f64,
    /// Foliar moisture content of the canopy, percent. Default 100 (the FMC FlamMap and Van
    /// Wagner's 1977 crown-fire examples use).
    #[serde(default = "d_foliar")]
    pub foliar_moisture_pct: f64,
    /// Built-up cells (LANDFIRE's NB1 urban code 91 and structure code 256) and how they burn.
    #[serde(default)]
    pub urban: Urban,
}

/// How a landscape's built-up cells (codes 91 and 256) burn.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Urban {
    /// `structures` (default): building to building by Hamada's (1951) law
    /// (`airattack_fire::hamada`), lit by the wildland fire beside them and by embers;
    /// `non_burnable`: a wall, as LANDFIRE's codes say.
    pub burns: UrbanBurns,
    /// Mean plan side of a building a', m. Default 15: a 200-250 m^2 single-family house
    /// (the Tubbs fire's Coffey Park and Fountaingrove).
    pub building_side_m: f64,
    /// Mean separation between buildings d', m. Default 10: suburban lots of 700-1000 m^2.
    pub building_separation_m: f64,
    /// Fraction of fire-resistant (masonry, sprinklered) buildings c'. Default 0: wood-frame
    /// houses.
    pub fire_resistant_fraction: f64,
    /// Combustible mass per unit of ground, kg/m^2. Default 15: a dwelling's fire load of
    /// 780 MJ/m^2 of floor (EN 1991-1-2 Annex E, mean) at 18.6 MJ/kg over the built fraction
    /// a'^2 / (a' + d')^2 = 0.36.
    pub fuel_load_kg_m2: f64,
}

/// Whether built-up cells burn.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum UrbanBurns {
    /// Building to building by Hamada's law.
    #[default]
    Structures,
    /// Not at all.
    NonBurnable,
}

impl Default for Urban {
    fn default() -> Self {
        Self {
            burns: UrbanBurns::Structures,
            building_side_m: 15.0,
            building_separation_m: 10.0,
            fire_resistant_fraction: 0.0,
            fuel_load_kg_m2: 15.0,
        }
    }
}

impl Urban {
    /// Hamada's description of the built-up area.
    pub fn hamada(&self) -> airattack_fire::hamada::Hamada {
        airattack_fire::hamada::Hamada {
            side_m: self.building_side_m as f32,
            separation_m: self.building_separation_m as f32,
            fire_resistant: self.fire_resistant_fraction as f32,
        }
    }
}

fn d_m1() -> f64 {
    6.0
}
fn d_m10() -> f64 {
    7.0
}
fn d_m100() -> f64 {
    8.0
}
fn d_herb() -> f64 {
    30.0
}
fn d_woody() -> f64 {
    60.0
}
fn d_foliar() -> f64 {
    100.0
}

impl LandscapeSpec {
    /// Range-check the table (files are opened when the run is built).
    pub fn check(&self, file: &str) -> Result<(), SimError> {
        let rasters = [
            ("dem", &self.dem),
            ("fuel", &self.fuel),
            ("cc", &self.cc),
            ("ch", &self.ch),
            ("cbh", &self.cbh),
            ("cbd", &self.cbd),
        ];
        match &self.lcp {
            Some(l) => {
                if let Some((k, _)) = rasters.iter().find(|r| r.1.is_some()) {
                    return Err(SimError::config(
                        file,
                        &format!("landscape.{k}"),
                        "(given)",
                        format!("either landscape.lcp (= {l}) or individual rasters, not both"),
                    ));
                }
                for (k, v) in [
                    ("dem_scale", self.dem_scale),
                    ("cc_scale", self.cc_scale),
                    ("ch_scale", self.ch_scale),
                    ("cbh_scale", self.cbh_scale),
                    ("cbd_scale", self.cbd_scale),
                ] {
                    if let Some(v) = v {
                        return Err(SimError::config(
                            file,
                            &format!("landscape.{k}"),
                            v,
                            "nothing with landscape.lcp: an LCP header states its units",
                        ));
                    }
                }
            }
            None => {
                for k in ["dem", "fuel"] {
                    if rasters.iter().any(|r| r.0 == k && r.1.is_none()) {
                        return Err(SimError::config(
                            file,
                            &format!("landscape.{k}"),
                            "(missing)",
                            "a raster path (GeoTIFF .tif or ESRI ASCII .asc), or landscape.lcp",
                        ));
                    }
                }
                let canopy: Vec<&str> = rasters[2..]
                    .iter()
                    .filter(|r| r.1.is_some())
                    .map(|r| r.0)
                    .collect();
                if !canopy.is_empty() && canopy.len() < 4 {
                    let missing: Vec<&str> = ["cc", "ch", "cbh", "cbd"]
                        .into_iter()
                        .filter(|k| !canopy.contains(k))
                        .collect();
                    return Err(SimError::config(
                        file,
                        &format!("landscape.{}", missing[0]),
                        "(missing)",
                        format!(
                            "all four canopy rasters cc, ch, cbh, cbd or none (missing: {})",
                            missing.join(", ")
                        ),
                    ));
                }
            }
        }
        for (k, v, lo, hi) in [
            ("dem_scale", self.dem_scale, 1e-3, 1e3),
            ("cc_scale", self.cc_scale, 1e-3, 1e3),
            ("ch_scale", self.ch_scale, 1e-4, 1e2),
            ("cbh_scale", self.cbh_scale, 1e-4, 1e2),
            ("cbd_scale", self.cbd_scale, 1e-6, 10.0),
        ] {
            if let Some(v) = v {
                check_range(file, &format!("landscape.{k}"), v, lo, hi)?;
            }
        }
        if let Some(n) = self.nodata {
            if !n.is_finite() {
                return Err(SimError::config(
                    file,
                    "landscape.nodata",
                    n,
                    "a finite number",
                ));
            }
        }
        if let Some(c) = &self.crs {
            MapCrs::parse(c)
                .map_err(|e| SimError::config(file, "landscape.crs", c, e.to_string()))?;
        }
        check_range(
            file,
            "landscape.moisture_1h_pct",
            self.moisture_1h_pct,
            1.0,
            60.0,
        )?;
        check_range(
            file,
            "landscape.moisture_10h_pct",
            self.moisture_10h_pct,
            1.0,
            60.0,
        )?;
        check_range(
            file,
            "landscape.moisture_100h_pct",
            self.moisture_100h_pct,
            1.0,
            60.0,
        )?;
        check_range(
            file,
            "landscape.moisture_herb_pct",
            self.moisture_herb_pct,
            30.0,
            300.0,
        )?;
        check_range(
            file,
            "landscape.moisture_woody_pct",
            self.moisture_woody_pct,
            30.0,
            300.0,
        )?;
        check_range(
            file,
            "landscape.foliar_moisture_pct",
            self.foliar_moisture_pct,
            30.0,
            300.0,
        )?;
        let u = &self.urban;
        check_range(
            file,
            "landscape.urban.building_side_m",
            u.building_side_m,
            1.0,
            200.0,
        )?;
        check_range(
            file,
            "landscape.urban.building_separation_m",
            u.building_separation_m,
            0.0,
            100.0,
        )?;
        check_range(
            file,
            "landscape.urban.fire_resistant_fraction",
            u.fire_resistant_fraction,
            0.0,
            1.0,
        )?;
        check_range(
            file,
            "landscape.urban.fuel_load_kg_m2",
            u.fuel_load_kg_m2,
            0.5,
            200.0,
        )?;
        for (code, o) in &self.fuel_override {
            let field = format!("landscape.fuel_override.{code}");
            let c: i32 = code.parse().map_err(|_| {
                SimError::config(file, &field, code, "an integer fuel code as the key")
            })?;
            o.check(file, &field)?;
            if let Err(missing) = o.apply(c, lookup(self.fuel_codes, c).as_ref()) {
                return Err(SimError::config(
                    file,
                    &format!("{field}.{missing}"),
                    "(missing)",
                    format!("needed: code {c} is not in the {:?} table", self.fuel_codes),
                ));
            }
        }
        Ok(())
    }

    /// Moistures of the spec, as fractions.
    pub fn moistures(&self) -> Moistures {
        Moistures {
            m1: self.moisture_1h_pct / 100.0,
            m10: self.moisture_10h_pct / 100.0,
            m100: self.moisture_100h_pct / 100.0,
            herb: self.moisture_herb_pct / 100.0,
            woody: self.moisture_woody_pct / 100.0,
            foliar: self.foliar_moisture_pct / 100.0,
        }
    }
}
