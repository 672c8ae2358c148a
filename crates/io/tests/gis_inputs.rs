//! Input rasters against an independent reader and writer (GDAL 3.6): fixtures in `tests/data`
//! were made from the Tubbs landscape with
//!
//! ```text
//! gdal_translate -srcwin 560 100 60 60 dem.tif dem_lcc.tif
//! gdalwarp -et 0 -t_srs EPSG:32610 -tr 30 30 -r near -te 532100 4271000 533300 4272200 \
//!     -dstnodata -9999 dem_lcc.tif dem_utm10.tif
//! gdalwarp -et 0 -t_srs "+proj=aea +lat_1=29.5 +lat_2=45.5 +lat_0=23 +lon_0=-96 +datum=NAD83" \
//!     -tr 30 30 -r near -dstnodata -9999 dem_lcc.tif dem_aea.tif
//! gdal_translate -co COMPRESS=ZSTD dem_lcc.tif dem_zstd.tif
//! gdal_translate -co COMPRESS=DEFLATE -co PREDICTOR=2 dem_lcc.tif dem_deflate.tif
//! gdalbuildvrt -separate lcp8.vrt dem slp asp fbfm40b cc ch cbh cbd (.tif)
//! gdal_translate -srcwin 590 120 20 15 lcp8.vrt sub8.tif
//! gdal_translate -of LCP -co LATITUDE=38 -co LINEAR_UNIT=METER -co CALCULATE_STATS=NO \
//!     -co CLASSIFY_DATA=NO sub8.tif tubbs_subset.lcp      (writes tubbs_subset.prj too)
//! ```

use airattack_io::proj::{Ellipsoid, MapCrs, Projection};
use airattack_io::raster_in::{read_raster, InputRaster};
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn tubbs(name: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/tubbs-2017")
        .join(name);
    if p.exists() {
        Some(p)
    } else {
        println!(
            "note: {} absent; the Tubbs part of this test is skipped",
            p.display()
        );
        None
    }
}

const TUBBS_PROJ: &str = "+proj=lcc +lat_0=35.5 +lon_0=-122.7 +lat_1=35.5 +lat_2=41.5 +x_0=0 +y_0=0 +R=6371200 +units=m +no_defs";

/// A fresh temporary folder, removed when the returned guard drops.
fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

/// Compare a GDAL-warped raster with our own reprojection of its source, cell by cell (nearest).
fn compare_warp(src: &InputRaster, dst: &InputRaster) -> (usize, usize) {
    let (sc, dc) = (src.crs.as_ref().unwrap(), dst.crs.as_ref().unwrap());
    let (mut same, mut compared) = (0, 0);
    for j in 0..dst.geo.nrows {
        for i in 0..dst.geo.ncols {
            let Some(v) = dst.at(0, i as i64, j as i64) else {
                continue;
            };
            let x = dst.geo.xll_m + (i as f64 + 0.5) * dst.geo.cell_m;
            let y = dst.geo.yll_m + (j as f64 + 0.5) * dst.geo.cell_m;
            let (lat, lon) = dc.inverse(x, y);
            let (sx, sy) = sc.forward(lat, lon);
            compared += 1;
            if src.nearest(0, sx, sy) == Some(v) {
                same += 1;
            }
        }
    }
    (same, compared)
}

#[test]
fn gdal_utm_warp_of_the_lambert_dem_matches_our_reprojection() {
    let src = read_raster(&data("dem_lcc.tif")).unwrap();
    let dst = read_raster(&data("dem_utm10.tif")).unwrap();
    assert!(src
        .crs
        .as_ref()
        .unwrap()
        .same_as(&MapCrs::parse(TUBBS_PROJ).unwrap()));
    assert!(dst
        .crs
        .as_ref()
        .unwrap()
        .same_as(&MapCrs::from_epsg(32610).unwrap()));
    assert_eq!(dst.nodata, Some(-9999.0));
    let (same, n) = compare_warp(&src, &dst);
    assert_eq!(n, 1600);
    // Nearest-cell ties at cell edges may fall either way; everything else must agree.
    assert!(same as f64 >= 0.99 * n as f64, "{same} of {n} cells agree");
}

