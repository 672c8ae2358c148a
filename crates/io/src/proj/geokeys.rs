//! The CRS of a GeoTIFF from its GeoKeys (GeoTIFF 1.0 specification, section 6): the model
//! type, then an EPSG projected CRS code or user-defined projection parameters, the ellipsoid
//! from the geographic CRS, datum or ellipsoid codes or the axes, and the linear unit.

use super::{unsupported, CrsError, Ellipsoid, MapCrs, Projection, NAD27_WHY};
use crate::geotiff::{self as gt, GeoKey};
use airattack_core::units::{M_PER_FT, M_PER_US_FT};
use std::collections::BTreeMap;

// GeoKey ids not in `geotiff` (GeoTIFF 1.0 specification, section 6.2).
/// GeogGeodeticDatumGeoKey.
pub const GEOG_GEODETIC_DATUM: u16 = 2050;
/// GeogAngularUnitsGeoKey.
pub const GEOG_ANGULAR_UNITS: u16 = 2054;
/// GeogEllipsoidGeoKey.
pub const GEOG_ELLIPSOID: u16 = 2056;
/// GeogSemiMinorAxisGeoKey.
pub const GEOG_SEMI_MINOR_AXIS: u16 = 2058;
/// GeogInvFlatteningGeoKey.
pub const GEOG_INV_FLATTENING: u16 = 2059;
/// GeogPrimeMeridianLongGeoKey.
pub const GEOG_PRIME_MERIDIAN_LONG: u16 = 2061;
/// ProjLinearUnitSizeGeoKey.
pub const PROJ_LINEAR_UNIT_SIZE: u16 = 3077;
/// ProjFalseOriginEastingGeoKey.
pub const PROJ_FALSE_ORIGIN_EASTING: u16 = 3086;
/// ProjFalseOriginNorthingGeoKey.
pub const PROJ_FALSE_ORIGIN_NORTHING: u16 = 3087;
/// ProjCenterLatGeoKey.
pub const PROJ_CENTER_LAT: u16 = 3089;
/// ProjScaleAtCenterGeoKey.
pub const PROJ_SCALE_AT_CENTER: u16 = 3093;

/// The "user-defined" value of a GeoKey code.
const USER_DEFINED: u16 = 32767;

/// Name of a GeoTIFF ProjCoordTransGeoKey code (GeoTIFF 1.0 section 6.3.3.3), for messages.
pub fn coord_trans_name(code: u16) -> &'static str {
    match code {
        1 => "transverse Mercator",
        2 => "transverse Mercator (modified Alaska)",
        3 => "oblique Mercator",
        4 => "oblique Mercator (Laborde)",
        5 => "oblique Mercator (Rosenmund)",
        6 => "oblique Mercator (spherical)",
        7 => "Mercator",
        8 => "Lambert conformal conic 2SP",
        9 => "Lambert conformal conic 1SP",
        10 => "Lambert azimuthal equal-area",
        11 => "Albers equal-area",
        12 => "azimuthal equidistant",
        13 => "equidistant conic",
        14 => "stereographic",
        15 => "polar stereographic",
        16 => "oblique stereographic",
        17 => "equirectangular",
        18 => "Cassini-Soldner",
        19 => "gnomonic",
        20 => "Miller cylindrical",
        21 => "orthographic",
        22 => "polyconic",
        23 => "Robinson",
        24 => "sinusoidal",
        25 => "Van der Grinten",
        26 => "New Zealand map grid",
        27 => "transverse Mercator (south oriented)",
        _ => "unknown",
    }
}

/// Typed access to a GeoKey directory.
struct Keys<'a>(&'a BTreeMap<u16, GeoKey>);

