use shoal::*;
fn main() {
    let name = std::env::args().nth(1).unwrap_or("paper".into());
    let seeds: u64 = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1);
    let tracker = std::env::args().nth(3);
    for seed in 1..=seeds {
        let mut s = preset(&name).unwrap();
        s.seed = seed;
        if let Some(t) = &tracker {
            if t != "-" {
                s.tracker = Tracker::from_name(t).unwrap();
            }
        }
        if let Some(j) = std::env::args().nth(4) {
            let mut v = serde_json::to_value(&s.params).unwrap();
            let o: serde_json::Value = serde_json::from_str(&j).unwrap();
            for (k, x) in o.as_object().unwrap() {
                v[k] = x.clone();
            }
            s.params = serde_json::from_value(v).unwrap();
        }
        let mut w = World::new(s).unwrap();
        Stepper::new().run_to_end(&mut w);
        println!(
            "seed {seed}: {} ticks={} coll={} minclear={:.2} minsep={:.2} errs={:?}",
            w.outcome().name(),
            w.tick,
            w.collisions,
            w.min_clearance,
            w.min_separation,
            w.errors
                .iter()
                .map(|e| (e * 1000.0).round() / 1000.0)
                .collect::<Vec<_>>()
        );
        if seeds == 1 {
            println!("final {:?}\nkeys {:?}", w.positions, w.key_points);
        }
        if seeds == 1 {
            for e in &w.events {
                println!(
                    "  {:>5} {:<13} {} | {:?}",
                    e.tick,
                    e.phase.name(),
                    e.why,
                    e.positions.first()
                );
            }
        }
    }
}
#[allow(dead_code)]
fn unused() {}
