//! Worked examples (Snyder 1987, IOGP Guidance Note 7-2, PROJ) and refusals.
use super::*;
use crate::geotiff::{self, GeoKey};
use std::collections::BTreeMap;

fn crs(p: Projection, e: Ellipsoid) -> MapCrs {
    MapCrs {
        projection: p,
        ellipsoid: e,
        unit_m: 1.0,
        name: "test".into(),
    }
}

fn dms(d: f64, m: f64, s: f64) -> f64 {
    d.signum() * (d.abs() + m / 60.0 + s / 3600.0)
}

#[test]
fn lambert_2sp_on_the_ellipsoid_matches_snyder_worked_example() {
    // Snyder (1987) p. 296: Clarke 1866, phi1 33, phi2 45, phi0 23, lambda0 -96;
    // (35 N, 75 W) -> x = 1,894,410.9 m, y = 1,564,649.5 m.
    let c = crs(
        Projection::LambertConic2sp {
            lat1_deg: 33.0,
            lat2_deg: 45.0,
            lat0_deg: 23.0,
            lon0_deg: -96.0,
            false_easting: 0.0,
            false_northing: 0.0,
        },
        Ellipsoid::CLARKE1866,
    );
    let (x, y) = c.forward(35.0, -75.0);
    assert!(
        (x - 1_894_410.9).abs() < 0.1 && (y - 1_564_649.5).abs() < 0.1,
        "{x} {y}"
    );
    let (lat, lon) = c.inverse(x, y);
    assert!((lat - 35.0).abs() < 1e-10 && (lon + 75.0).abs() < 1e-10);
}

#[test]
fn lambert_2sp_on_the_sphere_matches_snyder_worked_example() {
    // Snyder (1987) p. 295: R = 1, same parallels: x = 0.2966785, y = 0.2462112 (scaled by
    // 6.4e6 here so the sphere is Earth-sized).
    let r = 6.4e6;
    let c = crs(
        Projection::LambertConic2sp {
            lat1_deg: 33.0,
            lat2_deg: 45.0,
            lat0_deg: 23.0,
            lon0_deg: -96.0,
            false_easting: 0.0,
            false_northing: 0.0,
        },
        Ellipsoid::sphere(r),
    );
    let (x, y) = c.forward(35.0, -75.0);
    assert!((x / r - 0.296_678_5).abs() < 1e-7 && (y / r - 0.246_211_2).abs() < 1e-7);
    let (lat, lon) = c.inverse(x, y);
    assert!((lat - 35.0).abs() < 1e-10 && (lon + 75.0).abs() < 1e-10);
}

#[test]
fn lambert_1sp_matches_the_epsg_jamaica_example() {
    // IOGP Guidance Note 7-2, method 9801: JAD69 / Jamaica National Grid;
    // 17d55'55.80"N 76d56'37.26"W -> E 255966.58, N 142493.51.
    let c = crs(
        Projection::LambertConic1sp {
            lat0_deg: 18.0,
            lon0_deg: -77.0,
            k0: 1.0,
            false_easting: 250_000.0,
            false_northing: 150_000.0,
        },
        Ellipsoid::CLARKE1866,
    );
    let (lat, lon) = (dms(17.0, 55.0, 55.80), -dms(76.0, 56.0, 37.26));
    let (x, y) = c.forward(lat, lon);
    assert!(
        (x - 255_966.58).abs() < 0.01 && (y - 142_493.51).abs() < 0.01,
        "{x} {y}"
    );
    let (la, lo) = c.inverse(x, y);
    assert!((la - lat).abs() < 1e-10 && (lo - lon).abs() < 1e-10);
}

#[test]
fn lambert_2sp_in_us_feet_matches_the_epsg_texas_example() {
    // IOGP Guidance Note 7-2, method 9802: NAD27 / Texas South Central (Clarke 1866),
    // 28d30'N 96dW -> E 2963503.91 ftUS, N 254759.80 ftUS.
    let c = MapCrs {
        projection: Projection::LambertConic2sp {
            lat1_deg: dms(28.0, 23.0, 0.0),
            lat2_deg: dms(30.0, 17.0, 0.0),
            lat0_deg: dms(27.0, 50.0, 0.0),
            lon0_deg: -99.0,
            false_easting: 2_000_000.0,
            false_northing: 0.0,
        },
        ellipsoid: Ellipsoid::CLARKE1866,
        unit_m: 1200.0 / 3937.0,
        name: "test".into(),
    };
    let (x, y) = c.forward(28.5, -96.0);
    assert!(
        (x - 2_963_503.91).abs() < 0.01 && (y - 254_759.80).abs() < 0.01,
        "{x} {y}"
    );
}