impl Keys<'_> {
    fn short(&self, id: u16) -> Option<u16> {
        match self.0.get(&id) {
            Some(GeoKey::Short(s)) => Some(*s),
            _ => None,
        }
    }

    /// A SHORT code other than "user-defined".
    fn code(&self, id: u16) -> Option<u16> {
        self.short(id).filter(|&c| c != USER_DEFINED)
    }

    fn dbl(&self, id: u16) -> Option<f64> {
        match self.0.get(&id) {
            Some(GeoKey::Double(d)) => d.first().copied(),
            _ => None,
        }
    }

    /// The first of `ids` that is present.
    fn first(&self, ids: &[u16]) -> Option<f64> {
        ids.iter().find_map(|&id| self.dbl(id))
    }

    /// The first of `ids`, or an error naming `what`.
    fn need(&self, ids: &[u16], what: &str) -> Result<f64, CrsError> {
        self.first(ids)
            .ok_or_else(|| CrsError::Invalid(format!("{what} (GeoKey {}) missing", ids[0])))
    }

    /// All keys, for messages.
    fn describe(&self) -> String {
        self.0
            .iter()
            .map(|(k, v)| match v {
                GeoKey::Short(s) => format!("{k}={s}"),
                GeoKey::Double(d) => format!("{k}={d:?}"),
                GeoKey::Ascii(a) => format!("{k}={a:?}"),
            })
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// The model type: projected (1), geographic (2) or absent (taken as projected).
    fn model(&self) -> Result<Option<u16>, CrsError> {
        match self.short(gt::GT_MODEL_TYPE) {
            m @ (Some(1) | Some(2) | None) => Ok(m),
            Some(m) => Err(unsupported(
                format!("GTModelType {m}"),
                "only projected (1) and geographic (2) models",
            )),
        }
    }

    /// The ellipsoid: from the geographic CRS, the datum, the ellipsoid code or the axes, in
    /// that order.
    fn ellipsoid(&self) -> Result<Ellipsoid, CrsError> {
        if let Some(pm) = self.dbl(GEOG_PRIME_MERIDIAN_LONG) {
            if pm != 0.0 {
                return Err(unsupported(
                    self.describe(),
                    format!("prime meridian at {pm} degrees (only Greenwich)"),
                ));
            }
        }
        if let Some(e) = self.ellipsoid_of_geographic_type()? {
            return Ok(e);
        }
        if let Some(e) = self.ellipsoid_of_datum()? {
            return Ok(e);
        }
        if let Some(e) = self.ellipsoid_of_code()? {
            return Ok(e);
        }
        match self.dbl(gt::GEOG_SEMI_MAJOR_AXIS) {
            Some(a) => Ellipsoid::from_axes(
                a,
                self.dbl(GEOG_INV_FLATTENING),
                self.dbl(GEOG_SEMI_MINOR_AXIS),
            ),
            None => Err(CrsError::Invalid(format!(
                "no ellipsoid: neither a geographic type, a datum, an ellipsoid code nor a semi-major axis ({})",
                self.describe()
            ))),
        }
    }

    /// GeographicTypeGeoKey: the EPSG geographic CRSs taken without a shift.
    fn ellipsoid_of_geographic_type(&self) -> Result<Option<Ellipsoid>, CrsError> {
        match self.code(gt::GEOGRAPHIC_TYPE) {
            Some(4326) => Ok(Some(Ellipsoid::WGS84)),
            Some(4269) | Some(4258) | Some(4019) => Ok(Some(Ellipsoid::GRS80)),
            Some(4267) => Err(unsupported("EPSG:4267 (NAD27)", NAD27_WHY)),
            None => Ok(None),
            Some(g) => Err(unsupported(
                format!("geographic CRS EPSG:{g}"),
                "not among 4326, 4269, 4258 or user-defined",
            )),
        }
    }

    /// GeogGeodeticDatumGeoKey: WGS84, NAD83, ETRS89; NAD27 refused.
    fn ellipsoid_of_datum(&self) -> Result<Option<Ellipsoid>, CrsError> {
        match self.short(GEOG_GEODETIC_DATUM) {
            Some(6267) => Err(unsupported("datum EPSG:6267 (NAD27)", NAD27_WHY)),
            Some(6326) => Ok(Some(Ellipsoid::WGS84)),
            Some(6269) | Some(6258) => Ok(Some(Ellipsoid::GRS80)),
            _ => Ok(None),
        }
    }

    /// GeogEllipsoidGeoKey: a few EPSG ellipsoid codes; an unknown one needs its axes.
    fn ellipsoid_of_code(&self) -> Result<Option<Ellipsoid>, CrsError> {
        Ok(match self.code(GEOG_ELLIPSOID) {
            Some(7030) => Some(Ellipsoid::WGS84),
            Some(7019) => Some(Ellipsoid::GRS80),
            Some(7008) => Some(Ellipsoid::CLARKE1866),
            Some(7001) => Some(Ellipsoid::AIRY1830),
            Some(7035) => Some(Ellipsoid::sphere(6_371_000.0)),
            Some(7048) => Some(Ellipsoid::sphere(6_371_007.0)),
            None => None,
            Some(c) => {
                if self.dbl(gt::GEOG_SEMI_MAJOR_AXIS).is_none() {
                    return Err(unsupported(
                        format!("ellipsoid EPSG:{c}"),
                        "unknown ellipsoid code without its axes",
                    ));
                }
                None
            }
        })
    }

    /// A geographic model (degrees only).
    fn geographic(&self) -> Result<MapCrs, CrsError> {
        let name = match self.code(gt::GEOGRAPHIC_TYPE) {
            Some(g) => format!("EPSG:{g}"),
            None => "user-defined geographic".into(),
        };
        let ellipsoid = self.ellipsoid()?;
        if let Some(u) = self.short(GEOG_ANGULAR_UNITS) {
            if u != 9102 && u != 9122 {
                return Err(unsupported(
                    name,
                    format!("angular unit code {u} (only degrees, 9102)"),
                ));
            }
        }
        Ok(MapCrs {
            projection: Projection::Geographic,
            ellipsoid,
            unit_m: 1.0,
            name,
        })
    }

    /// ProjLinearUnitsGeoKey: metres per unit.
    fn linear_unit_m(&self) -> Result<f64, CrsError> {
        match self.short(gt::PROJ_LINEAR_UNITS) {
            None | Some(9001) => Ok(1.0),
            Some(9002) => Ok(M_PER_FT),
            Some(9003) => Ok(M_PER_US_FT),
            Some(USER_DEFINED) => self.dbl(PROJ_LINEAR_UNIT_SIZE).ok_or_else(|| {
                CrsError::Invalid(
                    "user-defined linear unit without ProjLinearUnitSizeGeoKey".into(),
                )
            }),
            Some(u) => Err(unsupported(
                format!("linear unit code {u}"),
                "only metre (9001), foot (9002) and US survey foot (9003)",
            )),
        }
    }

    /// A user-defined projection from ProjCoordTransGeoKey and its parameters.
    fn projection(&self) -> Result<Projection, CrsError> {
        let ct = self.short(gt::PROJ_COORD_TRANS).ok_or_else(|| {
            CrsError::Invalid(format!(
                "a user-defined projected CRS without ProjCoordTransGeoKey ({})",
                self.describe()
            ))
        })?;
        match ct {
            1 => self.transverse_mercator(),
            8 => self.lambert_2sp(),
            9 => self.lambert_1sp(),
            11 => self.albers(),
            other => Err(unsupported(
                format!("ProjCoordTrans {other} ({})", coord_trans_name(other)),
                "this projection method is not implemented",
            )),
        }
    }

    /// The longitude of the natural or false origin or of the centre.
    fn lon0(&self, what: &str) -> Result<f64, CrsError> {
        self.first(&[
            gt::PROJ_NAT_ORIGIN_LONG,
            gt::PROJ_FALSE_ORIGIN_LONG,
            gt::PROJ_CENTER_LONG,
        ])
        .ok_or_else(|| CrsError::Invalid(format!("{what} without a central meridian")))
    }

    /// Easting and northing of the natural origin, or of the false origin.
    fn false_origin_natural_first(&self) -> (f64, f64) {
        (
            self.first(&[gt::PROJ_FALSE_EASTING, PROJ_FALSE_ORIGIN_EASTING])
                .unwrap_or(0.0),
            self.first(&[gt::PROJ_FALSE_NORTHING, PROJ_FALSE_ORIGIN_NORTHING])
                .unwrap_or(0.0),
        )
    }

    fn transverse_mercator(&self) -> Result<Projection, CrsError> {
        Ok(Projection::TransverseMercator {
            lat0_deg: self
                .first(&[gt::PROJ_NAT_ORIGIN_LAT, gt::PROJ_FALSE_ORIGIN_LAT])
                .unwrap_or(0.0),
            lon0_deg: self.lon0("transverse Mercator")?,
            k0: self
                .first(&[gt::PROJ_SCALE_AT_NAT_ORIGIN, PROJ_SCALE_AT_CENTER])
                .unwrap_or(1.0),
            false_easting: self.first(&[gt::PROJ_FALSE_EASTING]).unwrap_or(0.0),
            false_northing: self.first(&[gt::PROJ_FALSE_NORTHING]).unwrap_or(0.0),
        })
    }

    fn lambert_2sp(&self) -> Result<Projection, CrsError> {
        Ok(Projection::LambertConic2sp {
            lat1_deg: self.need(&[gt::PROJ_STD_PARALLEL1], "first standard parallel")?,
            lat2_deg: self.need(&[gt::PROJ_STD_PARALLEL2], "second standard parallel")?,
            lat0_deg: self
                .first(&[gt::PROJ_FALSE_ORIGIN_LAT, gt::PROJ_NAT_ORIGIN_LAT])
                .ok_or_else(|| {
                    CrsError::Invalid("Lambert 2SP without a latitude of origin".into())
                })?,
            lon0_deg: self
                .first(&[
                    gt::PROJ_FALSE_ORIGIN_LONG,
                    gt::PROJ_NAT_ORIGIN_LONG,
                    gt::PROJ_CENTER_LONG,
                ])
                .ok_or_else(|| {
                    CrsError::Invalid("Lambert 2SP without a longitude of origin".into())
                })?,
            false_easting: self
                .first(&[PROJ_FALSE_ORIGIN_EASTING, gt::PROJ_FALSE_EASTING])
                .unwrap_or(0.0),
            false_northing: self
                .first(&[PROJ_FALSE_ORIGIN_NORTHING, gt::PROJ_FALSE_NORTHING])
                .unwrap_or(0.0),
        })
    }

    fn lambert_1sp(&self) -> Result<Projection, CrsError> {
        let (false_easting, false_northing) = self.false_origin_natural_first();
        Ok(Projection::LambertConic1sp {
            lat0_deg: self
                .first(&[gt::PROJ_NAT_ORIGIN_LAT, gt::PROJ_FALSE_ORIGIN_LAT])
                .ok_or_else(|| {
                    CrsError::Invalid("Lambert 1SP without a latitude of origin".into())
                })?,
            lon0_deg: self.lon0("Lambert 1SP").map_err(|_| {
                CrsError::Invalid("Lambert 1SP without a longitude of origin".into())
            })?,
            k0: self.first(&[gt::PROJ_SCALE_AT_NAT_ORIGIN]).unwrap_or(1.0),
            false_easting,
            false_northing,
        })
    }

    fn albers(&self) -> Result<Projection, CrsError> {
        let (false_easting, false_northing) = self.false_origin_natural_first();
        Ok(Projection::AlbersEqualArea {
            lat1_deg: self.need(&[gt::PROJ_STD_PARALLEL1], "first standard parallel")?,
            lat2_deg: self.need(&[gt::PROJ_STD_PARALLEL2], "second standard parallel")?,
            lat0_deg: self
                .first(&[
                    gt::PROJ_NAT_ORIGIN_LAT,
                    gt::PROJ_FALSE_ORIGIN_LAT,
                    PROJ_CENTER_LAT,
                ])
                .unwrap_or(0.0),
            lon0_deg: self.lon0("Albers")?,
            false_easting,
            false_northing,
        })
    }
}

impl MapCrs {
    /// The CRS described by a GeoTIFF's GeoKeys.
    pub fn from_geokeys(keys: &BTreeMap<u16, GeoKey>) -> Result<MapCrs, CrsError> {
        if keys.is_empty() {
            return Err(CrsError::Invalid(
                "no GeoKeys: the file does not say its CRS".into(),
            ));
        }
        let k = Keys(keys);
        if k.model()? == Some(2) {
            return k.geographic();
        }
        if let Some(pcs) = k.code(gt::PROJECTED_CS_TYPE) {
            return MapCrs::from_epsg(pcs as u32);
        }
        if let Some(p) = k.code(gt::PROJECTION) {
            return Err(unsupported(
                format!("ProjectionGeoKey {p}"),
                "coded projections (ProjectionGeoKey) are not decoded; use a ProjectedCSType EPSG code or user-defined parameters",
            ));
        }
        let unit_m = k.linear_unit_m()?;
        let projection = k.projection()?;
        let crs = MapCrs {
            projection,
            ellipsoid: k.ellipsoid()?,
            unit_m,
            name: "user-defined".into(),
        };
        crs.transform()?;
        Ok(crs)
    }
}
