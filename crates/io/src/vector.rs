//! Vector outputs for GIS: fire perimeters as GeoJSON polygons (traced on the cell edges of the
//! burnt cells, [`crate::rings`]), lines and points (aircraft tracks, drop lines) as GeoJSON and
//! KML, all in WGS84 longitude/latitude (RFC 7946). Tracks in KML carry a time per point
//! (`gx:Track`, KML 2.2 Google extensions) so that Google Earth's time slider plays them.

use crate::ascii_grid::GridGeo;
use crate::atomic::{write_atomic, IoError};
use crate::rings::cell_polygons;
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

/// Longest perimeter edge, m: a straight edge in the plane bows from the straight line between
/// its ends mapped to longitude and latitude by about tan(lat) L^2 / (8 R) (the transverse
/// Mercator's meridian convergence), 2 cm at 1 km and 45 deg: under the 1e-7 degree (1 cm)
/// rounding of the coordinates written.
pub const MAX_PERIMETER_EDGE_M: f64 = 1000.0;

/// Perimeters of the region burnt by each time in `times_s` (the cells whose arrival time is at
/// most that time; `arrival_s` south row first, `ncols * nrows`, non-finite = never burnt),
/// traced on the cell edges: one polygon per 4-connected set of burnt cells (cells touching at a
/// corner are two polygons sharing that point), shells counter-clockwise and holes (unburnt
/// islands) clockwise, every ring simple, edges at most [`MAX_PERIMETER_EDGE_M`]. The area
/// enclosed is the burnt cells' area exactly (see [`crate::rings`]).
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
    if !(geo.cell_m.is_finite() && geo.cell_m > 0.0) {
        return Err(format!("cell size {} m (must be > 0)", geo.cell_m));
    }
    let max_cells = ((MAX_PERIMETER_EDGE_M / geo.cell_m).floor() as usize).max(1);
    let corner = |(i, j): (i64, i64)| {
        (
            geo.xll_m + i as f64 * geo.cell_m,
            geo.yll_m + j as f64 * geo.cell_m,
        )
    };
    Ok(times_s
        .iter()
        .map(|&t| {
            let burnt: Vec<bool> = arrival_s.iter().map(|&a| a.is_finite() && a <= t).collect();
            cell_polygons(&burnt, geo.ncols, geo.nrows, max_cells)
                .iter()
                .map(|p| {
                    std::iter::once(&p.shell)
                        .chain(&p.holes)
                        .map(|r| r.iter().map(|&c| corner(c)).collect())
                        .collect()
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
/// (lon, lat) with `to_lon_lat`; each feature's properties are `properties` with `time_s` (the
/// map time, s), `area_m2` and `area_ha` (the area enclosed, in the grid's plane) and `polygons`.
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
            let area_m2: f64 = polys.iter().map(polygon_area).sum();
            let mut props = properties.clone();
            if let Value::Object(m) = &mut props {
                m.insert("time_s".into(), json!(t));
                m.insert("area_m2".into(), json!(area_m2));
                m.insert("area_ha".into(), json!(area_m2 / 1e4));
                m.insert("polygons".into(), json!(polys.len()));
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

/// How a feature is drawn in KML.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// An aircraft's track: a thin blue line (with an aircraft icon where it is timed).
    Track,
    /// A drop line: a thick red line.
    DropLine,
    /// A point of interest: a pin.
    Marker,
}

/// A line or point feature in (lon, lat, altitude m).
#[derive(Clone, Debug)]
pub struct Feature {
    /// Name.
    pub name: String,
    /// Points; one point makes a Point feature, more a LineString.
    pub coords: Vec<(f64, f64, f64)>,
    /// The time of each point, s of run time (a track; a `gx:Track` in KML, a `times_s`
    /// property in GeoJSON), or empty.
    pub times_s: Vec<f64>,
    /// Shown from this time on, s of run time (a drop line: a KML `TimeSpan` from its release),
    /// or None.
    pub begin_s: Option<f64>,
    /// How it is drawn in KML.
    pub style: Style,
    /// Text of its KML balloon (aircraft, times, load).
    pub description: String,
    /// Extra properties (GeoJSON), units in their names.
    pub properties: Value,
}

/// Write line and point features as GeoJSON; a feature's times become its `times_s` property.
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
            if !props.is_object() {
                props = json!({});
            }
            if let Value::Object(m) = &mut props {
                m.insert("name".into(), json!(f.name));
                if !f.times_s.is_empty() {
                    m.insert("times_s".into(), json!(f.times_s));
                }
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

/// The date and time that run time 0 stands for in KML (`when`, `TimeSpan`): 2000-01-01T00:00:00Z
/// (a scenario has no calendar time; Google Earth's slider needs one). Unix time, s.
pub const KML_EPOCH_UNIX_S: i64 = 946_684_800;

/// Run time `t_s` as an XML Schema dateTime in UTC after [`KML_EPOCH_UNIX_S`], to the
/// millisecond (whole seconds written without a fraction).
pub fn kml_time(t_s: f64) -> String {
    let ms = (t_s * 1000.0).round() as i64 + KML_EPOCH_UNIX_S * 1000;
    let (secs, milli) = (ms.div_euclid(1000), ms.rem_euclid(1000));
    let (days, sod) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Days since 1970-01-01 to the civil date (Hinnant's days_from_civil, inverted).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    let (h, mi, s) = (sod / 3600, sod / 60 % 60, sod % 60);
    if milli == 0 {
        format!("{y:04}-{m:02}-{d:02}T{h:02}:{mi:02}:{s:02}Z")
    } else {
        format!("{y:04}-{m:02}-{d:02}T{h:02}:{mi:02}:{s:02}.{milli:03}Z")
    }
}

/// Write line and point features as KML 2.2 (altitudes absolute, metres above sea level). A
/// feature with a time per point is a `gx:Track` (all `when`s, then as many `gx:coord`s), which
/// Google Earth's time slider plays; one with `begin_s` is shown from then on (`TimeSpan`). Run
/// time 0 is [`KML_EPOCH_UNIX_S`]. Tracks, drop lines and markers have their own styles.
pub fn write_kml(path: &Path, name: &str, features: &[Feature]) -> Result<(), IoError> {
    let mut k = String::new();
    let _ = write!(k, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\" xmlns:gx=\"http://www.google.com/kml/ext/2.2\">\n<Document><name>{}</name>\n<description>Run time 0 s is shown as {}.</description>\n", xml(name), kml_time(0.0));
    k.push_str("<Style id=\"track\"><IconStyle><scale>1.2</scale><Icon><href>http://maps.google.com/mapfiles/kml/shapes/airports.png</href></Icon></IconStyle><LineStyle><color>ffff8000</color><width>2</width></LineStyle></Style>\n");
    k.push_str("<Style id=\"drop\"><LineStyle><color>ff0000ff</color><width>6</width></LineStyle></Style>\n");
    k.push_str("<Style id=\"marker\"><IconStyle><color>ff00ffff</color></IconStyle></Style>\n");
    for f in features {
        let style = match f.style {
            Style::Track => "track",
            Style::DropLine => "drop",
            Style::Marker => "marker",
        };
        let _ = write!(
            k,
            "<Placemark><name>{}</name><description>{}</description><styleUrl>#{style}</styleUrl>",
            xml(&f.name),
            xml(&f.description)
        );
        if let Some(b) = f.begin_s {
            let _ = write!(k, "<TimeSpan><begin>{}</begin></TimeSpan>", kml_time(b));
        }
        let coords: Vec<String> = f
            .coords
            .iter()
            .map(|&(lon, lat, z)| format!("{lon:.7},{lat:.7},{z:.1}"))
            .collect();
        if f.coords.len() > 1 && f.times_s.len() == f.coords.len() {
            k.push_str("\n<gx:Track><altitudeMode>absolute</altitudeMode>\n");
            for &t in &f.times_s {
                let _ = writeln!(k, "<when>{}</when>", kml_time(t));
            }
            for &(lon, lat, z) in &f.coords {
                let _ = writeln!(k, "<gx:coord>{lon:.7} {lat:.7} {z:.1}</gx:coord>");
            }
            k.push_str("</gx:Track></Placemark>\n");
        } else if f.coords.len() == 1 {
            let _ = writeln!(k, "<Point><altitudeMode>absolute</altitudeMode><coordinates>{}</coordinates></Point></Placemark>", coords[0]);
        } else {
            let _ = writeln!(k, "<LineString><altitudeMode>absolute</altitudeMode><coordinates>{}</coordinates></LineString></Placemark>", coords.join(" "));
        }
    }
    k.push_str("</Document></kml>\n");
    write_atomic(path, k.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon_check::{check_multipolygon, multipolygon_area};
    use proptest::prelude::*;

    /// Every ring segment, walked cell edge by cell edge, has a burnt cell on its left and an
    /// unburnt cell (or the grid's edge) on its right: read off the mask, not the tracer.
    fn edges_separate_burnt_from_unburnt(
        polys: &[Polygon],
        burnt: &dyn Fn(i64, i64) -> bool,
        geo: &GridGeo,
    ) -> Result<usize, String> {
        let mut steps = 0;
        for r in polys.iter().flatten() {
            for w in r.windows(2) {
                let lat = |p: (f64, f64)| {
                    let (i, j) = (
                        (p.0 - geo.xll_m) / geo.cell_m,
                        (p.1 - geo.yll_m) / geo.cell_m,
                    );
                    if i.fract() != 0.0 || j.fract() != 0.0 {
                        return Err(format!("{p:?} is not a cell corner"));
                    }
                    Ok((i as i64, j as i64))
                };
                let (a, b) = (lat(w[0])?, lat(w[1])?);
                let (dx, dy) = ((b.0 - a.0).signum(), (b.1 - a.1).signum());
                if dx != 0 && dy != 0 {
                    return Err(format!("diagonal segment {:?}", w));
                }
                let mut p = a;
                while p != b {
                    // Cells left and right of the unit step from p along (dx, dy).
                    let (left, right) = match (dx, dy) {
                        (1, 0) => ((p.0, p.1), (p.0, p.1 - 1)),
                        (-1, 0) => ((p.0 - 1, p.1 - 1), (p.0 - 1, p.1)),
                        (0, 1) => ((p.0 - 1, p.1), (p.0, p.1)),
                        _ => ((p.0, p.1 - 1), (p.0 - 1, p.1 - 1)),
                    };
                    if !burnt(left.0, left.1) || burnt(right.0, right.1) {
                        return Err(format!("step from {p:?} along ({dx}, {dy})"));
                    }
                    p = (p.0 + dx, p.1 + dy);
                    steps += 1;
                }
            }
        }
        Ok(steps)
    }

    #[test]
    fn perimeter_of_a_circular_fire_encloses_exactly_its_burnt_cells() {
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
            let cells = a.iter().filter(|&&t| t <= r).count() as f64;
            assert_eq!(polygon_area(&p[k][0]), cells * 100.0);
            let want = std::f64::consts::PI * r * r;
            assert!((cells * 100.0 - want).abs() < 0.02 * want, "{cells} cells");
            assert!(signed_area(&p[k][0][0]) > 0.0);
            assert_eq!(check_multipolygon(&p[k]), vec![]);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]
        #[test]
        fn perimeters_of_random_burnt_masks_are_valid_and_enclose_the_burnt_area(
            ncols in 1usize..16,
            nrows in 1usize..16,
            cell_m in prop::sample::select(vec![1.0f64, 30.0, 60.0, 400.0]),
            density in 0u32..100,
            draws in prop::collection::vec((0u32..100, 0.0f64..100.0), 225),
            t_s in 0.0f64..100.0,
        ) {
            let geo = GridGeo { ncols, nrows, xll_m: -450.0, yll_m: 300.0, cell_m };
            let arrival: Vec<f64> = draws[..ncols * nrows]
                .iter()
                .map(|&(u, a)| if u < density { a } else { f64::INFINITY })
                .collect();
            let p = &perimeters(&arrival, &geo, &[t_s]).unwrap()[0];
            let burnt = |i: i64, j: i64| {
                i >= 0 && j >= 0 && (i as usize) < ncols && (j as usize) < nrows
                    && arrival[j as usize * ncols + i as usize] <= t_s
            };
            let n_burnt = arrival.iter().filter(|&&a| a <= t_s).count();
            let bad = check_multipolygon(p);
            prop_assert!(bad.is_empty(), "{:?}", bad.iter().map(|b| b.to_string()).collect::<Vec<_>>());
            prop_assert_eq!(multipolygon_area(p), n_burnt as f64 * cell_m * cell_m);
            let steps = edges_separate_burnt_from_unburnt(p, &burnt, &geo);
            prop_assert!(steps.is_ok(), "{:?}", steps);
            prop_assert_eq!(p.is_empty(), n_burnt == 0);
        }
    }

    #[test]
    fn kml_time_counts_from_the_epoch_in_utc() {
        assert_eq!(kml_time(0.0), "2000-01-01T00:00:00Z");
        assert_eq!(kml_time(86_400.0 + 3661.5), "2000-01-02T01:01:01.500Z");
        // 2000 is a leap year: day 59 is 29 February, day 366 is 1 January 2001.
        assert_eq!(kml_time(59.0 * 86_400.0), "2000-02-29T00:00:00Z");
        assert_eq!(kml_time(366.0 * 86_400.0), "2001-01-01T00:00:00Z");
    }

    /// Element names, and (`when`s, `gx:coord`s) per `gx:Track`.
    type KmlShape = (Vec<String>, Vec<(usize, usize)>);

    /// Element names with their `when` and `gx:coord` counts per `gx:Track`, if the document's
    /// tags balance and its text has no stray markup.
    fn kml_structure(s: &str) -> Result<KmlShape, String> {
        let mut stack: Vec<String> = Vec::new();
        let (mut names, mut tracks) = (Vec::new(), Vec::new());
        let mut rest = s;
        while let Some(lt) = rest.find('<') {
            let text = &rest[..lt];
            if text.contains('>')
                || text
                    .replace("&amp;", "")
                    .replace("&lt;", "")
                    .replace("&gt;", "")
                    .contains('&')
            {
                return Err(format!("stray markup in text {text:?}"));
            }
            let gt = rest[lt..].find('>').ok_or("unclosed tag")? + lt;
            let tag = &rest[lt + 1..gt];
            rest = &rest[gt + 1..];
            if tag.starts_with('?') {
                continue;
            }
            if let Some(name) = tag.strip_prefix('/') {
                let open = stack.pop().ok_or(format!("</{name}> closes nothing"))?;
                if open != name {
                    return Err(format!("<{open}> closed by </{name}>"));
                }
                continue;
            }
            let name = tag.split([' ', '/']).next().unwrap_or("").to_string();
            names.push(name.clone());
            match name.as_str() {
                "gx:Track" => tracks.push((0, 0)),
                "when" | "gx:coord" if stack.last().map(String::as_str) == Some("gx:Track") => {
                    let t = tracks.last_mut().ok_or("no track")?;
                    if name == "when" {
                        t.0 += 1
                    } else {
                        t.1 += 1
                    }
                }
                _ => {}
            }
            if !tag.ends_with('/') {
                stack.push(name);
            }
        }
        if !stack.is_empty() {
            return Err(format!("unclosed {stack:?}"));
        }
        Ok((names, tracks))
    }

    #[test]
    fn kml_tracks_have_a_when_per_coord_and_drop_lines_their_own_style() {
        let tmp_dir = tempfile::tempdir().unwrap();
        let dir = tmp_dir.path();
        let track = Feature {
            name: "heli <1>".into(),
            coords: vec![
                (102.0, 28.6, 2000.0),
                (102.01, 28.61, 2050.0),
                (102.02, 28.62, 2060.0),
            ],
            times_s: vec![0.0, 1.0, 2.0],
            begin_s: None,
            style: Style::Track,
            description: "load 2000 kg & more".into(),
            properties: json!({"kind": "track"}),
        };
        let drop = Feature {
            name: "heli drop 1".into(),
            coords: vec![(102.0, 28.6, 1900.0), (102.001, 28.6, 1900.0)],
            times_s: vec![],
            begin_s: Some(1.5),
            style: Style::DropLine,
            description: "released 1.5 s".into(),
            properties: json!({"kind": "drop line", "released_s": 1.5}),
        };
        write_features_geojson(&dir.join("t.geojson"), &[track.clone(), drop.clone()]).unwrap();
        let v: Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("t.geojson")).unwrap()).unwrap();
        assert_eq!(v["features"][0]["geometry"]["type"], "LineString");
        assert_eq!(v["features"][0]["geometry"]["coordinates"][1][0], 102.01);
        assert_eq!(v["features"][0]["properties"]["times_s"][2], 2.0);
        assert_eq!(v["features"][1]["properties"]["released_s"], 1.5);
        write_kml(&dir.join("t.kml"), "run", &[track, drop]).unwrap();
        let k = std::fs::read_to_string(dir.join("t.kml")).unwrap();
        let (names, tracks) = kml_structure(&k).unwrap();
        assert_eq!(tracks, vec![(3, 3)]);
        assert_eq!(names.iter().filter(|n| *n == "Placemark").count(), 2);
        assert!(k.contains("heli &lt;1&gt;") && k.contains("load 2000 kg &amp; more"));
        assert!(k.contains("<gx:coord>102.0100000 28.6100000 2050.0</gx:coord>"));
        assert!(k.contains("<when>2000-01-01T00:00:02Z</when>"));
        assert!(k.contains("<styleUrl>#drop</styleUrl><TimeSpan><begin>2000-01-01T00:00:01.500Z</begin></TimeSpan>"));
        // The checker itself refuses unbalanced documents.
        assert!(kml_structure("<a><b></a></b>").is_err());
        assert!(kml_structure("<a>x & y</a>").is_err());
    }
}
