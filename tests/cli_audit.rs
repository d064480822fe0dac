//! The command line, run as the built binary: `roadaudit vehicles`, `audit`, `simulate`.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_roadaudit");

fn g31_path() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/road-samples/g31.json").to_string()
}

/// Seed 002 §4 recommends 75 km/h for the CR-V (class `suv`) on G31, dry; the audit must
/// land within 5 km/h of it.
const G31_SUV_DRY_KMH: std::ops::RangeInclusive<f64> = 70.0..=80.0;

#[test]
fn vehicles_lists_the_builtin_classes_rigid_and_articulated() {
    let _machine = crate::common::MACHINE.blocking_read();
    let out = Command::new(BIN).arg("vehicles").output().expect("runs");
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for id in [
        "sedan",
        "suv",
        "bus",
        "truck",
        "heavy_duty",
        "tractor_semitrailer",
    ] {
        assert!(
            text.lines().any(|l| l.starts_with(id)),
            "{id} missing in\n{text}"
        );
    }
    let json = Command::new(BIN)
        .args(["vehicles", "--format", "json"])
        .output()
        .expect("runs");
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).expect("json");
    assert_eq!(v.as_array().map(|a| a.len()), Some(6));
}

#[test]
fn audit_of_g31_prints_a_json_report_with_the_suv_recommendation_and_a_summary() {
    let _machine = crate::common::MACHINE.blocking_read();
    let out = Command::new(BIN)
        .args([
            "audit",
            &g31_path(),
            "--vehicles",
            "suv",
            "--conditions",
            "dry",
            "--format",
            "json",
        ])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value =
        serde_json::from_slice(&out.stdout).expect("report JSON on stdout");
    let results = report["curves"][0]["results"].as_array().expect("results");
    assert_eq!(results.len(), 2, "both directions by default");
    assert_eq!(results[1]["direction_of_travel"], "decreasing");
    let result = &results[0];
    assert_eq!(result["direction_of_travel"], "increasing");
    assert_eq!(result["vehicle"], "suv");
    assert_eq!(result["condition"], "dry");
    let rec = result["recommended_speed_kmh"].as_f64().expect("a number");
    assert!(G31_SUV_DRY_KMH.contains(&rec), "{rec}");
    assert!(result["governing_criterion"].is_string());
    assert_eq!(report["assumptions"]["safety_margin"], 0.182);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("recommended") && stderr.contains("suv"),
        "summary table on stderr:\n{stderr}"
    );
}

#[test]
fn audit_accepts_a_vehicle_json_file_and_writes_csv_to_out() {
    let _machine = crate::common::MACHINE.blocking_read();
    let dir = tempfile::tempdir().expect("tempdir");
    let json = dvres::vehicle::classes::builtin_json("sedan").expect("sedan json");
    let mut params: serde_json::Value = serde_json::from_str(json).expect("json");
    params["id"] = serde_json::Value::String("my_sedan".into());
    let vpath = dir.path().join("my_sedan.json");
    std::fs::write(&vpath, serde_json::to_string(&params).expect("json")).expect("write");
    let out_path = dir.path().join("report.csv");
    let out = Command::new(BIN)
        .args([
            "audit",
            &g31_path(),
            "--quiet",
            "--conditions",
            "dry",
            "--format",
            "csv",
            "--vehicles",
        ])
        .arg(&vpath)
        .arg("--out")
        .arg(&out_path)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(&out_path).expect("csv written");
    assert!(csv.lines().count() >= 2, "{csv}");
    assert!(csv.contains("my_sedan"), "{csv}");
}

#[test]
fn audit_with_an_unknown_vehicle_condition_direction_or_unit_exits_with_2() {
    let _machine = crate::common::MACHINE.blocking_read();
    for args in [
        ["--vehicles", "tractor"],
        ["--conditions", "muddy"],
        ["--directions", "uphill"],
        ["--directions", "increasing,increasing"],
        ["--speed-unit", "knots"],
    ] {
        let out = Command::new(BIN)
            .args(["audit", &g31_path()])
            .args(args)
            .output()
            .expect("runs");
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn simulate_writes_the_contract_telemetry_csv() {
    let _machine = crate::common::MACHINE.blocking_read();
    let dir = tempfile::tempdir().expect("tempdir");
    let out_path = dir.path().join("telemetry.csv");
    let out = Command::new(BIN)
        .args([
            "simulate",
            &g31_path(),
            "--vehicle",
            "suv",
            "--speed-kmh",
            "80",
            "--condition",
            "dry",
            "--out",
        ])
        .arg(&out_path)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(&out_path).expect("written");
    let header = csv.lines().next().expect("header");
    assert!(
        header.starts_with("t_s,station_m,x_m,y_m,speed_mps,lateral_offset_m,ay_mps2"),
        "{header}"
    );
    assert!(
        header.contains("fy_n_1L") && header.contains("ltr_2"),
        "{header}"
    );
    // One row per T = 0.01 s over ~700 m at 22.2 m/s: about 3150 rows.
    let rows = csv.lines().count() - 1;
    assert!(rows > 2500 && rows < 4000, "{rows} rows");
}

#[test]
fn geojson_of_a_georeferenced_landxml_road_has_wgs84_coordinates_at_its_place() {
    let _machine = crate::common::MACHINE.blocking_read();
    // road-samples/brenner_ramp.xml: UTM 32N (EPSG:32632), south of Bolzano, about
    // 11.344–11.352° E, 46.461–46.468° N.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/road-samples/brenner_ramp.xml");
    let out = Command::new(BIN)
        .args(["audit", path, "--vehicles", "sedan", "--conditions", "dry"])
        .args([
            "--directions",
            "increasing",
            "--format",
            "geojson",
            "--quiet",
        ])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let gj: serde_json::Value = serde_json::from_slice(&out.stdout).expect("geojson");
    let mut points = 0;
    for f in gj["features"].as_array().expect("features") {
        let g = &f["geometry"];
        let coords: Vec<&serde_json::Value> = match g["type"].as_str() {
            Some("LineString") => g["coordinates"].as_array().expect("line").iter().collect(),
            Some("Point") => vec![&g["coordinates"]],
            _ => continue,
        };
        for c in coords {
            let (lon, lat) = (c[0].as_f64().expect("lon"), c[1].as_f64().expect("lat"));
            assert!(
                (11.30..11.40).contains(&lon) && (46.40..46.50).contains(&lat),
                "{c}"
            );
            points += 1;
        }
    }
    assert!(points > 10, "{points} coordinates");
}
