//! Trials beyond one machine: four shards run as separate processes and merged give the
//! unsharded batch's statistics bit for bit; the slices cover any batch exactly once; a merge of
//! the wrong files is refused naming the file and line: shards of batches that differ in anything
//! that defines them, and edited lines.

use shoal::shard::{merge, trial_line, Shard};
use shoal::trials::{run_batch, Trial};
#[path = "common/cli.rs"]
mod cli;
use cli::shoal;
use std::process::Command;

fn dir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("shoal-shards-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn four_shards_in_four_processes_merge_to_the_unsharded_batch() {
    let d = dir();
    for (batch, flags) in [
        (
            "seeds",
            vec!["--preset", "paper", "--seeds", "103", "--first", "7"],
        ),
        (
            "worlds",
            vec!["--worlds", "random", "--count", "9", "--seed", "40"],
        ),
    ] {
        // Four processes at once, as four machines would run them.
        let children: Vec<_> = (1..=4)
            .map(|k| {
                let path = d.join(format!("{batch}-{k}.jsonl"));
                let file = std::fs::File::create(&path).unwrap();
                let shard = format!("{k}/4");
                let mut args = vec!["trials"];
                args.extend(&flags);
                args.extend(["--shard", &shard, "--format", "jsonl"]);
                let child = Command::new(env!("CARGO_BIN_EXE_shoal"))
                    .args(&args)
                    .stdout(file)
                    .stderr(std::process::Stdio::null())
                    .spawn()
                    .unwrap();
                (path, child)
            })
            .collect();
        let mut files = Vec::new();
        for (path, mut child) in children {
            assert!(child.wait().unwrap().success());
            files.push(path.display().to_string());
        }
        files.reverse(); // any order
        let mut args = vec!["merge", "--json"];
        args.extend(files.iter().map(String::as_str));
        let merged = shoal(&args);
        assert!(
            merged.status.success(),
            "{}",
            String::from_utf8_lossy(&merged.stderr)
        );
        let mut whole = vec!["trials", "--json"];
        whole.extend(&flags);
        let whole = shoal(&whole);
        assert!(whole.status.success());
        assert_eq!(
            merged.stdout, whole.stdout,
            "{batch}: the merge is the batch, bit for bit"
        );
    }
}

#[test]
fn the_slices_cover_any_batch_exactly_once() {
    let mut rng = shoal::rng::SimRng::new(9);
    for _ in 0..2000 {
        let first = (rng.uniform() * 1e6) as u64;
        let count = 1 + (rng.uniform() * 500.0) as u64;
        let n = 1 + (rng.uniform() * 40.0) as u64;
        let mut next = first;
        for k in 1..=n {
            let (a, c) = Shard { k, n }.slice(first, count);
            assert_eq!(a, next, "slices are contiguous");
            next = a + c;
        }
        assert_eq!(next, first + count, "and cover the batch");
    }
    // The largest batch in the most shards, at the top of the seeds: no overflow.
    let (a, c) = Shard {
        k: 100_000,
        n: 100_000,
    }
    .slice(u64::MAX - 999_999, 1_000_000);
    assert_eq!(a + c - 1, u64::MAX);
    for bad in ["0/4", "5/4", "4", "a/b", "1/100001", "-1/3", ""] {
        let e = Shard::parse(bad).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("--shard"), "{bad}");
    }
}

#[test]
fn a_run_line_reads_back_exactly_and_a_wrong_merge_is_refused_by_name() {
    let s = shoal::preset("paper").unwrap();
    let trials = run_batch(&s, 1, 6, 2, |_| {}).unwrap();
    // With no obstacle a clearance is infinite: written null, read back +∞.
    let mut odd: Trial = trials[0];
    odd.min_clearance = f64::INFINITY;
    let header = |k: u64, n: u64| {
        shoal::shard::header_line(&shoal::shard::Header {
            title: "t".into(),
            first: 1,
            count: 6,
            shard: k,
            of: n,
            identity: shoal::shard::identity("seeds", &s),
            check: None,
        })
    };
    let file = |k: u64, n: u64, ts: &[Trial]| {
        let mut t = header(k, n) + "\n";
        for x in ts {
            t += &(trial_line(x) + "\n");
        }
        t
    };
    let f = |name: &str, text: String| (name.to_string(), text);
    let mut ts = trials.clone();
    ts[0] = odd;
    let (b, back) = merge(&[f("b", file(2, 2, &ts[3..])), f("a", file(1, 2, &ts[..3]))]).unwrap();
    assert_eq!(b.count, 6);
    assert_eq!(back, ts, "every field back, bit for bit");
    let refusal = |files: &[(String, String)]| merge(files).unwrap_err().to_string();
    assert!(refusal(&[f("a", file(1, 2, &ts[..3]))]).contains("shard 2 of 2 is missing"));
    assert!(
        refusal(&[f("a", file(1, 2, &ts[..2])), f("b", file(2, 2, &ts[3..]))])
            .starts_with("a: shard 1 is cut short")
    );
    assert!(
        refusal(&[f("a", file(1, 2, &ts[..3])), f("b", file(2, 2, &ts[2..]))])
            .starts_with("b:2.seed: expected seed 4")
    );
    assert!(
        refusal(&[f("a", file(1, 2, &ts[..3])), f("b", file(2, 3, &ts[3..]))])
            .starts_with("b:1: is of another batch")
    );
    assert!(
        refusal(&[f("a", file(1, 2, &ts[..3])), f("c", file(1, 2, &ts[..3]))])
            .contains("shard 1 is also in a")
    );
    assert!(refusal(&[f("a", "not json".into())]).starts_with("a:1:"));
    // An edited run or header does not match its checksum.
    let edited = file(1, 1, &ts).replace("\"reason\":\"arrived\"", "\"reason\":\"bored\"");
    assert!(refusal(&[f("a", edited)]).starts_with("a:2: does not match its checksum"));
    let edited = file(1, 1, &ts).replacen("\"title\":\"t\"", "\"title\":\"u\"", 1);
    assert!(refusal(&[f("a", edited)]).starts_with("a:1: does not match its checksum"));
    assert!(refusal(&[f("a", String::new())]).starts_with("a: is empty"));
}

