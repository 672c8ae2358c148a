//! Local east-north coordinates about a geographic origin, and the conversion to WGS84
//! latitude/longitude: the transverse Mercator on WGS84 with its central meridian through the
//! origin, scale 1 there, and its false origin at the origin (local (0, 0) is the origin).
//!
//! This is the plane of the domain that the rasters and perimeters use too
//! (`FireWorld::plane_crs` in crates/sim, transformed by `proj4rs` in crates/io), so tracks,
//! rasters and perimeters share one geodesy; a test in crates/io checks the two agree to well
//! under a millimetre over a 30-km domain.
//!
//! The series are Krueger's to fourth order in the third flattening n, as in Karney (2011)
//! "Transverse Mercator with an accuracy of a few nanometers", J. Geodesy 85:475, eqs 7, 8, 11,
//! 12, 35-37 (PROJ's default `tmerc` uses the same series to sixth order): sub-millimetre within
//! a UTM zone, far better over a fire domain.

use crate::consts::{WGS84_A, WGS84_F};

/// A geographic origin for local east/north coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeoOrigin {
    /// Latitude of the origin, degrees north.
    pub lat_deg: f64,
    /// Longitude of the origin, degrees east.
    pub lon_deg: f64,
}

/// Krueger-series coefficients of the WGS84 transverse Mercator (Karney 2011, eqs 35-37, to n^4).
struct Krueger {
    /// Rectifying radius A, m.
    a_rect_m: f64,
    alpha: [f64; 4],
    beta: [f64; 4],
    delta: [f64; 4],
    /// First eccentricity.
    e: f64,
}

/// The WGS84 coefficients (a handful of products; cheap enough to form per call).
fn wgs84() -> Krueger {
    let f = WGS84_F;
    let n = f / (2.0 - f);
    let (n2, n3, n4) = (n * n, n * n * n, n * n * n * n);
    Krueger {
        a_rect_m: WGS84_A / (1.0 + n) * (1.0 + n2 / 4.0 + n4 / 64.0),
        alpha: [
            n / 2.0 - 2.0 * n2 / 3.0 + 5.0 * n3 / 16.0 + 41.0 * n4 / 180.0,
            13.0 * n2 / 48.0 - 3.0 * n3 / 5.0 + 557.0 * n4 / 1440.0,
            61.0 * n3 / 240.0 - 103.0 * n4 / 140.0,
            49561.0 * n4 / 161_280.0,
        ],
        beta: [
            n / 2.0 - 2.0 * n2 / 3.0 + 37.0 * n3 / 96.0 - n4 / 360.0,
            n2 / 48.0 + n3 / 15.0 - 437.0 * n4 / 1440.0,
            17.0 * n3 / 480.0 - 37.0 * n4 / 840.0,
            4397.0 * n4 / 161_280.0,
        ],
        delta: [
            2.0 * n - 2.0 * n2 / 3.0 - 2.0 * n3 + 116.0 * n4 / 45.0,
            7.0 * n2 / 3.0 - 8.0 * n3 / 5.0 - 227.0 * n4 / 45.0,
            56.0 * n3 / 15.0 - 136.0 * n4 / 35.0,
            4279.0 * n4 / 630.0,
        ],
        e: (f * (2.0 - f)).sqrt(),
    }
}

impl Krueger {
    /// Northing from the equator and easting from the central meridian (m, scale 1) of a
    /// latitude `phi` and a longitude offset `dlon` (rad).
    fn forward(&self, phi: f64, dlon: f64) -> (f64, f64) {
        let e = self.e;
        let t = (phi.sin().atanh() - e * (e * phi.sin()).atanh()).sinh();
        let xi_p = t.atan2(dlon.cos());
        let eta_p = (dlon.sin() / (1.0 + t * t).sqrt()).atanh();
        let (mut xi, mut eta) = (xi_p, eta_p);
        for (j, a) in self.alpha.iter().enumerate() {
            let k = 2.0 * (j + 1) as f64;
            xi += a * (k * xi_p).sin() * (k * eta_p).cosh();
            eta += a * (k * xi_p).cos() * (k * eta_p).sinh();
        }
        (self.a_rect_m * xi, self.a_rect_m * eta)
    }

