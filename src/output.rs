//! What the CLI reads and writes. A scenario file is read only when its size is within the cap
//! ([`read_scenario`]), so a huge file costs nothing before it is refused. Outputs are whole or
//! not at all: a file goes to a temporary name beside it and is
//! renamed over its own name only when complete ([`Whole`]), so a reader never finds half a file
//! under the name and a run stopped part-way (an error, Ctrl-C, SIGTERM) leaves the name as it was;
//! standard output keeps its first write error ([`Out`]), so a full disk or a closed pipe is a
//! message and a non-zero exit, never a silent success.

use shoal::mission::{Stepper, World};
use shoal::Error;
use std::fs::File;
use std::io::{BufWriter, StdoutLock, Write};
use std::path::{Path, PathBuf};

/// A file being written under a temporary name, renamed to its own by [`Whole::finish`] (dropped
/// unfinished, the temporary file goes).
pub struct Whole {
    path: PathBuf,
    tmp: PathBuf,
    file: Option<BufWriter<File>>,
    written: u64,
}

impl Whole {
    /// Starts writing `path`. Without `force`, an existing file (or a link) is refused, naming the
    /// flag that allows it; a folder, a pipe or a device always is.
    pub fn create(path: &Path, force: bool) -> Result<Whole, Error> {
        if let Ok(m) = path.symlink_metadata() {
            // A folder, a pipe or a device is never replaced by a file, forced or not.
            let kind = m.file_type();
            if !kind.is_file() && !kind.is_symlink() {
                return Err(Error::input(format!(
                    "{} is not a file (a folder, a pipe or a device): a trace is written to a file",
                    path.display()
                )));
            }
            if !force {
                return Err(Error::input(format!(
                    "{} exists: pass --force to write over it",
                    path.display()
                )));
            }
        }
        let name = path
            .file_name()
            .ok_or_else(|| Error::input(format!("{} names no file to write", path.display())))?;
        let tmp = path.with_file_name(format!(
            ".{}.{}.partial",
            name.to_string_lossy(),
            std::process::id()
        ));
        let file = File::create(&tmp).map_err(|e| cannot(path, e))?;
        Ok(Whole {
            path: path.to_path_buf(),
            tmp,
            file: Some(BufWriter::new(file)),
            written: 0,
        })
    }

    /// Appends `bytes`.
    pub fn write(&mut self, bytes: &[u8]) -> Result<(), Error> {
        let file = self
            .file
            .as_mut()
            .ok_or_else(|| cannot(&self.path, "closed"))?;
        file.write_all(bytes).map_err(|e| cannot(&self.path, e))?;
        self.written += bytes.len() as u64;
        Ok(())
    }

    /// Bytes written so far.
    pub fn written(&self) -> u64 {
        self.written
    }

    /// Flushes the file to the disk and gives it its name (over the old file, when forced; over a
    /// link itself, never through it).
    pub fn finish(mut self) -> Result<(), Error> {
        let file = self
            .file
            .take()
            .ok_or_else(|| cannot(&self.path, "closed"))?;
        let file = file
            .into_inner()
            .map_err(|e| cannot(&self.path, e.error()))?;
        file.sync_all().map_err(|e| cannot(&self.path, e))?;
        std::fs::rename(&self.tmp, &self.path).map_err(|e| cannot(&self.path, e))
    }
}

