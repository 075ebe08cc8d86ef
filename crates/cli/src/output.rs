//! Writing results: files, standard output, and the JSON forms of library results.
//!
//! # Design note
//!
//! *Files* ([`OutputFile`]). An output path is checked when the command starts, before any work
//! (its directory exists and takes a new file, it is not a directory), and written when the work is
//! done:
//! - a regular file, or a new one, is written to a temporary file beside its *target* (symlinks are
//!   followed, so the link stays a link), given the target's permissions (and owner, where allowed),
//!   synced, and renamed over it: a failed or interrupted run never leaves a partial file;
//! - a file with other hard links is rewritten in place from the complete contents, so that every
//!   name sees them (a rename would cut the links);
//! - a device, FIFO or socket (`/dev/stdout`, a named pipe) is written directly, never replaced.
//!
//! Temporary files are removed if the command fails, and by the interrupt handler on Ctrl-C.
//!
//! *Standard output* ([`print()`]). A closed pipe (`jaggies sample … | head -1`) ends the command
//! quietly with exit code 0; any other failure to write (a full disk) is an error with exit code 1.

use crate::error::{input, internal, CliError, Result};
use serde_json::Value;
use std::fs::{File, OpenOptions};
use std::io::{ErrorKind, Write};
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Temporary paths to remove if the process is interrupted.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn register(path: &Path) {
    PENDING.lock().unwrap_or_else(|e| e.into_inner()).push(path.to_path_buf());
}

fn unregister(path: &Path) {
    PENDING.lock().unwrap_or_else(|e| e.into_inner()).retain(|p| p != path);
}

/// Removes every pending temporary file and directory (the interrupt handler calls this).
pub fn remove_pending() {
    let pending = std::mem::take(&mut *PENDING.lock().unwrap_or_else(|e| e.into_inner()));
    for path in pending {
        if path.is_dir() {
            let _ = std::fs::remove_dir_all(&path);
        } else {
            let _ = std::fs::remove_file(&path);
        }
    }
}

/// How an output path is written.
#[derive(Debug)]
enum Target {
    /// Written to `temporary`, then renamed over `path` (symlinks resolved), with `mode`/owner kept.
    Replace { path: PathBuf, temporary: PathBuf, existing: Option<std::fs::Metadata> },
    /// A regular file with other hard links: rewritten in place.
    InPlace { path: PathBuf },
    /// A device, FIFO or socket: written directly.
    Stream { path: PathBuf },
}

/// An output file, checked before the work and written after it (see the design note).
#[derive(Debug)]
pub struct OutputFile {
    /// As the user gave it, for messages.
    shown: PathBuf,
    target: Target,
    written: bool,
}

/// Follows symlinks at `path` to the path of the file they lead to (which may not exist yet).
fn resolve_links(path: &Path) -> Result<PathBuf> {
    let mut current = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&current) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&current)
                    .map_err(|e| input(format!("{}: cannot read the link: {e}", path.display())))?;
                current = match current.parent() {
                    Some(parent) if link.is_relative() => parent.join(link),
                    _ => link,
                };
            }
            _ => return Ok(current),
        }
    }
    Err(input(format!("{}: too many levels of symbolic links", path.display())))
}