#[test]
fn gdal_albers_warp_with_user_defined_keys_matches_our_reprojection() {
    let src = read_raster(&data("dem_lcc.tif")).unwrap();
    let dst = read_raster(&data("dem_aea.tif")).unwrap();
    let c = dst.crs.clone().unwrap();
    assert!(
        matches!(c.projection, Projection::AlbersEqualArea { .. }),
        "{c:?}"
    );
    assert_eq!(c.ellipsoid, Ellipsoid::GRS80);
    assert!(
        c.same_as(&MapCrs::from_epsg(5070).unwrap()),
        "{}",
        c.describe()
    );
    let (same, n) = compare_warp(&src, &dst);
    assert!(n > 2500, "{n}");
    assert!(same as f64 >= 0.99 * n as f64, "{same} of {n} cells agree");
}

#[test]
fn gdal_lcp_reads_with_its_prj_and_matches_the_source_rasters() {
    let l = read_raster(&data("tubbs_subset.lcp")).unwrap();
    assert_eq!(l.format, "LCP");
    assert_eq!(l.bands.len(), 8);
    assert_eq!(l.band_names[3], "FUEL_MODEL");
    assert!(l
        .crs
        .as_ref()
        .unwrap()
        .same_as(&MapCrs::parse(TUBBS_PROJ).unwrap()));
    assert_eq!((l.geo.ncols, l.geo.nrows), (20, 15));
    assert!((l.geo.xll_m - 6645.187).abs() < 0.01 && (l.geo.yll_m - 343_379.408).abs() < 0.01);
    // North-west cell, read with `gdallocationinfo -valonly tubbs_subset.lcp 0 0`.
    let nw: Vec<f64> = (0..8).map(|b| l.at(b, 0, 14).unwrap()).collect();
    assert_eq!(nw, vec![141.0, 12.0, 290.0, 142.0, 65.0, 175.0, 6.0, 16.0]);
    let files = [
        "dem.tif",
        "slp.tif",
        "asp.tif",
        "fbfm40b.tif",
        "cc.tif",
        "ch.tif",
        "cbh.tif",
        "cbd.tif",
    ];
    for (b, f) in files.iter().enumerate() {
        let Some(p) = tubbs(f) else { return };
        let r = read_raster(&p).unwrap();
        for j in 0..15 {
            for i in 0..20 {
                // Window: columns 590..610, rows 120..135 from the top of 900.
                let v = r.at(0, 590 + i, 900 - 135 + j);
                assert_eq!(v, l.at(b, i, j), "{f} at ({i}, {j})");
            }
        }
    }
}

#[test]
fn compressed_geotiffs_read_the_same_values_or_are_refused_by_name() {
    let plain = read_raster(&data("dem_lcc.tif")).unwrap();
    let deflate = read_raster(&data("dem_deflate.tif")).unwrap();
    assert_eq!(plain.bands, deflate.bands);
    let e = read_raster(&data("dem_zstd.tif")).unwrap_err().to_string();
    assert!(
        e.contains("dem_zstd.tif")
            && e.contains("compression 50000 (ZSTD)")
            && e.contains("allowed"),
        "{e}"
    );
}

#[test]
fn truncated_or_garbled_geotiffs_are_refused_as_corrupt() {
    let bytes = std::fs::read(data("dem_lcc.tif")).unwrap();
    let dir = tmp();
    let cut = dir.path().join("cut.tif");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let e = read_raster(&cut).unwrap_err().to_string();
    assert!(e.contains("cut.tif") && e.contains("corrupt"), "{e}");
    let junk = dir.path().join("junk.tif");
    let mut b = bytes.clone();
    for x in b.iter_mut().skip(8).take(64) {
        *x = 0xff;
    }
    std::fs::write(&junk, &b).unwrap();
    let e = read_raster(&junk).unwrap_err().to_string();
    assert!(e.contains("junk.tif"), "{e}");
}

#[test]
fn ascii_grid_takes_its_crs_from_the_prj_and_reports_a_missing_nodata() {
    let dir = tmp();
    let asc = dir.path().join("g.asc");
    std::fs::write(
        &asc,
        "ncols 2\nnrows 2\nxllcorner 500000\nyllcorner 4200000\ncellsize 30\n1 2\n3 -9999\n",
    )
    .unwrap();
    std::fs::write(
        asc.with_extension("prj"),
        r#"PROJCS["WGS_1984_UTM_Zone_10N",GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]],PROJECTION["Transverse_Mercator"],PARAMETER["False_Easting",500000.0],PARAMETER["False_Northing",0.0],PARAMETER["Central_Meridian",-123.0],PARAMETER["Scale_Factor",0.9996],PARAMETER["Latitude_Of_Origin",0.0],UNIT["Meter",1.0]]"#,
    )
    .unwrap();
    let r = read_raster(&asc).unwrap();
    assert!(r.crs.unwrap().same_as(&MapCrs::from_epsg(32610).unwrap()));
    assert_eq!(r.nodata, None);
    // Without a declared nodata, -9999 is an ordinary value.
    assert_eq!(r.bands[0][1], -9999.0);
}

