//! The built-in `tubbs-2017` scenario on the real LANDFIRE landscape of ../shared/data/tubbs-2017
//! (skipped with a loud note when the folder is absent; a failure naming it when `CI` is set).

mod common;

use airattack_fire::BedWind;
use airattack_io::geotiff::read_geotiff;
use airattack_io::proj::MapCrs;
use airattack_sim::fuel_models::{lookup, FuelClass, FuelCodes, URBAN_CODES};
use airattack_sim::landscape::load;
use airattack_sim::landscape::rasters::to_domain_xy;
use airattack_sim::Scenario;
use std::path::{Path, PathBuf};
use std::time::Instant;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The built-in scenario with relative paths resolved against the repository root (as when run
/// from there), or None when the data is absent (outside CI; in CI its absence fails).
fn tubbs() -> Option<Scenario> {
    common::shared_data("tubbs-2017", "fbfm40b.tif")?;
    let mut s = Scenario::load("tubbs-2017").expect("built-in tubbs-2017 parses");
    s.base_dir = repo_root();
    Some(s)
}

const FILE: &str = "built-in scenario `tubbs-2017`";

#[test]
fn tubbs_ignition_in_the_scenario_is_the_readme_point() {
    let Some(s) = tubbs() else { return };
    let crs = MapCrs::parse(
        "+proj=lcc +lat_0=35.5 +lon_0=-122.7 +lat_1=35.5 +lat_2=41.5 +x_0=0 +y_0=0 +R=6371200 +units=m",
    )
    .unwrap();
    let (x, y) = to_domain_xy(&crs, s.domain.as_ref().unwrap(), 6938.0, 343_607.0);
    let ig = &s.ignition[0];
    assert!(
        (ig.x_m - x).abs() < 0.5 && (ig.y_m - y).abs() < 0.5,
        "({x}, {y})"
    );
    assert_eq!(ig.t_s, 1800.0);
}

#[test]
fn tubbs_landscape_loads_with_every_fuel_code_mapped() {
    let Some(s) = tubbs() else { return };
    let t = Instant::now();
    let l = load(s.landscape.as_ref().unwrap(), &s, FILE).unwrap();
    println!("landscape loaded in {:.2} s", t.elapsed().as_secs_f64());
    for n in &l.notes {
        println!("{n}");
    }
    // No gaps: every code in the domain is a table entry (burnable or non-burnable).
    for (code, count) in &l.code_counts {
        let class = lookup(FuelCodes::Sb40, *code);
        assert!(class.is_some(), "code {code} ({count} cells) has no entry");
    }
    let d = l.fuel.dims;
    // The landscape is complete: no nodata over the domain.
    assert_eq!(l.nodata_fraction, 0.0);
    // Non-burnable codes are non-burnable cells, burnable codes carry fuel, and the built-up
    // codes (91, 256) burn as structures ([landscape.urban], on by default).
    let (mut burnable, mut structures) = (0, 0);
    for j in 0..d.ny {
        for i in 0..d.nx {
            let code = l.codes[j * d.nx + i].unwrap();
            let k = d.idx(i, j);
            match &l.classes[&code] {
                FuelClass::NonBurnable(_) => assert!(!l.fuel.burnable(k), "code {code}"),
                FuelClass::Burnable(_) => {
                    assert!(l.fuel.burnable(k), "code {code}");
                    burnable += 1;
                }
                FuelClass::Structure(..) => {
                    assert!(URBAN_CODES.contains(&code), "code {code}");
                    assert!(l.fuel.burnable(k), "code {code}");
                    assert!(matches!(l.wind_law[k], BedWind::Structure(_)));
                    burnable += 1;
                    structures += 1;
                }
            }
        }
    }
    // 91 and 256 are 22.6 % of the domain (27.9 % could not burn before structures did).
    let built = structures as f64 / d.cells() as f64;
    assert!((built - l.structure_fraction).abs() < 1e-12);
    assert!((0.2..0.25).contains(&built), "built-up fraction {built}");
    let frac = burnable as f64 / d.cells() as f64;
    println!(
        "burnable {:.1} %, crown {:.1} %, non-burnable {:.1} %",
        100.0 * frac,
        100.0 * l.crown_fraction,
        100.0 * l.non_burnable_fraction
    );
    assert!((frac + l.non_burnable_fraction - 1.0).abs() < 1e-12);
    // Elevations span the README's range.
    let (lo, hi) = (0..d.ny)
        .flat_map(|j| (0..d.nx).map(move |i| (i, j)))
        .map(|(i, j)| l.fuel.z_m[d.idx(i, j)])
        .fold((f32::MAX, f32::MIN), |a, z| (a.0.min(z), a.1.max(z)));
    assert!(lo >= 14.0 && hi <= 723.0 && hi - lo > 400.0, "{lo} {hi}");
}

#[test]
fn tubbs_run_burns_only_burnable_land_and_writes_valid_perimeters_of_the_burnt_area() {
    let Some(mut s) = tubbs() else { return };
    // A short run: 40 minutes after the ignition at t = 1800 s.
    let r = s.run.as_mut().unwrap();
    r.duration_s = 4200.0;
    r.map_times_s = vec![];
    let tmp = tempfile::tempdir().expect("a temporary folder");
    let out = tmp.path().join("out");
    let t = Instant::now();
    let summary = airattack_sim::run::fire::run_fire(&s, FILE, &out, &mut |_| {}).unwrap();
    println!("run in {:.1} s: {summary}", t.elapsed().as_secs_f64());
    let burnt_ha = summary["burnt_area_ha"].as_f64().unwrap();
    // 118.4 ha measured (40 min of the LANDFIRE fuels under the scenario's wind; 413.6 ha while
    // every canopy cell burnt as a crown bed, before surface fires had to reach Van Wagner's
    // intensity to crown); the bound leaves room for small model changes, not for a fire that
    // failed to spread or ran away.
    assert!(
        (80.0..=180.0).contains(&burnt_ha),
        "burnt area after 40 min {burnt_ha} ha, 118.4 ha measured"
    );
    assert_eq!(summary["nodata_fraction"].as_f64(), Some(0.0), "{summary}");
    let l = load(s.landscape.as_ref().unwrap(), &s, FILE).unwrap();
    let d = l.fuel.dims;
    let fs = read_geotiff(&out.join("final_state.tif")).unwrap();
    let at = read_geotiff(&out.join("arrival_time_s.tif")).unwrap();
    assert_eq!((fs.geo.ncols, fs.geo.nrows), (d.nx, d.ny));
    let mut burnt = 0;
    for j in 0..d.ny {
        for i in 0..d.nx {
            let c = j * d.nx + i;
            let state = fs.bands[0][c];
            let burnable = l.fuel.burnable(d.idx(i, j));
            assert_eq!(state == 0.0, !burnable, "state {state} at ({i}, {j})");
            if at.bands[0][c] != -9999.0 {
                assert!(burnable, "arrival on non-burnable cell ({i}, {j})");
                assert!(state >= 2.0, "ignited cell ({i}, {j}) is in state {state}");
                burnt += 1;
            }
        }
    }
    assert!(burnt > 0);
    let gj: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("perimeters.geojson")).unwrap())
            .unwrap();
    let feats = gj["features"].as_array().unwrap();
    assert!(!feats.is_empty());
    // Every ring valid, on the raster's cell edges, enclosing the burnt cells' area.
    let dom = s.domain.as_ref().unwrap();
    let figures = common::check_perimeters(
        &gj,
        dom.center_lat_deg,
        dom.center_lon_deg,
        &at.geo,
        &at.bands[0],
        -9999.0,
    );
    for f in &figures {
        println!("{f:?}");
        assert!(
            (f.area_m2 - f.burnt_m2).abs() <= 0.01 * f.burnt_m2,
            "perimeter area {} m^2 against {} m^2 burnt",
            f.area_m2,
            f.burnt_m2
        );
    }
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn tubbs_fuel_codes_match_a_gdal_warp_onto_the_domain_grid() {
    // tests/landscape_data/tubbs_fuel_window_gdal.tif: GDAL 3.6,
    // `gdalwarp -et 0 -t_srs "+proj=tmerc +lat_0=38.50574 +lon_0=-122.70638 +k=1 +datum=WGS84"
    //  -te 3000 6600 9000 12600 -tr 60 60 -r near fbfm40b.tif`: columns 220-319, rows 330-429
    // of the domain (its plane is that transverse Mercator about the domain centre).
    let Some(s) = tubbs() else { return };
    let g = read_geotiff(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/landscape_data/tubbs_fuel_window_gdal.tif"),
    )
    .unwrap();
    let l = load(s.landscape.as_ref().unwrap(), &s, FILE).unwrap();
    let nx = l.fuel.dims.nx;
    let (mut same, mut n) = (0, 0);
    for j in 0..100 {
        for i in 0..100 {
            n += 1;
            let ours = l.codes[(330 + j) * nx + 220 + i].unwrap();
            if ours as f64 == g.bands[0][j * 100 + i] {
                same += 1;
            }
        }
    }
    // Nearest-cell ties may fall either way; all else must agree.
    assert!(same as f64 >= 0.999 * n as f64, "{same} of {n}");
}

#[test]
fn tubbs_scenario_without_its_data_folder_names_the_missing_file() {
    let mut s = Scenario::load("tubbs-2017").expect("built-in tubbs-2017 parses");
    s.base_dir = std::env::temp_dir().join("aa-no-such-data-folder");
    let e = airattack_sim::world::fire_world::build_fire(&s, FILE)
        .err()
        .expect("no data, no fire")
        .to_string();
    assert!(
        e.contains("landscape.dem") && e.contains("dem.tif") && e.contains("looked for"),
        "{e}"
    );
}
