//! `cargo xtask`: build, serve, package and test the Shoal playground with nothing outside the package
//! registries. The wasm-bindgen bindings generator and test runner are linked in as a library at the
//! exact version of the `wasm-bindgen` crate, so there is nothing to `cargo install`.
//!
//! ```text
//! cargo xtask build [--names]    # wasm32 release build + bindings into www/pkg/ (--names keeps
//!                                # the function names, for Chromium's profiler)
//! cargo xtask serve [--port N]   # build, then serve www/ on 127.0.0.1 and print the URL
//! cargo xtask dist [--out DIR]   # build, then write a deployable static folder (default dist/)
//! cargo xtask test               # every test: native, wasm in headless Chromium, page tests
//! cargo xtask perf               # measure, and write docs/PERFORMANCE.md's generated table
//! ```

mod perf;

use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

type Res<T = ()> = Result<T, String>;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn cargo() -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.current_dir(root());
    c
}

fn run(mut c: Command, what: &str) -> Res {
    let status = c
        .status()
        .map_err(|e| format!("{what}: cannot start: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{what} failed ({status})"))
    }
}

fn say(s: &str) {
    println!("\n== {s}");
}

/// `rustup target add wasm32-unknown-unknown` when the target is missing.
fn ensure_wasm_target() -> Res {
    let out = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output();
    if let Ok(out) = out {
        if !String::from_utf8_lossy(&out.stdout).contains("wasm32-unknown-unknown") {
            say("rustup target add wasm32-unknown-unknown");
            let mut c = Command::new("rustup");
            c.args(["target", "add", "wasm32-unknown-unknown"]);
            run(c, "rustup target add")?;
        }
    }
    Ok(())
}

/// Builds the wasm library and writes the JS bindings into `www/pkg/`; with `names`, the module
/// keeps its name section (larger, for profiling: Chromium's profiler then names Rust functions).
fn build_with(names: bool) -> Res {
    ensure_wasm_target()?;
    say("cargo build --lib --profile wasm --target wasm32-unknown-unknown");
    let mut c = cargo();
    c.args([
        "build",
        "--lib",
        "--profile",
        "wasm",
        "--target",
        "wasm32-unknown-unknown",
        "--locked",
    ]);
    run(c, "wasm build")?;
    let wasm = root().join("target/wasm32-unknown-unknown/wasm/shoal.wasm");
    let out = root().join("www/pkg");
    say("wasm-bindgen --target web (embedded)");
    // `strip = true` would remove the target_features section wasm-bindgen reads: strip here instead.
    let mut args: Vec<std::ffi::OsString> = vec![
        "wasm-bindgen".into(),
        "--target".into(),
        "web".into(),
        "--no-typescript".into(),
        "--remove-producers-section".into(),
        "--out-dir".into(),
        out.clone().into_os_string(),
        wasm.into_os_string(),
    ];
    if !names {
        args.insert(4, "--remove-name-section".into());
    }
    wasm_bindgen_cli::wasm_bindgen::run_cli_with_args(args)
        .map_err(|e| format!("wasm-bindgen: {e:#}"))?;
    println!("wrote {}", out.display());
    Ok(())
}

/// The page's build: no names.
fn build() -> Res {
    build_with(false)
}

fn mime(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js" | "mjs") => "text/javascript; charset=utf-8",
        Some("wasm") => "application/wasm",
        Some("css") => "text/css; charset=utf-8",
        Some("json") => "application/json",
        Some("svg") => "image/svg+xml",
        Some("png") => "image/png",
        _ => "application/octet-stream",
    }
}

