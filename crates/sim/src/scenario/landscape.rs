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
