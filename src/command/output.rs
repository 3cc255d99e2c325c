//! Where a command's output goes: standard output, or `-o FILE` written atomically.
//!
//! `-o FILE` writes a temporary file beside the target, created exclusively under an
//! unpredictable name (the `tempfile` crate), and renames it into place only once everything
//! is written, so a failure leaves the old file untouched and nothing half-written. A
//! symbolic link is written through to its target; a device, FIFO or socket is written in
//! place. The file keeps an existing target's permissions.

use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, Once};

use super::Error;

/// Writes whatever `write` writes to `output` (`None`: standard output). `input` is the
/// file the command read, which `-o` must not overwrite.
pub fn emit(
    output: Option<&str>,
    input: Option<&str>,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), Error> {
    match output {
        Some(path) => {
            refuse_input(path, input)?;
            write_atomically_with(path, write)
        }
        None => {
            stdout_open().map_err(|error| Error::Write {
                path: "standard output".into(),
                error,
            })?;
            let mut stdout = io::BufWriter::new(io::stdout().lock());
            stdout_result(write(&mut stdout).and_then(|()| stdout.flush()))
        }
    }
}

/// Set when the process started with its standard output closed (`dhomega … >&-`).
static STDOUT_CLOSED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Records that the process started with its standard output closed: the command line
/// found the descriptor closed and put /dev/null there, which would swallow the output.
pub fn standard_output_was_closed() {
    STDOUT_CLOSED.store(true, std::sync::atomic::Ordering::SeqCst);
}

/// `Ok` unless standard output was closed when the process started: then the error a
/// write to a closed descriptor gives (EBADF), which Rust's standard library would hide.
pub fn stdout_open() -> io::Result<()> {
    if STDOUT_CLOSED.load(std::sync::atomic::Ordering::SeqCst) {
        return Err(io::Error::other("it is closed"));
    }
    Ok(())
}

/// [`emit`] of a text that is already whole.
pub fn emit_text(output: Option<&str>, input: Option<&str>, text: &str) -> Result<(), Error> {
    emit(output, input, |w| w.write_all(text.as_bytes()))
}

/// A write to standard output as the command's result. A reader that stops early
/// (`dhomega derive … | head`) closes the pipe: that ends the output quietly, as in
/// other command-line tools, and is not an error.
fn stdout_result(written: io::Result<()>) -> Result<(), Error> {
    match written {
        Err(error) if error.kind() == io::ErrorKind::BrokenPipe => Ok(()),
        other => other.map_err(|error| Error::Write {
            path: "standard output".into(),
            error,
        }),
    }
}

/// `-o FILE` naming the mechanism file itself would replace the input with the output.
fn refuse_input(path: &str, input: Option<&str>) -> Result<(), Error> {
    if path.is_empty() {
        return Err(Error::Output {
            path: String::new(),
            why: "-o needs a file name",
        });
    }
    let Some(input) = input.filter(|i| *i != "-") else {
        return Ok(());
    };
    let same = match (std::fs::canonicalize(path), std::fs::canonicalize(input)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if same {
        return Err(Error::Output {
            path: path.to_owned(),
            why: "it is the mechanism file being read; choose another output file",
        });
    }
    Ok(())
}

/// The file a path finally names: a symbolic link is followed to its target, which need not
/// exist yet (a dangling link is written through, as the shell's `>` does).
fn resolve(path: &Path) -> io::Result<PathBuf> {
    let mut target = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&target) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let link = std::fs::read_link(&target)?;
                target = match target.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(target),
        }
    }
    Err(io::Error::other("too many levels of symbolic links"))
}

/// The temporary file being written, which an interrupt must not leave behind.
static PENDING: Mutex<Option<PathBuf>> = Mutex::new(None);

/// Set while the temporary file is being created and not yet in [`PENDING`]: an interrupt
/// in that window waits for its name instead of leaving it behind.
static CREATING: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// On SIGINT, SIGTERM or SIGHUP while `-o` writes, the temporary file is removed before the
/// process ends with the usual 130, so a stopped run leaves nothing behind (the `ctrlc` crate
/// waits for the signal on its own thread, where removing a file is safe).
fn remove_pending_on_interrupt() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        // Without a handler, an interrupt leaves the temporary file, as before.
        let _ = ctrlc::set_handler(|| {
            use std::sync::atomic::Ordering;
            // The main thread goes on while this one runs: it names the file in microseconds.
            for _ in 0..1000 {
                let named = PENDING.lock().map(|p| p.is_some()).unwrap_or(true);
                if named || !CREATING.load(Ordering::SeqCst) {
                    break;
                }
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
            remove_pending(PENDING.lock());
            std::process::exit(130);
        });
    });
}

/// Removes the temporary file `-o` is writing, if any, for the command line's last resort
/// when memory runs out, which ends the process at once: it allocates nothing for a path
/// shorter than a few hundred bytes, and does nothing if the lock is held.
pub fn remove_pending_now() {
    remove_pending(PENDING.try_lock().map_err(|_| ()));
}

/// Removes the pending temporary file behind `lock`, if the lock was had.
fn remove_pending<G: std::ops::Deref<Target = Option<PathBuf>>, E>(lock: Result<G, E>) {
    if let Ok(pending) = lock
        && let Some(path) = pending.as_ref()
    {
        let _ = std::fs::remove_file(path);
    }
}

fn set_pending(path: Option<PathBuf>) {
    if let Ok(mut pending) = PENDING.lock() {
        *pending = path;
    }
}

/// Writes whatever `write` writes to `path` atomically (see the module's description),
/// through a buffer.
pub fn write_atomically_with(
    path: &str,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), Error> {
    let write_error = |error| Error::Write {
        path: path.to_owned(),
        error,
    };
    // A device, FIFO or socket (`-o /dev/null`, `-o /dev/stdout`) is written in place:
    // renaming a file over it would replace the device itself. The kernel follows the links
    // here, /proc's `pipe:[…]` ones included.
    if let Ok(meta) = std::fs::metadata(path)
        && !meta.is_file()
    {
        if meta.is_dir() {
            return Err(write_error(io::Error::new(
                io::ErrorKind::IsADirectory,
                "it is a directory",
            )));
        }
        return std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .and_then(|f| {
                let mut out = io::BufWriter::new(f);
                write(&mut out)?;
                out.flush()
            })
            .map_err(write_error);
    }
    let target = resolve(Path::new(path)).map_err(write_error)?;
    let existing = std::fs::metadata(&target).ok();
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file_name = target.file_name().ok_or_else(|| {
        write_error(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a file name",
        ))
    })?;
    let prefix = format!(".{}.", file_name.to_string_lossy());
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".dhomega-tmp");
    // A new file gets the usual 0666 less the umask, not the temporary file's 0600.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    remove_pending_on_interrupt();
    CREATING.store(true, std::sync::atomic::Ordering::SeqCst);
    let temp = builder.tempfile_in(&dir);
    if let Ok(temp) = &temp {
        set_pending(Some(temp.path().to_path_buf()));
    }
    CREATING.store(false, std::sync::atomic::Ordering::SeqCst);
    let temp = temp.map_err(write_error)?;
    let result = (|| {
        let mut out = io::BufWriter::new(temp);
        write(&mut out)?;
        let temp = out.into_inner().map_err(|e| e.into_error())?;
        if let Some(meta) = &existing {
            temp.as_file().set_permissions(meta.permissions())?;
        }
        temp.as_file().sync_all()?;
        temp.persist(&target).map_err(|e| e.error)?;
        Ok(())
    })();
    set_pending(None);
    // On any error the temporary file was dropped, which removed it.
    result.map_err(write_error)
}