fn handle(mut stream: TcpStream, dir: &Path) {
    let mut reader = BufReader::new(match stream.try_clone() {
        Ok(s) => s,
        Err(_) => return,
    });
    let mut line = String::new();
    if reader.read_line(&mut line).is_err() {
        return;
    }
    // Drain the headers.
    let mut h = String::new();
    while reader.read_line(&mut h).map(|n| n > 2).unwrap_or(false) {
        h.clear();
    }
    let target = line.split_whitespace().nth(1).unwrap_or("/");
    let path = target.split(['?', '#']).next().unwrap_or("/");
    let rel = path.trim_start_matches('/');
    let rel = if rel.is_empty() || rel.ends_with('/') {
        format!("{rel}index.html")
    } else {
        rel.to_string()
    };
    let safe = !rel.split('/').any(|c| c == ".." || c.starts_with('.'));
    let file = dir.join(&rel);
    let (status, body, kind) = match (safe, std::fs::read(&file)) {
        (true, Ok(b)) => ("200 OK", b, mime(&file)),
        _ => ("404 Not Found", b"not found".to_vec(), "text/plain"),
    };
    let head = format!(
        "HTTP/1.1 {status}\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n",
        body.len()
    );
    let _ = stream.write_all(head.as_bytes());
    let _ = stream.write_all(&body);
}

/// Binds 127.0.0.1 at `port`, or the next free port up to 20 above it.
fn bind(port: u16) -> Res<TcpListener> {
    for p in port..port.saturating_add(20) {
        if let Ok(l) = TcpListener::bind(("127.0.0.1", p)) {
            return Ok(l);
        }
    }
    Err(format!("no free port on 127.0.0.1 from {port}"))
}

/// Serves `dir` on a listener until the process ends (one thread per connection).
fn serve_on(listener: TcpListener, dir: PathBuf) {
    for stream in listener.incoming().flatten() {
        let dir = dir.clone();
        std::thread::spawn(move || handle(stream, &dir));
    }
}

fn dist(out: &Path) -> Res {
    build()?;
    let www = root().join("www");
    if out.exists() {
        std::fs::remove_dir_all(out).map_err(|e| format!("cannot clear {}: {e}", out.display()))?;
    }
    copy_dir(&www, out)?;
    std::fs::write(out.join(".nojekyll"), "").map_err(|e| e.to_string())?;
    println!(
        "wrote {} (static files, relative URLs: serve from any host and sub-path)",
        out.display()
    );
    Ok(())
}

fn copy_dir(from: &Path, to: &Path) -> Res {
    std::fs::create_dir_all(to).map_err(|e| format!("{}: {e}", to.display()))?;
    for entry in std::fs::read_dir(from).map_err(|e| format!("{}: {e}", from.display()))? {
        let entry = entry.map_err(|e| e.to_string())?;
        let (src, dst) = (entry.path(), to.join(entry.file_name()));
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue;
        }
        if src.is_dir() {
            copy_dir(&src, &dst)?;
        } else {
            std::fs::copy(&src, &dst).map_err(|e| format!("{}: {e}", src.display()))?;
        }
    }
    Ok(())
}

fn which(bin: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {bin} >/dev/null 2>&1")])
        .status()
        .map(|s| s.success())
        .unwrap_or(false)
}

/// Debian's chromium and chromedriver: installed when missing and we are root; otherwise the exact
/// line to run.
fn ensure_chromium() -> Res {
    if which("chromium") && which("chromedriver") {
        return Ok(());
    }
    let line = "apt-get update && apt-get install -y chromium chromium-driver";
    let root_user = Command::new("id")
        .arg("-u")
        .output()
        .map(|o| o.stdout.starts_with(b"0"))
        .unwrap_or(false);
    if !root_user {
        return Err(format!(
            "headless Chromium is missing; install it with:\n  sudo sh -c '{line}'"
        ));
    }
    say(line);
    let mut c = Command::new("sh");
    c.args([
        "-c",
        &format!("DEBIAN_FRONTEND=noninteractive {line} >/dev/null"),
    ]);
    run(c, "apt-get install chromium chromium-driver")
}

