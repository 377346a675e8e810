//! What the CLI writes, whole or not at all: a file goes to a temporary name beside it and is
//! renamed over its own name only when complete ([`Whole`]), so a reader never finds half a file
//! under the name and a run stopped part-way (an error, Ctrl-C, SIGTERM) leaves the name as it was;
//! standard output keeps its first write error ([`Out`]), so a full disk or a closed pipe is a
//! message and a non-zero exit, never a silent success.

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
    /// Starts writing `path`. Without `force`, an existing path (a file, a directory or a link to
    /// either) is refused, naming the flag that allows it.
    pub fn create(path: &Path, force: bool) -> Result<Whole, Error> {
        if !force && path.symlink_metadata().is_ok() {
            return Err(Error::input(format!(
                "{} exists: pass --force to write over it",
                path.display()
            )));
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
