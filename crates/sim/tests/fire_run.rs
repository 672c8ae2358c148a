//! Fire runs through the scenario layer: built-ins parse, prescribed wind fields drive the fire.

use airattack_io::ascii_grid::{write_ascii_grid, GridGeo};
use airattack_sim::run::fire::run_fire;
use airattack_sim::scenario::builtin_list;
use airattack_sim::world::fire_world::build_fire;
use airattack_sim::Scenario;

#[test]
fn every_built_in_fire_scenario_parses_and_checks() {
    for (name, _) in builtin_list() {
        let s = Scenario::load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.name, name, "built-in name must match its file stem");
        if s.fuel.is_some() {
            build_fire(&s, name).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }
}

fn scenario(dir: &std::path::Path, wind: &str) -> Scenario {
    let text = format!(
        "name = \"w\"\n[domain]\nnx = 30\nny = 30\ncell_m = 20.0\n[fuel]\nthickness_m = 15.0\nload_kg_m2 = 3.0\nmoisture = 0.9\n{wind}\n[[ignition]]\nx_m = 300.0\ny_m = 300.0\n[run]\nduration_s = 600.0\n"
    );
    let p = dir.join("s.toml");
    std::fs::write(&p, text).unwrap();
    Scenario::load(p.to_str().unwrap()).unwrap()
}