impl Drop for Whole {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Writes `bytes` to `path` whole ([`Whole`]).
pub fn write_whole(path: &Path, bytes: &[u8], force: bool) -> Result<(), Error> {
    let mut f = Whole::create(path, force)?;
    f.write(bytes)?;
    f.finish()
}

/// Whether `a` and `b` name the same file (through links and `..`), as far as can be told: an
/// output must never be an input.
pub fn same_file(a: &Path, b: &Path) -> bool {
    let real = |p: &Path| {
        p.canonicalize().ok().or_else(|| {
            // A file not yet there: its folder's real path and its name.
            let dir = p.parent().filter(|d| !d.as_os_str().is_empty());
            let dir = dir.map_or_else(|| Path::new(".").canonicalize(), |d| d.canonicalize());
            Some(dir.ok()?.join(p.file_name()?))
        })
    };
    matches!((real(a), real(b)), (Some(x), Some(y)) if x == y)
}

/// Most bytes a trace may take (1 GiB): larger ones are refused up front, naming `--every`.
pub const MAX_TRACE_BYTES: u64 = 1 << 30;
/// The bytes of one trace row the up-front estimate counts: more than rows take in worlds of
/// ordinary size (docs/PERFORMANCE.md's runs write fewer), with room for coordinates with more
/// digits far from the origin.
pub const TRACE_ROW_BYTES: u64 = 80;

/// Runs to the end, writing the trajectory trace to `path` as it goes (buffered: memory stays
/// flat however long the run), whole or not at all ([`Whole`]). Refused up front when
/// the run could write more than [`MAX_TRACE_BYTES`] (every AUV, every traced tick up to
/// `max_ticks`), and stopped with the same message should it get there.
pub fn run_traced(
    world: &mut World,
    path: &std::path::Path,
    every: u64,
    force: bool,
) -> Result<(), Error> {
    use shoal::trace::{rows as trace_rows, HEADER as TRACE_HEADER};
    let (n, ticks) = (world.agents() as u64, u64::from(world.params().max_ticks));
    let bytes_at_most = |every: u64| n * (ticks / every + 2) * TRACE_ROW_BYTES;
    let too_large = |what: &str| {
        let mut need = (n * ticks * TRACE_ROW_BYTES)
            .div_ceil(MAX_TRACE_BYTES)
            .max(every + 1);
        while bytes_at_most(need) > MAX_TRACE_BYTES && need < ticks {
            need += 1;
        }
        Error::field(
            "--trace",
            format!(
                "{what} {n} AUVs × up to {} traced ticks × about {TRACE_ROW_BYTES} bytes a row, more than the {} MiB a trace may take: pass --every {need} or more (or a smaller max_ticks)",
                ticks / every + 2,
                MAX_TRACE_BYTES >> 20
            ),
        )
    };
    if bytes_at_most(every) > MAX_TRACE_BYTES {
        return Err(too_large("the trace could take"));
    }
    let mut file = Whole::create(path, force)?;
    let mut rows = String::from(TRACE_HEADER);
    trace_rows(world, &mut rows);
    let mut st = Stepper::new();
    let mut traced = world.tick();
    while !world.is_done() {
        st.step(world);
        // (The step that ends a run by timeout does not advance the tick.)
        let due = world.tick() % every == 0 || world.is_done();
        if due && world.tick() != traced {
            trace_rows(world, &mut rows);
            traced = world.tick();
        }
        if rows.len() > 1 << 16 || world.is_done() {
            file.write(rows.as_bytes())?;
            rows.clear();
            if file.written() > MAX_TRACE_BYTES {
                return Err(Error::field(
                    "--trace",
                    format!(
                        "the trace passed the {} MiB a trace may take at tick {} (its rows longer than the {TRACE_ROW_BYTES} bytes the estimate counts): pass --every {} or more",
                        MAX_TRACE_BYTES >> 20,
                        world.tick(),
                        2 * every
                    ),
                ));
            }
        }
    }
    file.write(rows.as_bytes())?;
    file.finish()
}

/// A scenario (or recording) file's text, refused by its size before it is read when it is larger
/// than [`shoal::scenario::MAX_FILE_BYTES`].
pub fn read_scenario(path: &Path) -> Result<String, Error> {
    let cannot = |e: std::io::Error| {
        Error::input(format!("cannot read scenario file {}: {e}", path.display()))
    };
    use std::io::Read;
    let cap = shoal::scenario::MAX_FILE_BYTES;
    let too_large = || {
        Error::input(format!(
            "{}: larger than a scenario file may be ({} MiB)",
            path.display(),
            cap >> 20
        ))
    };
    let size = std::fs::metadata(path).map_err(cannot)?.len();
    if size > cap {
        return Err(too_large());
    }
    // (A pipe or a device has no size to ask: it is read up to the cap and no further.)
    let mut text = String::new();
    let file = File::open(path).map_err(cannot)?;
    file.take(cap + 1)
        .read_to_string(&mut text)
        .map_err(cannot)?;
    if text.len() as u64 > cap {
        return Err(too_large());
    }
    Ok(text)
}

/// Standard output that keeps its first write error for [`Out::done`].
pub struct Out<'a> {
    out: StdoutLock<'a>,
    error: Option<std::io::Error>,
}

impl Out<'_> {
    /// Standard output, locked.
    pub fn new() -> Out<'static> {
        Out {
            out: std::io::stdout().lock(),
            error: None,
        }
    }

    /// Writes `s` (nothing more once a write has failed).
    pub fn put(&mut self, s: &str) {
        if self.error.is_none() {
            if let Err(e) = self.out.write_all(s.as_bytes()) {
                self.error = Some(e);
            }
        }
    }

    /// Flushes; the first write error, if there was one, as a message.
    pub fn done(mut self) -> Result<(), Error> {
        if self.error.is_none() {
            self.error = self.out.flush().err();
        }
        match self.error {
            Some(e) => Err(Error::input(format!(
                "cannot write to standard output: {e}"
            ))),
            None => Ok(()),
        }
    }
}

fn cannot(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::input(format!("cannot write {}: {e}", path.display()))
}