#[test]
fn transverse_mercator_matches_snyder_and_the_british_national_grid() {
    // Snyder (1987) p. 269: Clarke 1866, k0 0.9996, lambda0 -75, (40.5 N, 73.5 W) ->
    // x = 127,106.5, y = 4,484,124.4 (Snyder's series; PROJ's exact value 127106.467,
    // 4484124.434).
    let c = crs(
        Projection::TransverseMercator {
            lat0_deg: 0.0,
            lon0_deg: -75.0,
            k0: 0.9996,
            false_easting: 0.0,
            false_northing: 0.0,
        },
        Ellipsoid::CLARKE1866,
    );
    let (x, y) = c.forward(40.5, -73.5);
    assert!(
        (x - 127_106.467).abs() < 0.005 && (y - 4_484_124.434).abs() < 0.005,
        "{x} {y}"
    );
    // IOGP Guidance Note 7-2, method 9807: OSGB 1936 / British National Grid (Airy 1830),
    // 50d30'N 0d30'E -> E 577274.99, N 69740.50.
    let bng = crs(
        Projection::TransverseMercator {
            lat0_deg: 49.0,
            lon0_deg: -2.0,
            k0: 0.999_601_271_7,
            false_easting: 400_000.0,
            false_northing: -100_000.0,
        },
        Ellipsoid::AIRY1830,
    );
    let (e, n) = bng.forward(50.5, 0.5);
    assert!(
        (e - 577_274.99).abs() < 0.01 && (n - 69_740.50).abs() < 0.01,
        "{e} {n}"
    );
    let (lat, lon) = bng.inverse(e, n);
    assert!(
        (lat - 50.5).abs() < 1e-9 && (lon - 0.5).abs() < 1e-9,
        "{lat} {lon}"
    );
}

#[test]
fn albers_matches_snyder_worked_example() {
    // Snyder (1987) p. 292: Clarke 1866, phi1 29.5, phi2 45.5, phi0 23, lambda0 -96;
    // (35 N, 75 W) -> x = 1,885,472.7, y = 1,535,925.0.
    let c = crs(
        Projection::AlbersEqualArea {
            lat1_deg: 29.5,
            lat2_deg: 45.5,
            lat0_deg: 23.0,
            lon0_deg: -96.0,
            false_easting: 0.0,
            false_northing: 0.0,
        },
        Ellipsoid::CLARKE1866,
    );
    let (x, y) = c.forward(35.0, -75.0);
    assert!(
        (x - 1_885_472.7).abs() < 0.1 && (y - 1_535_925.0).abs() < 0.1,
        "{x} {y}"
    );
    let (lat, lon) = c.inverse(x, y);
    assert!(
        (lat - 35.0).abs() < 1e-9 && (lon + 75.0).abs() < 1e-9,
        "{lat} {lon}"
    );
}

#[test]
fn utm_zones_round_trip_to_sub_millimetre_across_the_zone() {
    for code in [32610u32, 32733, 26910, 25832] {
        let c = MapCrs::from_epsg(code).unwrap();
        let Projection::TransverseMercator {
            lon0_deg,
            false_northing,
            ..
        } = c.projection
        else {
            panic!("UTM is transverse Mercator");
        };
        let lat_sign = if false_northing > 0.0 { -1.0 } else { 1.0 };
        for dlat in [0.5, 20.0, 45.0, 70.0] {
            for dlon in [-3.0, -1.0, 0.0, 2.5, 3.0] {
                let (lat, lon) = (lat_sign * dlat, lon0_deg + dlon);
                let (x, y) = c.forward(lat, lon);
                let (la, lo) = c.inverse(x, y);
                // 1e-8 degrees is about a millimetre.
                assert!(
                    (la - lat).abs() < 1e-8 && (lo - lon).abs() < 1e-8,
                    "{code} {lat} {lon}"
                );
            }
        }
    }
}

#[test]
fn utm_point_matches_proj() {
    // `echo "-122.7 38.5" | cs2cs +proj=longlat +datum=WGS84 +to +proj=utm +zone=10
    // +datum=WGS84` (PROJ 9.1, independent of this code) -> 526159.389 4261336.060.
    let c = MapCrs::from_epsg(32610).unwrap();
    let (x, y) = c.forward(38.5, -122.7);
    assert!(
        (x - 526_159.389).abs() < 0.002 && (y - 4_261_336.060).abs() < 0.002,
        "{x} {y}"
    );
}

#[test]
fn tubbs_sphere_lambert_places_the_readme_ignition() {
    // The Tubbs README: x = 6938, y = 343607 is about 38.5929 N, 122.6201 W.
    let c = MapCrs::from_proj4(
        "+proj=lcc +lat_0=35.5 +lon_0=-122.7 +lat_1=35.5 +lat_2=41.5 +x_0=0 +y_0=0 +R=6371200 +units=m +no_defs",
    )
    .unwrap();
    let (lat, lon) = c.inverse(6938.0, 343_607.0);
    assert!(
        (lat - 38.5929).abs() < 5e-5 && (lon + 122.6201).abs() < 5e-5,
        "{lat} {lon}"
    );
    let (x, y) = c.forward(lat, lon);
    assert!((x - 6938.0).abs() < 1e-6 && (y - 343_607.0).abs() < 1e-6);
}