impl OutputFile {
    /// Checks `path` for writing: exit code 2 naming the path if it cannot be written.
    pub fn prepare(path: &Path) -> Result<OutputFile> {
        let shown = path.to_path_buf();
        let fail = |m: String| input(format!("{}: {m}", path.display()));
        // An existing path: let the kernel follow its links (which also handles the magic links of
        // /proc, such as /dev/stdout → /proc/self/fd/1 → pipe:[…]). A missing one: follow a
        // dangling link by hand to where the file is to be created.
        let existing = std::fs::metadata(path).ok();
        let resolved = match &existing {
            Some(m) if m.file_type().is_file() && !path.starts_with("/dev") && !path.starts_with("/proc") => {
                std::fs::canonicalize(path).map_err(|e| fail(format!("cannot resolve: {e}")))?
            }
            Some(_) => path.to_path_buf(),
            None => resolve_links(path)?,
        };
        if let Some(m) = &existing {
            let t = m.file_type();
            if t.is_dir() {
                return Err(fail("is a directory".into()));
            }
            // Under /dev and /proc (`/dev/stdout` redirected to a file, perhaps with `>>`), write
            // through what the shell opened rather than replace it.
            let special = path.starts_with("/dev") || path.starts_with("/proc");
            if special || t.is_char_device() || t.is_block_device() || t.is_fifo() || t.is_socket() {
                // Written when the results are ready (opening a FIFO without a reader blocks).
                return Ok(OutputFile { shown, target: Target::Stream { path: resolved }, written: false });
            }
            if m.nlink() > 1 {
                OpenOptions::new().append(true).open(&resolved).map_err(|e| fail(format!("cannot write: {e}")))?;
                return Ok(OutputFile { shown, target: Target::InPlace { path: resolved }, written: false });
            }
        }
        let directory = match resolved.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = resolved.file_name().ok_or_else(|| fail("not a file name".into()))?.to_string_lossy().to_string();
        if !directory.is_dir() {
            return Err(fail(format!("the directory {} does not exist", directory.display())));
        }
        let temporary = directory.join(format!(".{name}.{}.tmp", std::process::id()));
        // Creating the temporary file now checks the directory takes a new file.
        File::create(&temporary).map_err(|e| fail(format!("cannot write: {e}")))?;
        register(&temporary);
        Ok(OutputFile { shown, target: Target::Replace { path: resolved, temporary, existing }, written: false })
    }

    /// Writes `bytes` as the file's whole contents (see the design note); exit code 1 if the system
    /// fails us (a full disk).
    pub fn write(mut self, bytes: &[u8]) -> Result<()> {
        let fail = |e: std::io::Error| internal(format!("{}: cannot write: {e}", self.shown.display()));
        match &self.target {
            Target::Stream { path } => {
                let mut file = OpenOptions::new().write(true).open(path).map_err(fail)?;
                file.write_all(bytes).map_err(fail)?;
                file.flush().map_err(fail)?;
            }
            Target::InPlace { path } => {
                let mut file = OpenOptions::new().write(true).truncate(true).open(path).map_err(fail)?;
                file.write_all(bytes).map_err(fail)?;
                file.sync_all().map_err(fail)?;
            }
            Target::Replace { path, temporary, existing } => {
                let result = (|| -> std::io::Result<()> {
                    let mut file = OpenOptions::new().write(true).truncate(true).open(temporary)?;
                    file.write_all(bytes)?;
                    if let Some(m) = existing {
                        file.set_permissions(std::fs::Permissions::from_mode(m.mode() & 0o7777))?;
                        // Keep the owner where we may (as root); elsewhere the file is ours anyway.
                        let _ = std::os::unix::fs::fchown(&file, Some(m.uid()), Some(m.gid()));
                    }
                    file.sync_all()?;
                    std::fs::rename(temporary, path)
                })();
                if let Err(e) = result {
                    let _ = std::fs::remove_file(temporary);
                    unregister(temporary);
                    return Err(fail(e));
                }
                unregister(temporary);
            }
        }
        self.written = true;
        Ok(())
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if let Target::Replace { temporary, .. } = &self.target {
            if !self.written {
                let _ = std::fs::remove_file(temporary);
                unregister(temporary);
            }
        }
    }
}

/// A directory of outputs, written into a temporary directory beside it and moved into place at the
/// end, so that an interrupted run leaves nothing behind. Each finished entry replaces the entry
/// of the same name in the directory; other files there stay (so `--out docs` does not wipe docs).
pub struct OutputDirectory {
    path: PathBuf,
    temporary: PathBuf,
    done: bool,
}

/// The files `names` in the directory `dir` (created if missing), each checked before any work
/// and written atomically after it ([`OutputFile`]): the outputs of a study written into an
/// existing directory such as `docs/`, beside other files.
pub fn prepare_in(dir: &Path, names: &[String]) -> Result<Vec<OutputFile>> {
    std::fs::create_dir_all(dir).map_err(|e| input(format!("{}: cannot create: {e}", dir.display())))?;
    names.iter().map(|name| OutputFile::prepare(&dir.join(name))).collect()
}

