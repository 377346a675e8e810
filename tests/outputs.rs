//! The CLI's inputs and outputs: sizes refused before anything is built for them; outputs whole
//! or not at all: a write that fails is a message and a non-zero exit; a
//! trace never writes over an existing file without `--force`, never over its input (through a link
//! either), is refused up front when it could pass its cap, and leaves no half-written file.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

#[path = "common/cli.rs"]
mod cli;
use cli::{limited, shoal, stderr};

/// A fresh folder of this test's own.
fn folder(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shoal-out-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The names in `dir`.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_full_disk_is_an_error_for_every_command_that_prints() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // (No /dev/full on this system.)
    };
    let cases: &[&[&str]] = &[
        &["run", "--preset", "paper", "--json"],
        &["run", "--preset", "paper"],
        &["scenario", "--preset", "paper"],
        &["presets"],
        &["params"],
        &["trials", "--preset", "paper", "--seeds", "2"],
        &["bench", "--start"],
    ];
    for args in cases {
        let o = Command::new(env!("CARGO_BIN_EXE_shoal"))
            .args(*args)
            .stdout(Stdio::from(full.try_clone().unwrap()))
            .output()
            .unwrap();
        assert!(!o.status.success(), "{args:?} exited 0 on a full disk");
        assert!(
            stderr(&o).contains("cannot write to standard output"),
            "{args:?}: {}",
            stderr(&o)
        );
    }
}