#[test]
fn wkt_and_proj_strings_and_epsg_codes_describe_the_same_crs() {
    let wkt = r#"PROJCS["NAD83 / Conus Albers",GEOGCS["NAD83",DATUM["North_American_Datum_1983",SPHEROID["GRS 1980",6378137,298.257222101,AUTHORITY["EPSG","7019"]]],PRIMEM["Greenwich",0],UNIT["degree",0.0174532925199433]],PROJECTION["Albers_Conic_Equal_Area"],PARAMETER["latitude_of_center",23],PARAMETER["longitude_of_center",-96],PARAMETER["standard_parallel_1",29.5],PARAMETER["standard_parallel_2",45.5],PARAMETER["false_easting",0],PARAMETER["false_northing",0],UNIT["metre",1],AXIS["Easting",EAST],AXIS["Northing",NORTH]]"#;
    let a = MapCrs::parse(wkt).unwrap();
    let b = MapCrs::parse("EPSG:5070").unwrap();
    let c = MapCrs::parse(
        "+proj=aea +lat_1=29.5 +lat_2=45.5 +lat_0=23 +lon_0=-96 +x_0=0 +y_0=0 +datum=NAD83",
    )
    .unwrap();
    assert!(a.same_as(&b) && b.same_as(&c), "{a:?} {b:?} {c:?}");
    let utm_wkt = r#"PROJCS["WGS_1984_UTM_Zone_10N",GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]],PROJECTION["Transverse_Mercator"],PARAMETER["False_Easting",500000.0],PARAMETER["False_Northing",0.0],PARAMETER["Central_Meridian",-123.0],PARAMETER["Scale_Factor",0.9996],PARAMETER["Latitude_Of_Origin",0.0],UNIT["Meter",1.0]]"#;
    assert!(MapCrs::parse(utm_wkt)
        .unwrap()
        .same_as(&MapCrs::from_epsg(32610).unwrap()));
    assert!(!a.same_as(&MapCrs::from_epsg(32610).unwrap()));
}

#[test]
fn unsupported_crs_are_refused_with_their_name() {
    let e = MapCrs::parse("+proj=merc +lon_0=0")
        .unwrap_err()
        .to_string();
    assert!(e.contains("merc") && e.contains("supported"), "{e}");
    let e = MapCrs::from_epsg(26710).unwrap_err().to_string();
    assert!(e.contains("EPSG:26710") && e.contains("NAD27"), "{e}");
    let e = MapCrs::from_epsg(3857).unwrap_err().to_string();
    assert!(e.contains("EPSG:3857"), "{e}");
    let mut keys = BTreeMap::new();
    keys.insert(geotiff::GT_MODEL_TYPE, GeoKey::Short(1));
    keys.insert(geotiff::PROJECTED_CS_TYPE, GeoKey::Short(32767));
    keys.insert(geotiff::PROJ_COORD_TRANS, GeoKey::Short(15));
    keys.insert(geotiff::GEOGRAPHIC_TYPE, GeoKey::Short(4326));
    let e = MapCrs::from_geokeys(&keys).unwrap_err().to_string();
    assert!(e.contains("polar stereographic"), "{e}");
    assert!(MapCrs::parse("garbage").is_err());
    assert!(MapCrs::parse("PROJCS[\"x\", GEOGCS[").is_err());
}

#[test]
fn geokeys_of_airattack_local_tm_read_back_as_transverse_mercator_on_wgs84() {
    let mut keys = BTreeMap::new();
    keys.insert(geotiff::GT_MODEL_TYPE, GeoKey::Short(1));
    keys.insert(geotiff::GEOGRAPHIC_TYPE, GeoKey::Short(4326));
    keys.insert(geotiff::PROJECTED_CS_TYPE, GeoKey::Short(32767));
    keys.insert(geotiff::PROJECTION, GeoKey::Short(32767));
    keys.insert(geotiff::PROJ_COORD_TRANS, GeoKey::Short(1));
    keys.insert(geotiff::PROJ_LINEAR_UNITS, GeoKey::Short(9001));
    keys.insert(geotiff::PROJ_NAT_ORIGIN_LONG, GeoKey::Double(vec![102.0]));
    keys.insert(geotiff::PROJ_NAT_ORIGIN_LAT, GeoKey::Double(vec![28.6]));
    keys.insert(geotiff::PROJ_SCALE_AT_NAT_ORIGIN, GeoKey::Double(vec![1.0]));
    let c = MapCrs::from_geokeys(&keys).unwrap();
    assert_eq!(c.ellipsoid, Ellipsoid::WGS84);
    let (x, y) = c.forward(28.6, 102.0);
    assert!(x.abs() < 1e-6 && y.abs() < 1e-6);
}