impl OutputDirectory {
    pub fn prepare(path: &Path) -> Result<OutputDirectory> {
        let fail = |m: String| input(format!("{}: {m}", path.display()));
        if path.exists() && !path.is_dir() {
            return Err(fail("exists and is not a directory".into()));
        }
        let name = path.file_name().ok_or_else(|| fail("not a directory name".into()))?.to_string_lossy().to_string();
        let parent = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(|e| fail(format!("cannot create: {e}")))?;
        let temporary = parent.join(format!(".{name}.{}.partial", std::process::id()));
        let _ = std::fs::remove_dir_all(&temporary);
        std::fs::create_dir(&temporary).map_err(|e| fail(format!("cannot create: {e}")))?;
        register(&temporary);
        Ok(OutputDirectory { path: path.to_path_buf(), temporary, done: false })
    }

    /// Where to write the files while the work is under way.
    pub fn work(&self) -> &Path {
        &self.temporary
    }

    /// Moves the finished entries into place.
    pub fn finish(mut self) -> Result<()> {
        let fail =
            |e: std::io::Error| internal(format!("{}: cannot move the results into place: {e}", self.path.display()));
        std::fs::create_dir_all(&self.path).map_err(fail)?;
        for entry in std::fs::read_dir(&self.temporary).map_err(fail)? {
            let entry = entry.map_err(fail)?;
            let destination = self.path.join(entry.file_name());
            if destination.is_dir() && !destination.is_symlink() {
                std::fs::remove_dir_all(&destination).map_err(fail)?;
            }
            std::fs::rename(entry.path(), &destination).map_err(fail)?;
        }
        std::fs::remove_dir(&self.temporary).map_err(fail)?;
        unregister(&self.temporary);
        self.done = true;
        Ok(())
    }
}

impl Drop for OutputDirectory {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.temporary);
            unregister(&self.temporary);
        }
    }
}

/// Writes a new file inside an [`OutputDirectory`]'s work directory (which nobody else sees until
/// it is finished, so a plain write is enough); exit code 1 if the system fails us.
pub fn write_new(path: &Path, bytes: &[u8]) -> Result<()> {
    std::fs::write(path, bytes).map_err(|e| internal(format!("{}: cannot write: {e}", path.display())))
}

/// Writes `text` to standard output (see the design note).
pub fn print(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes()).and_then(|_| out.flush()).map_err(|e| match e.kind() {
        ErrorKind::BrokenPipe => CliError::BrokenPipe,
        _ => internal(format!("cannot write to standard output: {e}")),
    })
}

/// [`print()`] with a newline.
pub fn println(text: &str) -> Result<()> {
    print(&format!("{text}\n"))
}

/// A JSON value, pretty, on its own line.
pub fn print_json(value: &Value) -> Result<()> {
    println(&serde_json::to_string_pretty(value).expect("JSON of numbers and strings"))
}

/// The process's peak resident memory, where the system tells it (Linux: `VmHWM`).
pub fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// A size in bytes: a number, optionally with K, M, G or T (powers of 1024), optionally followed by
/// `B` or `iB`.
pub fn parse_bytes(s: &str) -> std::result::Result<usize, String> {
    let t = s.trim();
    let t = t.strip_suffix("iB").or_else(|| t.strip_suffix('B')).unwrap_or(t);
    let (digits, shift) = match t.chars().last() {
        Some('K') | Some('k') => (&t[..t.len() - 1], 10),
        Some('M') | Some('m') => (&t[..t.len() - 1], 20),
        Some('G') | Some('g') => (&t[..t.len() - 1], 30),
        Some('T') | Some('t') => (&t[..t.len() - 1], 40),
        _ => (t, 0),
    };
    let value: f64 = digits.trim().parse().map_err(|_| format!("'{s}' is not a size such as 512M or 4G"))?;
    if !(value.is_finite() && value >= 0.0) {
        return Err(format!("'{s}' is not a size such as 512M or 4G"));
    }
    Ok((value * (1u64 << shift) as f64) as usize)
}