/// npm's playwright-core (no browser download) and axe-core, from package-lock.json.
fn ensure_playwright() -> Res {
    let m = root().join("node_modules");
    if m.join("playwright-core").exists() && m.join("axe-core").exists() {
        return Ok(());
    }
    say("npm ci (playwright-core without a browser download, axe-core)");
    let mut c = Command::new("npm");
    c.current_dir(root())
        .args(["ci", "--no-audit", "--no-fund"])
        .env("PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD", "1");
    run(c, "npm ci")
}

fn test() -> Res {
    say("native checks: bash scripts/check.sh");
    let mut c = Command::new("bash");
    c.current_dir(root()).arg("scripts/check.sh");
    run(c, "scripts/check.sh")?;

    ensure_wasm_target()?;
    say("cargo clippy --target wasm32-unknown-unknown (warnings denied)");
    let mut c = cargo();
    c.args([
        "clippy",
        "--lib",
        "--target",
        "wasm32-unknown-unknown",
        "--locked",
        "--",
        "-D",
        "warnings",
    ]);
    run(c, "wasm clippy")?;

    ensure_chromium()?;
    say("wasm-bindgen-test in headless Chromium (tests/web.rs)");
    let me = std::env::current_exe().map_err(|e| e.to_string())?;
    let mut c = cargo();
    c.args([
        "test",
        "--release",
        "--target",
        "wasm32-unknown-unknown",
        "--test",
        "web",
        "--locked",
    ])
    .env(
        "CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER",
        format!("{} wasm-test-runner", me.display()),
    )
    .env("RUST_BACKTRACE", "0");
    run(c, "wasm tests")?;

    // The deployable folder (it builds first), served under a sub-path as a project page would be.
    let pages = root().join("target/pages");
    dist(&pages.join("shoal/sub-path"))?;
    ensure_playwright()?;
    let listener = bind(8400)?;
    let port = listener.local_addr().map_err(|e| e.to_string())?.port();
    let www = root().join("www");
    std::thread::spawn(move || serve_on(listener, www));
    let listener = bind(port + 1)?;
    let dist_port = listener.local_addr().map_err(|e| e.to_string())?.port();
    std::thread::spawn(move || serve_on(listener, pages));
    say(&format!(
        "page tests (node --test tests/page/) against http://127.0.0.1:{port}/"
    ));
    let mut c = Command::new("node");
    c.current_dir(root())
        .args(["--test", "--test-concurrency=1", "tests/page/"])
        .env("SHOAL_URL", format!("http://127.0.0.1:{port}/"))
        .env(
            "SHOAL_DIST_URL",
            format!("http://127.0.0.1:{dist_port}/shoal/sub-path/"),
        );
    run(c, "page tests")
}

fn arg_value(args: &[String], flag: &str) -> Option<String> {
    args.iter()
        .position(|a| a == flag)
        .and_then(|i| args.get(i + 1).cloned())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("build") => build_with(args.iter().any(|a| a == "--names")),
        Some("serve") => {
            let port = arg_value(&args, "--port")
                .and_then(|p| p.parse().ok())
                .unwrap_or(8000);
            build().and_then(|_| {
                let listener = bind(port)?;
                let port = listener.local_addr().map_err(|e| e.to_string())?.port();
                println!("\nShoal playground: http://127.0.0.1:{port}/   (Ctrl-C stops)");
                serve_on(listener, root().join("www"));
                Ok(())
            })
        }
        Some("dist") => {
            let out = arg_value(&args, "--out")
                .map(PathBuf::from)
                .unwrap_or_else(|| root().join("dist"));
            dist(&out)
        }
        Some("test") => test(),
        Some("perf") => perf::perf(),
        Some("wasm-test-runner") => {
            let rest = args[1..].iter().cloned();
            wasm_bindgen_cli::wasm_bindgen_test_runner::run_cli_with_args(
                std::iter::once("wasm-bindgen-test-runner".to_string()).chain(rest),
            )
            .map_err(|e| format!("{e:#}"))
        }
        _ => Err(
            "usage: cargo xtask build [--names] | serve [--port N] | dist [--out DIR] | test | perf"
                .into(),
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