#[test]
fn tubbs_rasters_carry_the_readme_crs_and_the_weather_has_25_hourly_bands() {
    let want = MapCrs::parse(TUBBS_PROJ).unwrap();
    for f in [
        "dem.tif",
        "fbfm40b.tif",
        "cbd.tif",
        "weather/ws.tif",
        "weather/m1.tif",
    ] {
        let Some(p) = tubbs(f) else { return };
        let r = read_raster(&p).unwrap();
        let c = r.crs.as_ref().unwrap();
        assert!(c.same_as(&want), "{f}: {}", c.describe());
        assert_eq!(r.nodata, Some(-9999.0), "{f}");
        if f.starts_with("weather") {
            assert_eq!(r.bands.len(), 25, "{f}");
            assert_eq!((r.geo.ncols, r.geo.nrows), (70, 90));
            assert!((r.geo.cell_m - 300.0).abs() < 1e-9);
        } else {
            assert_eq!(r.bands.len(), 1);
        }
    }
}

#[test]
fn tiled_lzw_and_float_predictor_geotiffs_read_like_gdal() {
    // gdal_translate -co TILED=YES -co BLOCKXSIZE=16 -co BLOCKYSIZE=16 -co COMPRESS=LZW dem_lcc.tif
    let plain = read_raster(&data("dem_lcc.tif")).unwrap();
    let tiled = read_raster(&data("dem_tiled_lzw.tif")).unwrap();
    assert_eq!(plain.bands, tiled.bands);
    assert_eq!(plain.geo, tiled.geo);
    // gdal_translate -srcwin 50 60 8 6 -co COMPRESS=DEFLATE -co PREDICTOR=3 weather/ws.tif: 25
    // pixel-interleaved Float32 bands; GDAL reads band 1 at the north-west cell as 35.525433 and
    // band 25 at the south-east cell as 25.581854.
    let ws = read_raster(&data("ws_float_predictor.tif")).unwrap();
    assert_eq!(ws.bands.len(), 25);
    assert_eq!((ws.geo.ncols, ws.geo.nrows), (8, 6));
    assert!((ws.at(0, 0, 5).unwrap() - 35.525433).abs() < 1e-5);
    assert!((ws.at(24, 7, 0).unwrap() - 25.581854).abs() < 1e-5);
}

#[test]
fn a_folder_given_as_a_raster_is_named_as_a_folder() {
    let d = tmp();
    let e = read_raster(d.path()).expect_err("a folder").to_string();
    assert!(
        e.contains("a folder, not a raster file") && e.contains(".tif"),
        "{e}"
    );
}

#[test]
fn a_rotated_geotiff_is_refused_as_rotated_not_as_ungeoreferenced() {
    use airattack_io::tiff::encoder::{colortype::Gray32Float, TiffEncoder};
    use airattack_io::tiff::tags::Tag;
    let d = tmp();
    let p = d.path().join("rotated.tif");
    {
        let file = std::fs::File::create(&p).expect("created");
        let mut enc = TiffEncoder::new(file).expect("encoder");
        let mut img = enc.new_image::<Gray32Float>(2, 2).expect("image");
        // A 30-degree rotation with 10-m cells: the affine matrix GDAL writes for a rotated grid.
        let (c, s) = (10.0 * 0.866_025_403_8, 10.0 * 0.5);
        let m: [f64; 16] = [
            c,
            -s,
            0.0,
            500_000.0,
            s,
            c,
            0.0,
            4_000_000.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0,
        ];
        img.encoder()
            .write_tag(Tag::ModelTransformationTag, &m[..])
            .expect("tag");
        img.write_data(&[1.0f32, 2.0, 3.0, 4.0]).expect("data");
    }
    let e = read_raster(&p).expect_err("rotated").to_string();
    assert!(
        e.contains("rotated or sheared") && e.contains("rotated.tif") && e.contains("cannot read"),
        "{e}"
    );
}
