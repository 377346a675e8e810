//! `shoal`: the command-line face of the engine. Runs scenarios headless, prints summaries, runs
//! batches of seeds, writes the paper's figures as SVG and measures the step cost.
//!
//! ```text
//! shoal run --preset paper --seed 1 [--json]
//! shoal run --scenario FILE.json [--tracker pso|som|som-exclusive] [--shape NAME] [--agents N]
//! shoal scenario --preset NAME        # print a preset as a scenario file
//! shoal presets                        # list the presets
//! shoal figures --out DIR              # Figs. 1–5 as SVG
//! shoal trials --preset paper --seeds 1000
//! shoal bench --agents 64 --obstacles 20 --steps 2000
//! ```

#[cfg(not(target_arch = "wasm32"))]
mod bench;
#[cfg(not(target_arch = "wasm32"))]
mod output;
#[cfg(not(target_arch = "wasm32"))]
mod pick;

#[cfg(not(target_arch = "wasm32"))]
mod cli {
    use crate::output;
    use crate::pick::Pick;
    use clap::{Parser, Subcommand};
    use shoal::mission::{Stepper, World};
    use shoal::report::Summary;
    use shoal::scenario::{preset, PRESETS};
    use shoal::trials::{run_batch, Stats};
    use shoal::Error;
    use std::io::IsTerminal;
    use std::time::Instant;

