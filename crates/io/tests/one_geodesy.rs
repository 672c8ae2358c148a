//! One geodesy for tracks, rasters and perimeters: `core::geo::GeoOrigin` (aircraft tracks,
//! hand-written Krueger series) and the domain plane the rasters and perimeters are written in
//! (transverse Mercator about the domain centre, scale 1, WGS84, through `proj4rs`) are the same
//! map.

use airattack_core::geo::GeoOrigin;
use airattack_io::proj::MapCrs;

/// The domain plane as `FireWorld::plane_crs` declares it.
fn plane(c: &GeoOrigin) -> MapCrs {
    MapCrs::domain_plane(c.lat_deg, c.lon_deg)
}

#[test]
fn geo_origin_and_the_plane_crs_agree_to_a_millimetre_over_a_30_km_domain() {
    // The Tubbs domain centre, a mid-latitude one far from Greenwich and one near the equator.
    let centres = [
        GeoOrigin {
            lat_deg: 38.53,
            lon_deg: -122.66,
        },
        GeoOrigin {
            lat_deg: 61.2,
            lon_deg: 150.5,
        },
        GeoOrigin {
            lat_deg: -2.5,
            lon_deg: 10.0,
        },
    ];
    let mut worst_m: f64 = 0.0;
    for c in &centres {
        let t = plane(c).transform().unwrap();
        for i in -6..=6 {
            for j in -6..=6 {
                let (e, n) = (i as f64 * 2_500.0, j as f64 * 2_500.0);
                // Local -> lat/lon by each, and back by the other.
                let (lat, lon) = c.to_lat_lon(e, n);
                let (x, y) = t.forward(lat, lon);
                worst_m = worst_m.max((x - e).hypot(y - n));
                let (lat2, lon2) = t.inverse(e, n);
                let (e2, n2) = c.to_enu(lat2, lon2);
                worst_m = worst_m.max((e2 - e).hypot(n2 - n));
            }
        }
    }
    println!("GeoOrigin vs the plane CRS: worst {worst_m:e} m");
    assert!(
        worst_m < 1e-3,
        "GeoOrigin and the plane CRS differ by {worst_m} m"
    );
}

#[test]
fn the_plane_origin_is_the_domain_centre() {
    let c = GeoOrigin {
        lat_deg: 38.53,
        lon_deg: -122.66,
    };
    let (x, y) = plane(&c).forward(c.lat_deg, c.lon_deg);
    let (e, n) = c.to_enu(c.lat_deg, c.lon_deg);
    assert!(x.abs() < 1e-9 && y.abs() < 1e-9 && e.abs() < 1e-9 && n.abs() < 1e-9);
}