#[test]
fn a_trace_never_writes_over_a_file_without_force_nor_ever_over_its_input() {
    let d = folder("over");
    let scenario = d.join("s.json");
    let o = shoal(&["scenario", "--preset", "paper"]);
    std::fs::write(&scenario, &o.stdout).unwrap();
    let s = scenario.to_str().unwrap();
    // Over the scenario itself, and over it through a link and a `..`: refused, the file intact.
    let link = d.join("link.csv");
    std::os::unix::fs::symlink(&scenario, &link).unwrap();
    let dotted = d.join("x").join("..").join("s.json");
    std::fs::create_dir_all(d.join("x")).unwrap();
    for to in [&scenario, &link, &dotted] {
        for force in [false, true] {
            let mut args = vec!["run", "--scenario", s, "--trace", to.to_str().unwrap()];
            if force {
                args.push("--force");
            }
            let o = shoal(&args);
            assert_eq!(o.status.code(), Some(2), "{args:?}");
            assert!(
                stderr(&o).contains("never writes over its input"),
                "{}",
                stderr(&o)
            );
        }
    }
    assert_eq!(
        std::fs::read(&scenario).unwrap(),
        o.stdout,
        "the scenario stays"
    );
    // A new file is written; a second time it is refused, naming --force; with it, it is written.
    let trace = d.join("t.csv");
    let t = trace.to_str().unwrap();
    assert!(shoal(&["run", "--scenario", s, "--trace", t])
        .status
        .success());
    let first = std::fs::read(&trace).unwrap();
    std::fs::write(&trace, "mine").unwrap();
    let o = shoal(&["run", "--scenario", s, "--trace", t]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(std::fs::read(&trace).unwrap(), b"mine");
    assert!(shoal(&["run", "--scenario", s, "--trace", t, "--force"])
        .status
        .success());
    assert_eq!(
        std::fs::read(&trace).unwrap(),
        first,
        "the same run, the same trace"
    );
    // Whole: a header, then one row per AUV per tick, ending at the last tick.
    let text = String::from_utf8(first).unwrap();
    assert!(text.starts_with("tick,auv,"));
    assert!(text.ends_with('\n'));
    let rows = text.lines().count() - 1;
    assert_eq!(rows % 4, 0, "four AUVs a tick");
    // A folder or a pipe is never replaced, forced or not, and nothing is run for it.
    let pipe = d.join("pipe");
    assert!(Command::new("mkfifo")
        .arg(&pipe)
        .status()
        .unwrap()
        .success());
    for to in [d.join("x"), pipe] {
        let o = shoal(&[
            "run",
            "--scenario",
            s,
            "--trace",
            to.to_str().unwrap(),
            "--force",
        ]);
        assert_eq!(o.status.code(), Some(2), "{}", to.display());
        assert!(stderr(&o).contains("is not a file"), "{}", stderr(&o));
    }
    assert!(d.join("x").is_dir());
    // No temporary file is left beside them.
    assert_eq!(names(&d), ["link.csv", "pipe", "s.json", "t.csv", "x"]);
}

/// A scenario given through a pipe is read once, and a pipe that does not end is read up to the
/// cap and refused.
#[test]
fn a_piped_scenario_is_read_once_and_an_endless_one_is_refused_at_the_cap() {
    let printed = shoal(&["scenario", "--preset", "paper"]).stdout;
    let mut child = Command::new(env!("CARGO_BIN_EXE_shoal"))
        .args(["run", "--scenario", "/dev/stdin", "--json"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child.stdin.take().unwrap().write_all(&printed).unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let from_pipe: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let direct: serde_json::Value =
        serde_json::from_slice(&shoal(&["run", "--preset", "paper", "--json"]).stdout).unwrap();
    assert_eq!(from_pipe["hash"], direct["hash"]);
    let o = limited("run --scenario /dev/zero", 1 << 20);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("larger than a scenario file may be"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_trace_that_could_pass_its_cap_is_refused_up_front_naming_every() {
    let d = folder("cap");
    // Random N and max_ticks: refused when N × (max_ticks / every + 2) rows of 80 bytes (the
    // estimate's) could pass 1 GiB, and then nothing is written; the `--every` it names is enough.
    let mut rng = shoal::rng::SimRng::new(5);
    for case in 0..6 {
        let n = 200 + (rng.uniform() * 3000.0) as u64;
        let ticks = ((1u64 << 24) as f64 / n as f64 * rng.range(1.05, 3.0)) as u64;
        let trace = d.join(format!("t{case}.csv"));
        let (nn, tt) = (n.to_string(), format!("max_ticks={ticks}"));
        let args = [
            "run",
            "--preset",
            "sandbox",
            "--agents",
            &nn,
            "--param",
            &tt,
            "--trace",
            trace.to_str().unwrap(),
            "--every",
            "1",
        ];
        assert!(n * (ticks + 2) * 80 > 1 << 30);
        let o = shoal(&args);
        assert_eq!(o.status.code(), Some(2), "{n} AUVs, {ticks} ticks");
        let e = stderr(&o);
        assert!(e.contains("--every"), "{e}");
        let every: u64 = e
            .split("--every ")
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .and_then(|k| k.parse().ok())
            .unwrap_or_else(|| panic!("{e}"));
        assert!(n * (ticks / every + 2) * 80 <= 1 << 30, "{e}");
        assert!(names(&d).is_empty(), "nothing written: {:?}", names(&d));
    }
}

/// Sizes are checked before anything is built for them: counts far past the limits are refused
/// by name within a small memory limit, and a scenario file past the cap by its size, unread.
#[test]
fn sizes_are_refused_before_anything_is_built_for_them() {
    // Under a 1 GiB address-space limit (the binary itself needs a few MB).
    let within_1gib = |args: &str| limited(args, 1 << 20);
    for (args, want) in [
        ("bench --obstacles 100000000", "--obstacles"),
        ("bench --obstacles 1000000000", "--obstacles"),
        ("bench --agents 1000000000", "--agents"),
        ("bench --preset paper --agents 1000000000", "--agents"),
        ("run --agents 1000000000", "agents"),
        ("trials --agents 1000000000 --seeds 1", "agents"),
    ] {
        let o = within_1gib(args);
        assert_eq!(o.status.code(), Some(2), "{args}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{args}: {}", stderr(&o));
    }
    // A file under the cap whose list is far past its bound (150,000 motions, 13 MB): refused at
    // the element past the bound, in a quarter of the memory the whole file would take to parse.
    let d0 = folder("lists");
    let mut v: serde_json::Value =
        serde_json::from_slice(&shoal(&["scenario", "--preset", "moving-obstacles"]).stdout)
            .unwrap();
    let one = v["motions"][0].clone();
    v["motions"] = serde_json::Value::Array(vec![one; 150_000]);
    let many = d0.join("motions.json");
    std::fs::write(&many, v.to_string()).unwrap();
    let o = limited(&format!("run --scenario {}", many.display()), 1 << 18);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("motions[256]: must have at most 256 items"),
        "{}",
        stderr(&o)
    );
    // A sparse file of 100 MiB: refused by its size.
    let d = folder("size");
    let big = d.join("big.json");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(100 << 20)
        .unwrap();
    let o = within_1gib(&format!("run --scenario {}", big.display()));
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("larger than a scenario file may be"),
        "{}",
        stderr(&o)
    );
}
