//! `cargo xtask perf`: measures the engine and the generated worlds on this machine and writes the
//! figures into the generated table of `docs/PERFORMANCE.md` (between its `perf:begin` and
//! `perf:end` marks; the rest of the file is kept). Every figure in the table comes from a run of this
//! command, with the machine and the date it ran on.

use crate::{cargo, root, run, say, Res};
use std::process::Command;

const BEGIN: &str = "<!-- perf:begin (written by `cargo xtask perf`; do not edit by hand) -->";
const END: &str = "<!-- perf:end -->";

/// The benchmark worlds timed: (AUVs, obstacles).
const BENCHES: [(usize, usize); 3] = [(64, 2), (1024, 2), (1024, 20)];
/// The generated worlds run: (family, how many).
const WORLDS: [(&str, u32); 2] = [("random", 2000), ("crowded", 200)];

fn shoal(args: &[&str]) -> Res<String> {
    let exe = root().join("target/release/shoal");
    let out = Command::new(&exe)
        .args(args)
        .output()
        .map_err(|e| format!("{}: {e}", exe.display()))?;
    if !out.status.success() {
        return Err(format!("shoal {} failed ({})", args.join(" "), out.status));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// The number after `"key": ` in a flat JSON object.
fn number(json: &str, key: &str) -> String {
    let pat = format!("\"{key}\":");
    json.find(&pat)
        .map(|i| {
            json[i + pat.len()..]
                .trim_start()
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-' || *c == 'e')
                .collect()
        })
        .unwrap_or_else(|| "?".into())
}

/// From `shoal bench` text: the figure after `label` (up to its next space).
fn after(text: &str, label: &str) -> String {
    text.find(label)
        .map(|i| {
            text[i + label.len()..]
                .split_whitespace()
                .next()
                .unwrap_or("?")
                .to_string()
        })
        .unwrap_or_else(|| "–".into())
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let rustc = Command::new("rustc")
        .arg("-V")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    let date = Command::new("date")
        .args(["-u", "+%Y-%m-%d"])
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    format!("{cores} cores of {cpu}, {rustc}, release build, {date}")
}

fn table() -> Res<String> {
    let mut t = format!("Measured on {}.\n\n", machine());
    t += "**The step benchmark** (`shoal bench --agents N --obstacles M`, 2,000 ticks after 10 of \
          warm-up; ns per AUV-step, the tick the swarm formed at):\n\n";
    t += "| N | M | all ticks | formed at tick | forming | tracking | in the gap | restoring |\n";
    t += "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (n, m) in BENCHES {
        say(&format!("shoal bench --agents {n} --obstacles {m}"));
        let (ns, os) = (n.to_string(), m.to_string());
        let out = shoal(&["bench", "--agents", &ns, "--obstacles", &os])?;
        t += &format!(
            "| {n} | {m} | {} | {} | {} | {} | {} | {} |\n",
            after(&out, "steps: "),
            after(&out, "formed at tick "),
            after(&out, "forming: "),
            after(&out, "tracking: "),
            after(&out, "in the gap: "),
            after(&out, "restoring: "),
        );
    }
    t += "\n**Generated worlds** (`shoal trials --worlds F --count K`: `random`, 2 to 32 AUVs in \
          every layout; `crowded`, the same worlds with 2 to 1,000 AUVs and clutter at the goal):\n\n";
    t += "| worlds | runs | arrived | arrived unsafely | stalled | left behind | unreachable | timeout | runs with a contact | AUV contacts | collisions |\n";
    t += "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (family, count) in WORLDS {
        say(&format!("shoal trials --worlds {family} --count {count}"));
        let c = count.to_string();
        let j = shoal(&["trials", "--worlds", family, "--count", &c, "--json"])?;
        let left = number(&j, "left_behind");
        let left = if left == "?" { "0".into() } else { left };
        t += &format!(
            "| {family} 1 to {} | {} | {} | {} | {} | {left} | {} | {} | {} | {} | {} |\n",
            count,
            number(&j, "runs"),
            number(&j, "arrived"),
            number(&j, "arrived_unsafe"),
            number(&j, "stalled"),
            number(&j, "unreachable"),
            number(&j, "timeout"),
            number(&j, "runs_with_overlap"),
            number(&j, "auv_contacts"),
            number(&j, "collisions"),
        );
    }
    Ok(t)
}

/// Builds the CLI, measures, and rewrites the generated table.
pub fn perf() -> Res {
    say("cargo build --release --bin shoal");
    let mut c = cargo();
    c.args(["build", "--release", "--bin", "shoal"]);
    run(c, "cargo build")?;
    let body = table()?;
    let path = root().join("docs/PERFORMANCE.md");
    let doc = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let block = format!("{BEGIN}\n{body}{END}");
    let doc = match (doc.find(BEGIN), doc.find(END)) {
        (Some(a), Some(b)) if b > a => format!("{}{block}{}", &doc[..a], &doc[b + END.len()..]),
        _ => {
            // After the title and its first paragraph.
            let at = doc.find("\n\n").map_or(doc.len(), |i| i + 2);
            let rest = doc[at..].find("\n\n").map_or(doc.len(), |i| at + i + 2);
            format!("{}{block}\n\n{}", &doc[..rest], &doc[rest..])
        }
    };
    std::fs::write(&path, doc).map_err(|e| format!("{}: {e}", path.display()))?;
    println!("\nwrote the generated table of {}", path.display());
    Ok(())
}
