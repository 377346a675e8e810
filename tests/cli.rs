//! The `shoal` command as a user runs it: outputs, files, and refusals with messages that name the
//! field at fault.

#[path = "common/cli.rs"]
mod cli;
use cli::{shoal, stderr, stdout};

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("shoal-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn run_prints_a_readable_summary() {
    let o = shoal(&["run", "--preset", "paper", "--seed", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for want in [
        "arrived",
        "forming",
        "tracking",
        "transforming",
        "line",
        "restoring",
        "Q* = 8 m",
        "collisions: 0",
    ] {
        assert!(text.contains(want), "missing {want:?} in\n{text}");
    }
}

#[test]
fn run_json_has_the_documented_fields() {
    let o = shoal(&["run", "--preset", "paper", "--seed", "3", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["outcome"], "arrived");
    assert_eq!(v["arrived"], true);
    assert!(v["steps"].as_u64().unwrap() > 100);
    assert_eq!(v["collisions"], 0);
    assert!(v["min_clearance"].as_f64().unwrap() >= 0.5);
    assert!(v["min_separation"].as_f64().is_some());
    let phases: Vec<&str> = v["phases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["phase"].as_str().unwrap())
        .collect();
    assert_eq!(
        phases,
        [
            "forming",
            "tracking",
            "transforming",
            "line",
            "restoring",
            "tracking",
            "arrived"
        ]
    );
    for p in v["phases"].as_array().unwrap() {
        assert!(p["step"].is_u64() && p["why"].as_str().is_some_and(|w| !w.is_empty()));
    }
    // Each phase's reason as data: the line began with the leader within Q* of an obstacle.
    let kinds: Vec<&str> = v["phases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["reason"]["kind"].as_str().unwrap())
        .collect();
    assert_eq!(
        kinds,
        [
            "start",
            "converged",
            "collapse",
            "converged",
            "restore",
            "converged",
            "arrived"
        ]
    );
    let collapse = &v["phases"][2]["reason"];
    assert!(collapse["distance"].as_f64().unwrap() <= collapse["q_star"].as_f64().unwrap());
    assert_eq!(v["phases"][3]["reason"]["what"], "line_formed");
    assert_eq!(v["final_errors"].as_array().unwrap().len(), 4);
    // Hulls never overlap: no AUV contact, and the closest two AUVs keep the guard's gap.
    assert_eq!(v["auv_contacts"], 0);
    let r = v["params"]["auv_radius"].as_f64().unwrap_or(0.5);
    assert!(
        v["min_separation"].as_f64().unwrap() >= 2.0 * r,
        "{}",
        v["min_separation"]
    );
    assert_eq!(v["path_lengths"].as_array().unwrap().len(), 4);
}

#[test]
fn overrides_apply() {
    let o = shoal(&[
        "run",
        "--preset",
        "triangle",
        "--tracker",
        "som-exclusive",
        "--shape",
        "ring",
        "--agents",
        "6",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["tracker"], "som-exclusive");
    assert_eq!(v["shape"], "ring");
    assert_eq!(v["agents"], 6);
    assert_eq!(v["final_errors"].as_array().unwrap().len(), 6);
}

/// `--agents` beyond what the start box holds: the run's start event names the box and the world
/// that grew for them.
#[test]
fn more_agents_than_the_box_holds_say_what_grew() {
    let o = shoal(&[
        "run",
        "--preset",
        "paper",
        "--agents",
        "300",
        "--param",
        "max_ticks=1",
    ]);
    let text = stdout(&o);
    assert!(
        text.contains("the start box grew from 12.0 × 12.0 m") && text.contains("the world grew"),
        "{text}"
    );
    let o = shoal(&[
        "run",
        "--preset",
        "paper",
        "--agents",
        "30",
        "--param",
        "max_ticks=1",
    ]);
    assert!(!stdout(&o).contains("start box grew"), "{}", stdout(&o));
}

#[test]
fn a_printed_preset_runs_from_a_file_with_the_same_result() {
    let o = shoal(&["scenario", "--preset", "slalom"]);
    assert!(o.status.success());
    let path = tmp("slalom.json");
    std::fs::write(&path, stdout(&o)).unwrap();
    let a = shoal(&["run", "--scenario", path.to_str().unwrap(), "--json"]);
    let b = shoal(&["run", "--preset", "slalom", "--json"]);
    assert!(a.status.success(), "{}", stderr(&a));
    assert_eq!(stdout(&a), stdout(&b));
}

#[test]
fn presets_lists_every_preset() {
    let text = stdout(&shoal(&["presets"]));
    for (name, _) in shoal::PRESETS {
        assert!(text.contains(name), "{name}");
    }
}

fn refused(json: &str, want: &[&str]) {
    let path = tmp(&format!(
        "bad-{}.json",
        want[0].replace(['[', ']', '.'], "_")
    ));
    std::fs::write(&path, json).unwrap();
    let o = shoal(&["run", "--scenario", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "should be refused: {json}");
    let msg = stderr(&o);
    for w in want {
        assert!(msg.contains(w), "message {msg:?} should contain {w:?}");
    }
    assert!(!msg.contains("panicked"), "{msg}");
}

fn paper_json() -> serde_json::Value {
    serde_json::from_str(&stdout(&shoal(&["scenario", "--preset", "paper"]))).unwrap()
}

#[test]
fn bad_scenarios_are_refused_with_the_field_named() {
    refused(
        "{\"version\": 1, \"agents\": 4,",
        &["scenario JSON", "line 1"],
    );
    let mut v = paper_json();
    v["params"]["v_maxx"] = serde_json::json!(0.3);
    refused(&v.to_string(), &["unknown field", "v_maxx"]);
    let mut v = paper_json();
    v["obstacles"][0] = serde_json::json!({"kind": "circle", "center": [30, 50], "radius": -2});
    refused(&v.to_string(), &["obstacles[0].radius", "(0, 10000]"]);
    let mut v = paper_json();
    v["params"]["v_max"] = serde_json::json!(0.1);
    refused(&v.to_string(), &["params.v_max", "step_len"]);
    let mut v = paper_json();
    v["agents"] = serde_json::json!(0);
    refused(&v.to_string(), &["agents", "[1, 16384]"]);
    let mut v = paper_json();
    v["version"] = serde_json::json!(7);
    refused(&v.to_string(), &["version", "must be 1"]);
    // A negative N is outside N's own range (not "0 or more").
    let mut v = paper_json();
    v["agents"] = serde_json::json!(-3);
    refused(
        &v.to_string(),
        &["agents: must be a whole number in [1, 16384], got -3"],
    );
}

/// A flag that does not apply is refused with the reason; `--param`s are taken as a set (their
/// order does not matter) and a broken rule between them names the one given that broke it, with
/// a bound that can be met.
#[test]
fn flags_that_do_not_apply_are_refused_and_params_are_a_set() {
    for (args, want) in [
        (
            &["trials", "--preset", "paper", "--count", "5"][..],
            "--count",
        ),
        (&["trials", "--worlds", "random", "--seeds", "5"], "--seeds"),
        (&["trials", "--worlds", "random", "--first", "5"], "--first"),
        (
            &["trials", "--worlds", "random", "--preset", "paper"],
            "--preset",
        ),
        (
            &["trials", "--worlds", "crowded", "--scenario", "x.json"],
            "--scenario",
        ),
        (
            &["run", "--param", "auv_radius=10"],
            "params.auv_radius: must be below",
        ),
        (
            &["run", "--param", "spacing=0.5"],
            "params.spacing: must be above",
        ),
        (
            &["run", "--param", "w=0.6", "--param", "w=0.7"],
            "w is given twice",
        ),
        (&["trials", "--preset", "paper", "--seed", "7"], "--seed"),
        (
            &["bench", "--preset", "paper", "--obstacles", "20"],
            "--obstacles",
        ),
        (
            &[
                "trials",
                "--preset",
                "paper",
                "--seeds",
                "2",
                "--compare-vehicles",
                "--format",
                "jsonl",
            ],
            "--format",
        ),
    ] {
        let o = shoal(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
    }
    let run = |a: &str, b: &str| stdout(&shoal(&["run", "--json", "--param", a, "--param", b]));
    let one = run("spacing=10", "sep_range=6");
    assert!(one.contains("\"outcome\""), "{one}");
    assert_eq!(one, run("sep_range=6", "spacing=10"));
    // Worlds named as run: 1 to 3 for three.
    let o = stdout(&shoal(&["trials", "--worlds", "random", "--count", "3"]));
    assert!(o.starts_with("random worlds 1 to 3 "), "{o}");
}

#[test]
fn bad_flags_are_refused() {
    let o = shoal(&["run", "--preset", "nope"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown preset") && stderr(&o).contains("paper"));
    let o = shoal(&["run", "--tracker", "ga"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("pso, som or som-exclusive"));
    let o = shoal(&["run", "--shape", "blob"]);
    assert!(stderr(&o).contains("unknown shape"));
    let o = shoal(&["run", "--scenario", "/nonexistent/x.json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cannot read"));
}

#[test]
fn figures_are_written_as_svg() {
    let dir = tmp("figs");
    let o = shoal(&["figures", "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "fig1-desired-path.svg",
        "fig2-shape-change.svg",
        "fig3-real-paths.svg",
        "fig4-som-errors.svg",
        "fig5-pso-errors.svg",
    ] {
        let svg = std::fs::read_to_string(dir.join(f)).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{f}"
        );
        assert!(svg.contains("<text"), "{f} has no labels");
    }
    let fig4 = std::fs::read_to_string(dir.join("fig4-som-errors.svg")).unwrap();
    assert!(fig4.contains("tracking error (m)") && fig4.contains("AUV 4"));
}

#[test]
fn trials_report_the_statistics() {
    let o = shoal(&["trials", "--preset", "paper", "--seeds", "30"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("arrived 30 (100.0%)"), "{text}");
    assert!(text.contains("median") && text.contains("p95") && text.contains("min clearance"));
    let o = shoal(&["trials", "--preset", "paper", "--seeds", "10", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["runs"], 10);
    assert_eq!(v["success_rate"], 1.0);
}

#[test]
fn bench_prints_ns_per_auv_step() {
    let o = shoal(&[
        "bench",
        "--agents",
        "16",
        "--obstacles",
        "20",
        "--steps",
        "50",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("ns per AUV-step"));
}

/// `bench --start` gives the JavaScript step (`benches/js-step.mjs`) the world the benchmark times:
/// its scenario, every AUV where it starts, and key-point offsets that put each target where the
/// engine puts it.
#[test]
fn bench_start_is_the_benchmark_world() {
    let o = shoal(&["bench", "--agents", "9", "--obstacles", "5", "--start"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let s = shoal::scenario::bench_scenario(9, 5).unwrap();
    let w = shoal::mission::World::new(s.clone()).unwrap();
    assert_eq!(v["scenario"]["obstacles"].as_array().unwrap().len(), 5);
    assert_eq!(v["scenario"]["goal"][0].as_f64(), Some(s.goal.x));
    let xy = |a: &serde_json::Value| (a[0].as_f64().unwrap(), a[1].as_f64().unwrap());
    let pos: Vec<_> = v["positions"].as_array().unwrap().iter().map(xy).collect();
    assert_eq!(
        pos,
        w.positions().iter().map(|p| (p.x, p.y)).collect::<Vec<_>>()
    );
    let (q, h) = (w.leader_key(), v["heading"].as_f64().unwrap());
    for (o, t) in v["offsets"].as_array().unwrap().iter().zip(w.targets()) {
        let (x, y) = xy(o);
        let (c, s) = (libm::cos(h), libm::sin(h));
        let back = (q.x + x * c - y * s, q.y + x * s + y * c);
        assert!(
            (back.0 - t.x).abs() < 1e-9 && (back.1 - t.y).abs() < 1e-9,
            "{back:?} vs {t:?}"
        );
    }
}

#[test]
fn params_lists_every_parameter_of_the_table() {
    let o = shoal(&["params"]);
    assert!(o.status.success());
    let text = stdout(&o);
    for i in shoal::params::TABLE {
        assert!(
            text.lines()
                .any(|l| l.split_whitespace().next() == Some(i.name)),
            "{} missing",
            i.name
        );
    }
    // The same parser as the page: a bad value names its parameter.
    let o = shoal(&["run", "--preset", "paper", "--param", "w=1e309"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("params.w:"));
}

#[test]
fn batch_and_bench_flags_are_bounded_and_named() {
    for (args, flag) in [
        (vec!["trials", "--seeds", "18446744073709551615"], "--seeds"),
        (vec!["trials", "--seeds", "4000000000"], "--seeds"),
        (vec!["trials", "--seeds", "0"], "--seeds"),
        (
            vec!["trials", "--first", "18446744073709551615", "--seeds", "2"],
            "--first",
        ),
        (
            vec!["trials", "--worlds", "random", "--count", "0"],
            "--count",
        ),
        (vec!["bench", "--steps", "0"], "--steps"),
    ] {
        let o = shoal(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(&format!("{flag}:")), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    // The last seed itself is a valid batch of one.
    let o = shoal(&["trials", "--first", "18446744073709551615", "--seeds", "1"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout(&o).contains("runs 1:"), "{}", stdout(&o));
}

#[test]
fn trace_writes_every_auv_at_every_tick_and_shows_no_step_through_a_thin_obstacle() {
    // Long steps (1.2 m/tick) against a thin ellipse across the way: the tunnelling case.
    let mut s = shoal::preset("sandbox").unwrap();
    s.agents = 3;
    s.params.auv_radius = 0.05;
    s.params.step_len = 0.8;
    s.params.v_max = 1.2;
    s.params.max_ticks = 400;
    let thin = shoal::Obstacle::Ellipse {
        center: shoal::Vec2::new(50.0, 30.0),
        semi_axes: shoal::Vec2::new(6.0, 0.07),
        angle: 1.5,
    };
    s.obstacles = vec![thin.clone()];
    let file = tmp("thin.json");
    std::fs::write(&file, s.to_json()).unwrap();
    let trace = tmp("thin-trace.csv");
    let o = shoal(&[
        "run",
        "--scenario",
        file.to_str().unwrap(),
        "--json",
        "--trace",
        trace.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let ticks = report["steps"].as_u64().unwrap();
    let text = std::fs::read_to_string(&trace).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("tick,auv,x_m,y_m,phase,error_m"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len() as u64, (ticks + 1) * 3, "a row per AUV per tick");
    // The reader's own check: every step, sampled every 2 mm, keeps the hull off the ellipse.
    let body = shoal::obstacle::Prepared::new(&thin);
    let at = |r: &[&str]| shoal::Vec2::new(r[2].parse().unwrap(), r[3].parse().unwrap());
    for k in 3..rows.len() {
        let (a, b) = (at(&rows[k - 3]), at(&rows[k]));
        assert_eq!(rows[k - 3][1], rows[k][1]);
        let n = ((a.distance(b) / 0.002).ceil() as usize).max(1);
        for j in 0..=n {
            let q = a + (b - a) * (j as f64 / n as f64);
            assert!(
                body.distance(q) >= 0.05 - 1e-3,
                "row {k}: through the ellipse"
            );
        }
    }
    assert_eq!(report["collisions"], 0);
    // Every 50th tick, and the last (over the first trace: forced).
    let o = shoal(&[
        "run",
        "--scenario",
        file.to_str().unwrap(),
        "--trace",
        trace.to_str().unwrap(),
        "--every",
        "50",
        "--force",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&trace).unwrap();
    let last = text.lines().last().unwrap();
    assert!(last.starts_with(&format!("{ticks},2,")), "{last}");
    assert_eq!(
        text.lines().count() as u64,
        1 + 3 * (1 + ticks / 50 + u64::from(ticks % 50 != 0))
    );
    let o = shoal(&["run", "--trace", trace.to_str().unwrap(), "--every", "0"]);
    assert!(stderr(&o).contains("--every"), "{}", stderr(&o));
}