    #[derive(Parser)]
    #[command(
        name = "shoal",
        version,
        about = "Formation tracking with improved PSO and APF (Yue Li, ICJE 2021)"
    )]
    struct Cli {
        #[command(subcommand)]
        command: Command,
    }

    #[derive(Subcommand)]
    enum Command {
        /// Run one scenario to its end and print a summary.
        Run {
            #[command(flatten)]
            pick: Pick,
            /// Print one JSON object instead of text.
            #[arg(long)]
            json: bool,
            /// Write every AUV's trajectory to this CSV file: tick, auv, x, y, phase, error.
            #[arg(long, value_name = "FILE.csv")]
            trace: Option<std::path::PathBuf>,
            /// With `--trace`: every k-th tick (the first and the last always).
            #[arg(long, value_name = "K", default_value_t = 1, requires = "trace")]
            every: u64,
            /// With `--trace`: write over an existing file (never over the scenario read).
            #[arg(long, requires = "trace")]
            force: bool,
        },
        /// Print a preset, or a random world, as a scenario file to start from.
        Scenario {
            /// The preset's name (see `shoal presets`).
            #[arg(long, default_value = "paper")]
            preset: String,
            /// Print the random world of this seed instead (the worlds of `trials --worlds random`).
            #[arg(long, value_name = "SEED", conflicts_with = "preset")]
            random_world: Option<u64>,
            /// Print the crowded world of this seed instead (`trials --worlds crowded`).
            #[arg(long, value_name = "SEED", conflicts_with_all = ["preset", "random_world"])]
            crowded_world: Option<u64>,
        },
        /// List the presets.
        Presets,
        /// List every parameter: name, symbol, default, allowed values, unit, what it is.
        Params,
        /// Write the paper's Figs. 1–5 and each shape's family (4, 16, 100, 1,000 AUVs) as SVG files.
        Figures {
            /// Output folder (created if missing).
            #[arg(long, default_value = "figures")]
            out: std::path::PathBuf,
            /// Seed for the runs.
            #[arg(long, default_value_t = 1)]
            seed: u64,
            /// Only the shape families (docs/shapes/ holds them as written).
            #[arg(long)]
            shapes: bool,
        },
        /// Run many seeds and print the statistics.
        Trials {
            #[command(flatten)]
            pick: Pick,
            /// How many seeds, starting at `--first`.
            #[arg(long, default_value_t = 100, conflicts_with = "worlds")]
            seeds: u64,
            /// The first seed.
            #[arg(long, default_value_t = 1, conflicts_with = "worlds")]
            first: u64,
            /// Print one JSON object instead of text.
            #[arg(long)]
            json: bool,
            /// Run generated worlds instead of one scenario's seeds: `random` (see `worlds.rs`), or
            /// `crowded` (the same worlds with 2 to 1,000 AUVs and clutter at the goal); `--seed`
            /// is the first world's seed, `--count` how many; the other overrides apply to every
            /// world.
            #[arg(long, value_parser = ["random", "crowded"], conflicts_with_all = ["preset", "scenario"])]
            worlds: Option<String>,
            /// How many worlds (with `--worlds`) [default: 100].
            #[arg(long)]
            count: Option<u64>,
            /// Run every seed twice, as point masses and as unicycles (`vehicle.rs`), and print
            /// both.
            #[arg(long, conflicts_with = "vehicle")]
            compare_vehicles: bool,
            /// Run only the K-th of N slices of the seeds (or worlds), e.g. `--shard 3/8`: one
            /// process of a batch spread over machines (`shoal merge` joins them; `deploy/`).
            #[arg(long, value_name = "K/N")]
            shard: Option<String>,
            /// What to print: `text` (the statistics), `json` (the same as one JSON object, as
            /// `--json`), or `jsonl` (a header line, then one JSON line per run, for `shoal merge`).
            #[arg(long, value_parser = ["text", "json", "jsonl"], conflicts_with = "json")]
            format: Option<String>,
        },
        /// Join the JSON-lines files of a batch's shards (`trials --shard K/N --format jsonl`)
        /// and print the batch's statistics: the same, bit for bit, as the batch run in one piece.
        Merge {
            /// The shard files, in any order.
            #[arg(required = true)]
            files: Vec<std::path::PathBuf>,
            /// Print one JSON object instead of text.
            #[arg(long)]
            json: bool,
        },
        /// Measure the engine's step cost in ns per AUV-step.
        Bench {
            /// Number of AUVs.
            #[arg(long, default_value_t = 64)]
            agents: usize,
            /// Number of obstacles (the paper's two, then circles) [default: 2]; not with `--preset`.
            #[arg(long, conflicts_with = "preset")]
            obstacles: Option<usize>,
            /// Ticks to time.
            #[arg(long, default_value_t = 2000)]
            steps: u64,
            /// Time a preset (with `--agents` AUVs) instead of the benchmark world, e.g. to compare
            /// with the browser build.
            #[arg(long)]
            preset: Option<String>,
            /// Print the world's start as JSON instead of timing: the scenario, every AUV's
            /// position and its key point's offset in the leader's frame (what the JavaScript step
            /// in `benches/js-step.mjs` starts from, so both time the same world).
            #[arg(long)]
            start: bool,
        },
    }

    /// Most ticks `--steps` and `--every` take: the largest `max_ticks` (the parameter table's).
    fn max_ticks() -> u64 {
        match shoal::params::info("max_ticks").map(|i| i.kind) {
            Some(shoal::params::Kind::Count { hi, .. }) => hi,
            _ => u64::from(u32::MAX),
        }
    }

    fn run() -> Result<(), Error> {
        let cli = Cli::parse();
        let mut out = output::Out::new();
        match cli.command {
            Command::Run {
                pick,
                json,
                trace,
                every,
                force,
            } => {
                let text = pick.text()?;
                let world = match pick.recording(trace.is_some(), text.as_deref())? {
                    Some(world) => world,
                    None => {
                        let mut world = World::new(pick.load_from(text.as_deref())?)?;
                        match trace {
                            Some(path) => {
                                if let Some(input) = &pick.scenario {
                                    if output::same_file(&path, input) {
                                        return Err(Error::field("--trace", format!("{} is the scenario read: a trace never writes over its input", path.display())));
                                    }
                                }
                                shoal::error::check_count("--every", every, 1, max_ticks())?;
                                output::run_traced(&mut world, &path, every, force)?
                            }
                            None => Stepper::new().run_to_end(&mut world),
                        }
                        world
                    }
                };
                let sum = Summary::of(&world);
                out.put(&if json {
                    sum.to_json() + "\n"
                } else {
                    sum.to_text()
                });
            }
            Command::Scenario {
                preset: name,
                random_world,
                crowded_world,
            } => {
                let s = match (random_world, crowded_world) {
                    (Some(seed), _) => shoal::worlds::random_world(seed),
                    (_, Some(seed)) => shoal::worlds::crowded_world(seed),
                    _ => preset(&name)?,
                };
                out.put(&(s.to_json() + "\n"));
            }
            Command::Presets => {
                for (name, what) in PRESETS {
                    out.put(&format!("{name:<14} {what}\n"));
                }
            }
            Command::Params => {
                let d = serde_json::to_value(shoal::Params::default())
                    .map_err(|e| Error::input(e.to_string()))?;
                for i in shoal::params::TABLE {
                    use shoal::params::Kind;
                    let allowed = match i.kind {
                        Kind::Real { lo, hi } => format!("[{lo}, {hi}]"),
                        Kind::MaybeReal { lo, hi } => format!("[{lo}, {hi}] or none"),
                        Kind::Count { lo, hi } => format!("whole [{lo}, {hi}]"),
                        Kind::Switch => "true | false".to_string(),
                        Kind::Choice { of } => of.join(" | "),
                    };
                    let line = format!(
                        "{:<20} {:<15} {:<9} {:<26} {:<7} {} ({})\n",
                        i.name,
                        i.symbol,
                        d[i.name].to_string(),
                        allowed,
                        i.unit,
                        i.what,
                        i.formula
                    );
                    out.put(&line);
                }
            }
            Command::Figures {
                out: dir,
                seed,
                shapes,
            } => {
                std::fs::create_dir_all(&dir)
                    .map_err(|e| Error::input(format!("cannot create {}: {e}", dir.display())))?;
                let paper = if shapes {
                    Vec::new()
                } else {
                    shoal::figures::all(seed)?
                };
                let paper = paper.into_iter().map(|(name, svg)| (name.to_string(), svg));
                let p = shoal::Params::default();
                for (name, svg) in paper.chain(shoal::figures::families(&p)) {
                    let path = dir.join(name);
                    output::write_whole(&path, svg.as_bytes(), true)?;
                    out.put(&format!("wrote {}\n", path.display()));
                }
            }
            Command::Merge { files, json } => {
                let mut texts = Vec::with_capacity(files.len());
                for f in &files {
                    let text = std::fs::read_to_string(f).map_err(|e| {
                        Error::input(format!("cannot read shard file {}: {e}", f.display()))
                    })?;
                    texts.push((f.display().to_string(), text));
                }
                let (batch, trials) = shoal::shard::merge(&texts)?;
                let stats = Stats::of(&trials);
                if json {
                    // (Through a JSON value, as `trials --json` prints it: keys in order.)
                    let v = serde_json::to_value(&stats).unwrap_or_default();
                    out.put(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
                } else {
                    out.put(&format!(
                        "{} merged from {} shards\n",
                        batch.title, batch.of
                    ));
                    out.put(&stats.to_text());
                    out.put(&results_hash(&trials));
                }
            }
            Command::Trials {
                pick,
                seeds,
                first,
                json,
                worlds,
                count,
                compare_vehicles,
                shard,
                format,
            } => {
                let json = json || format.as_deref() == Some("json");
                let jsonl = format.as_deref() == Some("jsonl");
                if jsonl && compare_vehicles {
                    return Err(Error::field(
                        "--format",
                        "jsonl is one batch's shard file; --compare-vehicles runs two (print them as text or json)",
                    ));
                }
                if pick.seed.is_some() && worlds.is_none() {
                    return Err(Error::field(
                        "--seed",
                        "a batch of seeds runs --first and the --seeds after it; --seed is the first world's, with --worlds",
                    ));
                }
                if count.is_some() && worlds.is_none() {
                    return Err(Error::field(
                        "--count",
                        "counts generated worlds, with --worlds: a scenario's seeds are --seeds and --first",
                    ));
                }
                let count = count.unwrap_or(100);
                if worlds.is_some() {
                    shoal::trials::check_batch(pick.seed.unwrap_or(1), count, "--seed", "--count")?;
                } else {
                    shoal::trials::check_batch(first, seeds, "--first", "--seeds")?;
                }
                // The batch, and the slice of it this process runs.
                let batch = if worlds.is_some() {
                    (pick.seed.unwrap_or(1), count)
                } else {
                    (first, seeds)
                };
                let shard = shard
                    .as_deref()
                    .map(shoal::shard::Shard::parse)
                    .transpose()?;
                let (run_first, run_count) = shard.map_or(batch, |s| s.slice(batch.0, batch.1));
                let tty = std::io::stderr().is_terminal();
                let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
                let t0 = Instant::now();
                let total = run_count;
                let what = if worlds.is_some() { "worlds" } else { "seeds" };
                let mut printed = 0;
                let mut progress = |done: u64| {
                    if tty {
                        eprint!("\r{done}/{total} {what}");
                        if done == total {
                            eprintln!();
                        }
                    } else {
                        while printed + 1000 <= done {
                            printed += 1000;
                            eprintln!("{printed}/{total} {what}");
                        }
                    }
                };
                let vehicles: &[Option<&str>] = if compare_vehicles {
                    &[Some("point-mass"), Some("unicycle")]
                } else {
                    &[None]
                };
                let mut all = serde_json::Map::new();
                for vehicle in vehicles {
                    let pick = Pick {
                        vehicle: vehicle.map(str::to_string).or(pick.vehicle.clone()),
                        ..pick.clone()
                    };
                    // (A shard of more shards than runs may have none to run.)
                    let (trials, title, identity) = if worlds.is_some() {
                        let first = pick.seed.unwrap_or(1);
                        let crowded = worlds.as_deref() == Some("crowded");
                        let make = |seed: u64| {
                            let mut s = if crowded {
                                shoal::worlds::crowded_world(seed)
                            } else {
                                shoal::worlds::random_world(seed)
                            };
                            Pick {
                                seed: None,
                                ..pick.clone()
                            }
                            .apply(&mut s)
                            .map(|()| s)
                        };
                        let trials = if run_count == 0 {
                            Vec::new()
                        } else {
                            shoal::trials::run_many(
                                run_first,
                                run_count,
                                threads,
                                &mut progress,
                                make,
                            )?
                        };
                        let family = if crowded { "crowded" } else { "random" };
                        let title = shoal::trials::title_of_worlds(family, first, count);
                        let identity = shoal::shard::identity_of_worlds(
                            family,
                            &make(first)?,
                            &pick.overrides(),
                        );
                        (trials, title, identity)
                    } else {
                        let s = pick.load()?;
                        let trials = if run_count == 0 {
                            Vec::new()
                        } else {
                            run_batch(&s, run_first, run_count, threads, &mut progress)?
                        };
                        let title = shoal::trials::title_of_seeds(&s, first, seeds);
                        (trials, title, shoal::shard::identity("seeds", &s))
                    };
                    if jsonl {
                        let (k, n) = shard.map_or((1, 1), |s| (s.k, s.n));
                        let header = shoal::shard::Header {
                            title: title.clone(),
                            first: batch.0,
                            count: batch.1,
                            shard: k,
                            of: n,
                            identity,
                            check: None,
                        };
                        let mut text = shoal::shard::header_line(&header) + "\n";
                        for t in &trials {
                            text += &shoal::shard::trial_line(t);
                            text.push('\n');
                        }
                        out.put(&text);
                        continue;
                    }
                    let title = match shard {
                        Some(s) => format!(
                            "{title}, shard {}/{} (runs {run_first}..{})",
                            s.k,
                            s.n,
                            run_first + run_count
                        ),
                        None => title,
                    };
                    let stats = Stats::of(&trials);
                    if json {
                        let v = serde_json::to_value(&stats).unwrap_or_default();
                        if !compare_vehicles {
                            out.put(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
                        }
                        all.insert(vehicle.unwrap_or("").to_string(), v);
                    } else {
                        let by = vehicle.map_or(String::new(), |v| format!(", vehicle {v}"));
                        let line = format!(
                            "{title}{by} in {:.3} s on {threads} threads\n",
                            t0.elapsed().as_secs_f64()
                        );
                        out.put(&line);
                        out.put(&stats.to_text());
                        out.put(&results_hash(&trials));
                    }
                }
                if json && compare_vehicles {
                    let v = serde_json::Value::Object(all);
                    out.put(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
                }
            }
            Command::Bench {
                agents,
                obstacles,
                steps,
                preset: name,
                start,
            } => {
                shoal::error::check_count("--steps", steps, 1, max_ticks())?;
                let obstacles = obstacles.unwrap_or(2);
                // The counts before anything is built for them.
                let most = |n| n as u64;
                shoal::error::check_count(
                    "--agents",
                    agents as u64,
                    1,
                    most(shoal::scenario::MAX_AGENTS),
                )?;
                shoal::error::check_count(
                    "--obstacles",
                    obstacles as u64,
                    0,
                    most(shoal::scenario::MAX_OBSTACLES),
                )?;
                let s = match name {
                    Some(name) => {
                        let mut s = preset(&name)?;
                        s.set_agents(agents);
                        s.validate()?;
                        s
                    }
                    None => shoal::scenario::bench_scenario(agents, obstacles)?,
                };
                let obstacles = s.obstacles.len();
                let mut world = World::new(s)?;
                if start {
                    out.put(&(bench_start(&world) + "\n"));
                    return out.done();
                }
                let mut stepper = Stepper::new();
                // Warm up the scratch buffers, then time.
                for _ in 0..10 {
                    stepper.step(&mut world);
                }
                let t = crate::bench::time_by_phase(&mut world, &mut stepper, steps);
                let n = world.live();
                let ns = t.total.per_auv_step(n).unwrap_or(0.0);
                let mut text = format!(
                    "{agents} AUVs, {obstacles} obstacles, {} steps: {ns:.2} ns per AUV-step ({} phase at the end)\n",
                    t.total.ticks,
                    world.phase().name()
                );
                match t.formed_at {
                    Some(k) => text += &format!("  formed at tick {k}\n"),
                    None if world.phase() == shoal::Phase::Forming => {
                        text += "  still forming at the end\n";
                    }
                    None => {}
                }
                for (name, spent) in crate::bench::PHASE_GROUPS.iter().zip(t.phases) {
                    if let Some(ns) = spent.per_auv_step(n) {
                        text += &format!(
                            "  {name}: {ns:.2} ns per AUV-step over {} ticks\n",
                            spent.ticks
                        );
                    }
                }
                out.put(&text);
            }
        }
        out.done()
    }

    /// The start of `world` as `shoal bench --start` prints it.
    fn bench_start(world: &World) -> String {
        use shoal::geometry::Planar;
        let xy = |v: shoal::geometry::Vec2| serde_json::json!([v.x, v.y]);
        let (q, h) = (world.leader_key(), world.heading());
        let (c, s) = (libm::cos(h), libm::sin(h));
        let scenario: serde_json::Value =
            serde_json::from_str(&world.scenario().to_json()).unwrap_or_default();
        serde_json::json!({
            "scenario": scenario,
            "positions": world.positions().iter().map(|x| xy(*x)).collect::<Vec<_>>(),
            "offsets": world.targets().iter().map(|t| xy((*t - q).rotate_cs(c, -s))).collect::<Vec<_>>(),
            "leader_key": xy(q),
            "heading": h,
        })
        .to_string()
    }

    /// The batch's results hash as `trials` and `merge` print it (the page's Trials panel shows
    /// the same).
    fn results_hash(trials: &[shoal::trials::Trial]) -> String {
        format!(
            "results hash: {:016x} (FNV-1a of the runs' JSON lines)\n",
            shoal::shard::results_hash(trials)
        )
    }

    pub fn main() -> std::process::ExitCode {
        match run() {
            Ok(()) => std::process::ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("shoal: {e}");
                std::process::ExitCode::from(2)
            }
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cli::main()
}

#[cfg(target_arch = "wasm32")]
fn main() {}