#[test]
fn the_slurm_array_script_runs_its_shards_and_they_merge() {
    let out = dir().join("slurm");
    let _ = std::fs::remove_dir_all(&out);
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/deploy/slurm-trials.sh");
    for k in 1..=3 {
        // As Slurm would start task K of an array of 3.
        let st = Command::new("bash")
            .args([script, "--preset", "triangle", "--seeds", "20"])
            .env("SLURM_ARRAY_TASK_ID", k.to_string())
            .env("SLURM_ARRAY_TASK_COUNT", "3")
            .env("SHOAL", env!("CARGO_BIN_EXE_shoal"))
            .env("OUT", &out)
            .stderr(std::process::Stdio::null())
            .status()
            .unwrap();
        assert!(st.success());
    }
    let files: Vec<String> = (1..=3)
        .map(|k| out.join(format!("shard-{k}.jsonl")).display().to_string())
        .collect();
    assert!(!out.join("shard-1.jsonl.part").exists());
    let mut args = vec!["merge", "--json"];
    args.extend(files.iter().map(String::as_str));
    let merged = shoal(&args);
    assert!(merged.status.success());
    let whole = shoal(&["trials", "--json", "--preset", "triangle", "--seeds", "20"]);
    assert_eq!(merged.stdout, whole.stdout);
}

/// Shards of one batch but for one thing (a parameter, the vehicle, N, the shape, the tracker, the
/// worlds' family, another file of the same name): merging them is refused, naming what differs.
#[test]
fn shards_of_batches_that_differ_are_refused_naming_what_differs() {
    let d = dir().join("mixed");
    std::fs::create_dir_all(&d).unwrap();
    let shard = |name: &str, k: u64, flags: &[&str]| {
        let mut args = vec!["trials", "--shard"];
        let ks = format!("{k}/2");
        args.push(&ks);
        args.extend(["--format", "jsonl"]);
        if !flags.contains(&"--worlds") {
            args.extend(["--seeds", "4"]);
        }
        args.extend(flags);
        let o = shoal(&args);
        assert!(o.status.success(), "{args:?}");
        let path = d.join(format!("{name}-{k}.jsonl"));
        std::fs::write(&path, &o.stdout).unwrap();
        path.display().to_string()
    };
    // Another file named as the preset, with one obstacle moved.
    let mut other: serde_json::Value =
        serde_json::from_slice(&shoal(&["scenario", "--preset", "paper"]).stdout).unwrap();
    other["obstacles"][0]["center"][0] = serde_json::json!(31.0);
    let other_path = d.join("paper.json");
    std::fs::write(&other_path, other.to_string()).unwrap();
    let other_path = other_path.display().to_string();
    let base = ["--preset", "paper"];
    let first = shard("base", 1, &base);
    for (what, flags, names) in [
        (
            "param",
            vec!["--preset", "paper", "--param", "w=0.6"],
            "params",
        ),
        (
            "vehicle",
            vec!["--preset", "paper", "--vehicle", "unicycle"],
            "vehicle",
        ),
        (
            "agents",
            vec!["--preset", "paper", "--agents", "6"],
            "agents",
        ),
        (
            "shape",
            vec!["--preset", "paper", "--shape", "ring"],
            "shape",
        ),
        (
            "tracker",
            vec!["--preset", "paper", "--tracker", "som"],
            "tracker",
        ),
        (
            "file",
            vec!["--scenario", other_path.as_str()],
            "scenario_hash",
        ),
    ] {
        let second = shard(what, 2, &flags);
        let o = shoal(&["merge", &first, &second]);
        assert_eq!(o.status.code(), Some(2), "{what}");
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(
            e.contains("is of another batch") && e.contains(&format!("its {names} is")),
            "{what}: {e}"
        );
    }
    // Worlds of two families.
    let w = |family: &str, k| shard(family, k, &["--worlds", family, "--count", "4"]);
    let o = shoal(&["merge", &w("random", 1), &w("crowded", 2)]);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(e.contains("its batch is crowded worlds"), "{e}");
    // An override of every world, though the first world is as it would be without it.
    let plain = w("random", 1);
    let diamond = shard(
        "diamond",
        2,
        &["--worlds", "random", "--count", "4", "--shape", "diamond"],
    );
    let o = shoal(&["merge", &plain, &diamond]);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(e.contains("its overrides is shape diamond"), "{e}");
    // The same batch merges.
    let o = shoal(&["merge", &first, &shard("base", 2, &base)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}