#[test]
fn a_prescribed_wind_field_drives_the_fire_like_the_same_uniform_wind() {
    let tmp = tempfile::tempdir().expect("a temporary folder");
    let dir = tmp.path().to_path_buf();
    std::fs::create_dir_all(&dir).unwrap();
    let geo = GridGeo {
        ncols: 30,
        nrows: 30,
        xll_m: 0.0,
        yll_m: 0.0,
        cell_m: 20.0,
    };
    write_ascii_grid(&dir.join("u.asc"), &geo, -9999.0, |_, _| Some(5.0)).unwrap();
    write_ascii_grid(&dir.join("v.asc"), &geo, -9999.0, |_, _| Some(0.0)).unwrap();
    let run = |s: &Scenario| {
        let mut w = build_fire(s, "s.toml").unwrap();
        w.light_due(0.0, "s.toml").unwrap();
        while w.state.t_s < 600.0 {
            w.step(2.0, None).unwrap();
        }
        w.state
    };
    let field = run(&scenario(
        &dir,
        "[wind]\nu_10m_asc = \"u.asc\"\nv_10m_asc = \"v.asc\"",
    ));
    let uniform = run(&scenario(
        &dir,
        "[wind]\nspeed_10m_mps = 5.0\nfrom_deg = 270.0",
    ));
    assert_eq!(field.arrival_s, uniform.arrival_s);
    // The fire ran east, downwind.
    let d = airattack_core::Dims2::new(30, 30);
    assert!(field.arrival_s[d.idx(20, 15)] < field.arrival_s[d.idx(10, 15)]);
    // A field of the wrong size is refused with the field named.
    let small = GridGeo { ncols: 10, ..geo };
    write_ascii_grid(&dir.join("v.asc"), &small, -9999.0, |_, _| Some(0.0)).unwrap();
    let s = scenario(&dir, "[wind]\nu_10m_asc = \"u.asc\"\nv_10m_asc = \"v.asc\"");
    let err = build_fire(&s, "s.toml").err().unwrap().to_string();
    assert!(
        err.contains("wind.v_10m_asc") && err.contains("30 x 30"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// GeoKey `key` of a GeoKeyDirectory (tag 34735) with its doubles (tag 34736): (location,
/// value) where value is the SHORT itself or the first double.
fn geokey(dir: &[u16], dbl: &[f64], key: u16) -> Option<(u16, f64)> {
    assert_eq!(&dir[..3], &[1, 1, 0], "GeoKeyDirectory version 1.1.0");
    let n = dir[3] as usize;
    dir[4..4 + 4 * n].chunks(4).find(|e| e[0] == key).map(|e| {
        let v = match e[1] {
            0 => e[3] as f64,
            34736 => dbl[e[3] as usize],
            _ => f64::NAN,
        };
        (e[1], v)
    })
}

/// The GIS products of a fire run read back without the project's readers: the GeoTIFFs by the
/// `tiff` crate's decoder (raw tags 33550, 33922, 34735, 34736, 42113 and the pixels), the
/// arrival times against the ESRI ASCII grid parsed as text, the perimeters as plain JSON; each
/// perimeter vertex is put on the raster by the GeoTIFF's own georeferencing and must sit where
/// marching squares puts the perimeter time between two cell centres (to 1 % of a cell).
/// `gdalinfo`, where installed, must agree on the CRS and origin (skipped with a note otherwise).
#[test]
fn gis_outputs_read_back_independently_and_perimeters_sit_on_the_rasters() {
    use airattack_io::tiff::decoder::{Decoder, DecodingResult};
    use airattack_io::tiff::tags::Tag;
    let tmp = tempfile::tempdir().expect("a temporary folder");
    let dir = tmp.path().to_path_buf();
    std::fs::create_dir_all(&dir).unwrap();
    let (nx, ny, a) = (400usize, 400usize, 50.0f64);
    let (lat0, lon0) = (38.5, -122.7);
    // Spotting off: the perimeter checks below assume one compact burnt region (a vertex on a
    // burnt cell centre has an unburnt 4-neighbour), which isolated spot fires' saddles break.
    let text = format!(
        "name = \"gis\"\n[domain]\nnx = {nx}\nny = {ny}\ncell_m = {a}\ncenter_lat_deg = {lat0}\ncenter_lon_deg = {lon0}\n[fuel]\nthickness_m = 15.0\nload_kg_m2 = 3.0\nmoisture = 0.9\n[wind]\nspeed_10m_mps = 8.0\nfrom_deg = 20.0\n[[ignition]]\nx_m = 17000.0\ny_m = 18000.0\n[run]\nduration_s = 6000.0\nmap_times_s = [3000.0]\n[fire]\nspotting = false\n"
    );
    let p = dir.join("gis.toml");
    std::fs::write(&p, text).unwrap();
    let s = Scenario::load(p.to_str().unwrap()).unwrap();
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let summary = run_fire(&s, "gis.toml", &out, &mut |_| {}).unwrap();
    assert!(
        summary["burnt_area_ha"].as_f64().unwrap() > 20.0,
        "{summary}"
    );
    // A run without a landscape has no nodata figure.
    assert!(summary["nodata_fraction"].is_null());

    // GeoTIFF, by the tiff crate.
    let f = std::fs::File::open(out.join("arrival_time_s.tif")).unwrap();
    let mut dec = Decoder::new(std::io::BufReader::new(f)).unwrap();
    assert_eq!(dec.dimensions().unwrap(), (nx as u32, ny as u32));
    let scale = dec.get_tag_f64_vec(Tag::ModelPixelScaleTag).unwrap();
    let tie = dec.get_tag_f64_vec(Tag::ModelTiepointTag).unwrap();
    let keys = dec.get_tag_u16_vec(Tag::GeoKeyDirectoryTag).unwrap();
    let dbl = dec.get_tag_f64_vec(Tag::GeoDoubleParamsTag).unwrap();
    let nodata = dec.get_tag_ascii_string(Tag::GdalNodata).unwrap();
    assert_eq!(&scale[..2], &[a, a]);
    // Raster (0, 0) is the north-west corner of the domain, in m about its centre.
    assert_eq!(&tie[..2], &[0.0, 0.0]);
    assert_eq!(tie[3], -(nx as f64) * a / 2.0);
    assert_eq!(tie[4], ny as f64 * a / 2.0);
    assert_eq!(
        nodata.trim_end_matches('\0').parse::<f64>().unwrap(),
        -9999.0
    );
    let short = |k| geokey(&keys, &dbl, k).map(|(loc, v)| (loc == 0).then_some(v));
    assert_eq!(short(1024), Some(Some(1.0)), "GTModelType projected");
    assert_eq!(short(1025), Some(Some(1.0)), "RasterPixelIsArea");
    assert_eq!(short(2048), Some(Some(4326.0)), "WGS 84");
    assert_eq!(short(3075), Some(Some(1.0)), "CT_TransverseMercator");
    assert_eq!(short(3076), Some(Some(9001.0)), "metre");
    let double = |k| geokey(&keys, &dbl, k).map(|(_, v)| v);
    assert_eq!(double(3080), Some(lon0), "NatOriginLong");
    assert_eq!(double(3081), Some(lat0), "NatOriginLat");
    assert_eq!(double(3092), Some(1.0), "ScaleAtNatOrigin");
    assert_eq!(double(3082), Some(0.0));
    assert_eq!(double(3083), Some(0.0));
    let DecodingResult::F32(px) = dec.read_image().unwrap() else {
        panic!("arrival time is Float32");
    };
    assert_eq!(px.len(), nx * ny);
    // The same values as the ASCII grid, parsed as text (6 header lines, north row first).
    let asc = std::fs::read_to_string(out.join("arrival_time_s.asc")).unwrap();
    let vals: Vec<f64> = asc
        .lines()
        .skip(6)
        .flat_map(|l| l.split_whitespace().map(|v| v.parse::<f64>().unwrap()))
        .collect();
    assert_eq!(vals.len(), nx * ny);
    let mut burnt = 0;
    for (t, v) in px.iter().zip(&vals) {
        assert!((*t as f64 - v).abs() <= 1e-3 * v.abs().max(1.0), "{t} {v}");
        burnt += usize::from(*t != -9999.0);
    }
    assert!(burnt > 100);
    // Arrival at column i, row r from the top, as marching squares sees it (never burnt: far
    // below any threshold).
    let v_at = |i: usize, r: usize| {
        let t = px[r * nx + i] as f64;
        if t == -9999.0 {
            -1e15
        } else {
            -t
        }
    };

    // Perimeters: plain JSON, WGS84 longitude/latitude.
    let gj: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("perimeters.geojson")).unwrap())
            .unwrap();
    assert_eq!(gj["type"], "FeatureCollection");
    let plane = airattack_io::proj::MapCrs::parse(&format!(
        "+proj=tmerc +lat_0={lat0} +lon_0={lon0} +k=1 +x_0=0 +y_0=0 +datum=WGS84 +units=m"
    ))
    .unwrap();
    let mut checked = 0;
    let mut worst = 0.0f64;
    for feat in gj["features"].as_array().unwrap() {
        let t = feat["properties"]["t_s"].as_f64().unwrap();
        assert_eq!(feat["geometry"]["type"], "MultiPolygon");
        for poly in feat["geometry"]["coordinates"].as_array().unwrap() {
            for ring in poly.as_array().unwrap() {
                for pt in ring.as_array().unwrap() {
                    let (lon, lat) = (pt[0].as_f64().unwrap(), pt[1].as_f64().unwrap());
                    assert!((lon - lon0).abs() < 0.2 && (lat - lat0).abs() < 0.2, "{pt}");
                    let (e, n) = plane.forward(lat, lon);
                    // Centre-based raster coordinates (column, row from the top).
                    let c = (e - tie[3]) / a - 0.5;
                    let r = (tie[4] - n) / a - 0.5;
                    let on_col = (c - c.round()).abs() < 0.01;
                    let on_row = (r - r.round()).abs() < 0.01;
                    assert!(on_col || on_row, "{pt} at ({c}, {r})");
                    if on_col && on_row {
                        // At a cell centre: a burnt cell beside one that is not (yet).
                        let (i, j) = (c.round() as usize, r.round() as usize);
                        assert!(v_at(i, j) >= -t, "{pt}: cell ({i}, {j}) unburnt at {t}");
                        assert!(
                            [(i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)]
                                .iter()
                                .any(|&(x, y)| v_at(x, y) < -t),
                            "{pt}: cell ({i}, {j}) inside the perimeter of {t}"
                        );
                        checked += 1;
                        continue;
                    }
                    let (fixed, along) = if on_col { (c, r) } else { (r, c) };
                    let (k, lo) = (fixed.round() as usize, along.floor() as usize);
                    let (v0, v1) = if on_col {
                        (v_at(k, lo), v_at(k, lo + 1))
                    } else {
                        (v_at(lo, k), v_at(lo + 1, k))
                    };
                    let want = lo as f64 + (-t - v0) / (v1 - v0);
                    worst = worst.max((along - want).abs());
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 50, "{checked} vertices");
    assert!(
        worst < 0.01,
        "a perimeter vertex is {worst} cells off the raster's perimeter"
    );

    // GDAL, where installed, reads the same CRS and origin.
    match std::process::Command::new("gdalinfo")
        .arg(out.join("arrival_time_s.tif"))
        .output()
    {
        Ok(o) if o.status.success() => {
            let info = String::from_utf8_lossy(&o.stdout);
            assert!(
                info.contains("Transverse_Mercator") || info.contains("Transverse Mercator"),
                "{info}"
            );
            assert!(
                info.contains(&format!("Origin = ({:.15},{:.15})", tie[3], tie[4])),
                "{info}"
            );
            assert!(
                info.contains(&format!("Pixel Size = ({a:.15},-{a:.15})")),
                "{info}"
            );
            assert!(info.contains("NoData Value=-9999"), "{info}");
        }
        _ => println!("note: gdalinfo not available; GDAL read-back skipped"),
    }
    std::fs::remove_dir_all(&dir).ok();
}
