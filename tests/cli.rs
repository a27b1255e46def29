//! The command line: JSON schema, exit codes and messages for bad input.

use std::process::Command;

fn cli(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_floquet-lab")).args(args).output().expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn json_has_the_documented_top_level_fields_and_the_reference_exponents() {
    let (code, out, err) = cli(&["ftm", "--preset", "paper-nearest", "--tol", "1e-12", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("stdout is one JSON object");
    for k in ["exponents", "multipliers", "ftm", "stats", "liouville_error", "repeat_error", "trim", "modes", "config"] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    for k in ["steps", "rejected", "a_evaluations", "rhs_evaluations", "seconds"] {
        assert!(v["stats"].get(k).is_some(), "missing stats.{k}");
    }
    for k in ["th0", "thc", "ths", "lam", "harmonics", "truncation_error"] {
        assert!(v["trim"].get(k).is_some(), "missing trim.{k}");
    }
    assert_eq!(v["ftm"].as_array().unwrap().len(), 16);
    let e = v["exponents"].as_array().unwrap();
    let six = |x: &serde_json::Value, want: f64| (x.as_f64().unwrap() * 1e6).round() / 1e6 == want;
    assert!(six(&e[0]["re"], -0.003779) && six(&e[0]["im"], 0.403617), "{:?}", e[0]);
    assert!(six(&e[1]["im"], -0.403617));
    assert!(six(&e[2]["re"], -0.308102) && six(&e[2]["im"], 0.104625), "{:?}", e[2]);
    assert!(v["repeat_error"].is_null());
    let (_, out3, _) = cli(&["ftm", "--preset", "paper-3-blade", "--json"]);
    let v3: serde_json::Value = serde_json::from_str(&out3).unwrap();
    assert!(v3["repeat_error"].as_f64().unwrap() < 1e-6);
    assert_eq!(v3["exponents"].as_array().unwrap().len(), 12);
}

#[test]
fn bad_input_exits_2_and_names_the_field_value_and_range() {
    let cases: &[(&[&str], &[&str])] = &[
        (&["ftm", "--mu", "3"], &["mu", "3", "0", "1"]),
        (&["ftm", "--tol", "1e-20"], &["tol", "1e-14"]),
        (&["ftm", "--tol", "-1"], &["tol", "-1"]),
        (&["ftm", "--blades", "0"], &["blades", "1", "32"]),
        (&["ftm", "--blades", "x"], &["--blades", "'x'"]),
        (&["ftm", "--steps", "0", "--method", "rk4"], &["steps", "0"]),
        (&["ftm", "--method", "euler"], &["method", "euler", "dopri5"]),
        (&["ftm", "--scheme", "two-pass"], &["scheme", "two-pass", "n-pass"]),
        (&["ftm", "--eval", "dense"], &["eval", "dense", "sparse"]),
        (&["ftm", "--preset", "nope"], &["preset", "nope", "paper-nearest"]),
        (&["ftm", "--gamma", "NaN"], &["gamma", "NaN"]),
        (&["ftm", "--wz", "inf"], &["wz", "inf"]),
        (&["ftm", "--unknown", "1"], &["--unknown"]),
        (&["ftm", "--mu"], &["--mu", "value"]),
        (&["ftm", "--method", "rk4", "--tol", "1e-6"], &["tol", "steps"]),
        (&["frobnicate"], &["frobnicate"]),
    ];
    for (args, words) in cases {
        let (code, out, err) = cli(args);
        assert_eq!(code, 2, "{args:?}: exit {code}, stderr {err}");
        assert!(out.is_empty(), "{args:?}: stdout should be empty, got {out}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        for w in *words {
            assert!(err.contains(w), "{args:?}: message '{err}' lacks '{w}'");
        }
    }
}

#[test]
fn listings_work() {
    let (code, out, _) = cli(&["methods", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v.as_array().unwrap().iter().any(|m| m["name"] == "dopri5"));
    let (code, out, _) = cli(&["params"]);
    assert_eq!(code, 0);
    assert!(out.contains("advance-ratio") && out.contains("lock-number"));
    let (code, out, _) = cli(&["presets", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 9);
}

#[test]
fn the_table_reads() {
    let (code, out, _) = cli(&["ftm", "--preset", "paper-4-blade", "--eval", "full", "--scheme", "n-pass"]);
    assert_eq!(code, 0);
    assert!(out.contains("4 blade(s), N = 16"), "{out}");
    assert!(out.contains("Liouville") && out.contains("repeat the single-blade exponents"), "{out}");
    assert!(out.contains("fit"), "the fitted preset must say it is a fit: {out}");
}
