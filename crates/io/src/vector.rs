//! Vector outputs for GIS: fire perimeters as GeoJSON polygons (marching squares on the
//! arrival-time field), lines and points (aircraft tracks, drop lines) as GeoJSON and KML, all in
//! WGS84 longitude/latitude (RFC 7946).

use crate::ascii_grid::GridGeo;
use crate::atomic::{write_atomic, IoError};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::Path;

/// A closed ring of (x, y) points in the grid's CRS, m.
pub type Ring = Vec<(f64, f64)>;
/// A polygon: exterior ring then holes.
pub type Polygon = Vec<Ring>;

fn signed_area(r: &Ring) -> f64 {
    r.windows(2)
        .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
        .sum::<f64>()
        / 2.0
}

/// Perimeters of the region burnt by each time in `times_s`: polygons (exterior counter-clockwise,
/// holes clockwise) traced by marching squares with linear interpolation on `arrival_s` (south row
/// first, `ncols * nrows`; non-finite = never burnt).
pub fn perimeters(
    arrival_s: &[f64],
    geo: &GridGeo,
    times_s: &[f64],
) -> Result<Vec<Vec<Polygon>>, String> {
    if arrival_s.len() != geo.ncols * geo.nrows {
        return Err(format!(
            "{} arrival values for {} x {} cells",
            arrival_s.len(),
            geo.ncols,
            geo.nrows
        ));
    }
    // Burnt by t  <=>  -arrival >= -t. Never-burnt cells sit far below any threshold.
    let v: Vec<f64> = arrival_s
        .iter()
        .map(|&t| if t.is_finite() { -t } else { -1e15 })
        .collect();
    let b = contour::ContourBuilder::new(geo.ncols, geo.nrows, true)
        .x_origin(geo.xll_m)
        .y_origin(geo.yll_m)
        .x_step(geo.cell_m)
        .y_step(geo.cell_m);
    let thresholds: Vec<f64> = times_s.iter().map(|t| -t).collect();
    let cs = b.contours(&v, &thresholds).map_err(|e| format!("{e:?}"))?;
    Ok(cs
        .iter()
        .map(|c| {
            c.geometry()
                .0
                .iter()
                .map(|poly| {
                    let mut rings: Vec<Ring> =
                        vec![poly.exterior().0.iter().map(|p| (p.x, p.y)).collect()];
                    rings.extend(
                        poly.interiors()
                            .iter()
                            .map(|r| r.0.iter().map(|p| (p.x, p.y)).collect::<Ring>()),
                    );
                    for (n, r) in rings.iter_mut().enumerate() {
                        let ccw = signed_area(r) > 0.0;
                        if (n == 0) != ccw {
                            r.reverse();
                        }
                    }
                    rings
                })
                .collect()
        })
        .collect())
}

/// Area of a polygon (exterior minus holes), m^2.
pub fn polygon_area(p: &Polygon) -> f64 {
    p.iter()
        .enumerate()
        .map(|(n, r)| {
            if n == 0 {
                signed_area(r).abs()
            } else {
                -signed_area(r).abs()
            }
        })
        .sum()
}

fn round7(v: f64) -> f64 {
    (v * 1e7).round() / 1e7
}

/// Write perimeters (one MultiPolygon feature per time) as GeoJSON, converting grid metres to
/// (lon, lat) with `to_lon_lat`.
pub fn write_perimeters_geojson(
    path: &Path,
    times_s: &[f64],
    perims: &[Vec<Polygon>],
    to_lon_lat: &dyn Fn(f64, f64) -> (f64, f64),
    properties: &Value,
) -> Result<(), IoError> {
    let features: Vec<Value> = times_s
        .iter()
        .zip(perims)
        .map(|(t, polys)| {
            let coords: Vec<Value> = polys
                .iter()
                .map(|p| {
                    Value::Array(
                        p.iter()
                            .map(|r| {
                                Value::Array(
                                    r.iter()
                                        .map(|&(x, y)| {
                                            let (lon, lat) = to_lon_lat(x, y);
                                            json!([round7(lon), round7(lat)])
                                        })
                                        .collect(),
                                )
                            })
                            .collect(),
                    )
                })
                .collect();
            let mut props = properties.clone();
            if let Value::Object(m) = &mut props {
                m.insert("t_s".into(), json!(t));
                m.insert("area_m2".into(), json!(polys.iter().map(polygon_area).sum::<f64>()));
            }
            json!({"type": "Feature", "properties": props, "geometry": {"type": "MultiPolygon", "coordinates": coords}})
        })
        .collect();
    let doc = json!({"type": "FeatureCollection", "features": features});
    write_atomic(
        path,
        serde_json::to_string(&doc).unwrap_or_default().as_bytes(),
    )
}