    /// Latitude and longitude offset (rad) of a northing from the equator and an easting from
    /// the central meridian (m, scale 1).
    fn inverse(&self, north_m: f64, east_m: f64) -> (f64, f64) {
        let (xi, eta) = (north_m / self.a_rect_m, east_m / self.a_rect_m);
        let (mut xi_p, mut eta_p) = (xi, eta);
        for (j, b) in self.beta.iter().enumerate() {
            let k = 2.0 * (j + 1) as f64;
            xi_p -= b * (k * xi).sin() * (k * eta).cosh();
            eta_p -= b * (k * xi).cos() * (k * eta).sinh();
        }
        let chi = (xi_p.sin() / eta_p.cosh()).asin();
        let mut phi = chi;
        for (j, d) in self.delta.iter().enumerate() {
            phi += d * (2.0 * (j + 1) as f64 * chi).sin();
        }
        (phi, eta_p.sinh().atan2(xi_p.cos()))
    }
}

/// Wrap a longitude difference (rad) into [-pi, pi).
fn wrap_pi(x: f64) -> f64 {
    use std::f64::consts::PI;
    (x + PI).rem_euclid(2.0 * PI) - PI
}

impl GeoOrigin {
    /// Latitude and longitude (degrees) of a point `east_m`, `north_m` from the origin.
    pub fn to_lat_lon(&self, east_m: f64, north_m: f64) -> (f64, f64) {
        let k = wgs84();
        let (n0, _) = k.forward(self.lat_deg.to_radians(), 0.0);
        let (phi, dlon) = k.inverse(n0 + north_m, east_m);
        (phi.to_degrees(), self.lon_deg + dlon.to_degrees())
    }

    /// East and north offsets (m) of a latitude/longitude from the origin.
    pub fn to_enu(&self, lat_deg: f64, lon_deg: f64) -> (f64, f64) {
        let k = wgs84();
        let (n0, _) = k.forward(self.lat_deg.to_radians(), 0.0);
        let (n, e) = k.forward(
            lat_deg.to_radians(),
            wrap_pi((lon_deg - self.lon_deg).to_radians()),
        );
        (e, n - n0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_minute_of_latitude_is_about_one_nautical_mile() {
        let o = GeoOrigin {
            lat_deg: 45.0,
            lon_deg: 0.0,
        };
        let (e, n) = o.to_enu(45.0 + 1.0 / 60.0, 0.0);
        assert!(e.abs() < 1e-9);
        // 1' of latitude at 45 deg is 1852.2 m on WGS84.
        assert!((n - 1852.2).abs() < 1.0, "{n}");
    }

    #[test]
    fn enu_and_lat_lon_round_trip_to_a_micrometre() {
        let o = GeoOrigin {
            lat_deg: 28.62215,
            lon_deg: 102.071,
        };
        for (e0, n0) in [(4480.0, -2000.0), (-15_000.0, 15_000.0), (0.0, 0.0)] {
            let (lat, lon) = o.to_lat_lon(e0, n0);
            let (e, n) = o.to_enu(lat, lon);
            assert!((e - e0).abs() < 1e-6 && (n - n0).abs() < 1e-6, "{e} {n}");
        }
    }

    #[test]
    fn origin_on_the_equator_scaled_as_utm_matches_proj() {
        // `echo "-122.7 38.5" | cs2cs +proj=longlat +datum=WGS84 +to +proj=utm +zone=10
        // +datum=WGS84` (PROJ 9.1) -> 526159.389 4261336.060; UTM zone 10 is this plane about
        // (0 N, 123 W) scaled by 0.9996 with a false easting of 500 km.
        let o = GeoOrigin {
            lat_deg: 0.0,
            lon_deg: -123.0,
        };
        let (e, n) = o.to_enu(38.5, -122.7);
        let (x, y) = (500_000.0 + 0.9996 * e, 0.9996 * n);
        assert!(
            (x - 526_159.389).abs() < 0.002 && (y - 4_261_336.060).abs() < 0.002,
            "{x} {y}"
        );
    }
}