/// A line or point feature in (lon, lat, altitude m).
#[derive(Clone, Debug)]
pub struct Feature {
    /// Name.
    pub name: String,
    /// Points; one point makes a Point feature, more a LineString.
    pub coords: Vec<(f64, f64, f64)>,
    /// Extra properties.
    pub properties: Value,
}

/// Write line and point features as GeoJSON.
pub fn write_features_geojson(path: &Path, features: &[Feature]) -> Result<(), IoError> {
    let fs: Vec<Value> = features
        .iter()
        .map(|f| {
            let pts: Vec<Value> = f
                .coords
                .iter()
                .map(|&(lon, lat, z)| json!([round7(lon), round7(lat), (z * 10.0).round() / 10.0]))
                .collect();
            let geom = if pts.len() == 1 {
                json!({"type": "Point", "coordinates": pts[0]})
            } else {
                json!({"type": "LineString", "coordinates": pts})
            };
            let mut props = f.properties.clone();
            if let Value::Object(m) = &mut props {
                m.insert("name".into(), json!(f.name));
            } else {
                props = json!({"name": f.name});
            }
            json!({"type": "Feature", "properties": props, "geometry": geom})
        })
        .collect();
    write_atomic(
        path,
        serde_json::to_string(&json!({"type": "FeatureCollection", "features": fs}))
            .unwrap_or_default()
            .as_bytes(),
    )
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Write line and point features as KML (altitudes absolute, metres above sea level).
pub fn write_kml(path: &Path, name: &str, features: &[Feature]) -> Result<(), IoError> {
    let mut k = String::new();
    let _ = write!(k, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\"><Document><name>{}</name>\n", xml(name));
    k.push_str("<Style id=\"track\"><LineStyle><color>ffff8000</color><width>2</width></LineStyle></Style>\n");
    for f in features {
        let coords: String = f
            .coords
            .iter()
            .map(|&(lon, lat, z)| format!("{:.7},{:.7},{:.1}", lon, lat, z))
            .collect::<Vec<_>>()
            .join(" ");
        if f.coords.len() == 1 {
            let _ = writeln!(k, "<Placemark><name>{}</name><Point><altitudeMode>absolute</altitudeMode><coordinates>{coords}</coordinates></Point></Placemark>", xml(&f.name));
        } else {
            let _ = writeln!(k, "<Placemark><name>{}</name><styleUrl>#track</styleUrl><LineString><altitudeMode>absolute</altitudeMode><coordinates>{coords}</coordinates></LineString></Placemark>", xml(&f.name));
        }
    }
    k.push_str("</Document></kml>\n");
    write_atomic(path, k.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perimeter_of_a_circular_fire_encloses_its_area() {
        // Arrival = distance from the centre / 1 m/s on 100 x 100 cells of 10 m.
        let geo = GridGeo {
            ncols: 100,
            nrows: 100,
            xll_m: -500.0,
            yll_m: -500.0,
            cell_m: 10.0,
        };
        let mut a = vec![f64::INFINITY; 100 * 100];
        for j in 0..100 {
            for i in 0..100 {
                let (x, y) = (-495.0 + 10.0 * i as f64, -495.0 + 10.0 * j as f64);
                let r = (x * x + y * y).sqrt();
                if r < 400.0 {
                    a[j * 100 + i] = r;
                }
            }
        }
        let p = perimeters(&a, &geo, &[200.0, 300.0]).unwrap();
        for (k, r) in [(0, 200.0f64), (1, 300.0)] {
            assert_eq!(p[k].len(), 1);
            let area: f64 = polygon_area(&p[k][0]);
            let want = std::f64::consts::PI * r * r;
            assert!((area - want).abs() < 0.02 * want, "{area} vs {want}");
            assert!(signed_area(&p[k][0][0]) > 0.0);
        }
    }

    #[test]
    fn geojson_and_kml_are_written_in_lon_lat() {
        let tmp_dir = tempfile::tempdir().unwrap();
        let dir = tmp_dir.path();
        let f = Feature {
            name: "heli <1>".into(),
            coords: vec![(102.0, 28.6, 2000.0), (102.01, 28.61, 2050.0)],
            properties: json!({"kind": "track"}),
        };
        write_features_geojson(&dir.join("t.geojson"), std::slice::from_ref(&f)).unwrap();
        let v: Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("t.geojson")).unwrap()).unwrap();
        assert_eq!(v["features"][0]["geometry"]["type"], "LineString");
        assert_eq!(v["features"][0]["geometry"]["coordinates"][1][0], 102.01);
        write_kml(&dir.join("t.kml"), "run", &[f]).unwrap();
        let k = std::fs::read_to_string(dir.join("t.kml")).unwrap();
        assert!(k.contains("heli &lt;1&gt;") && k.contains("102.0100000,28.6100000,2050.0"));
    }
}
