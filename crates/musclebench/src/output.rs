//! How every command writes its results: all or nothing, tidy, never over its inputs.
//!
//! A command that writes a folder ([`OutputDir`]: `run`, `human`, `scene`, `moment-arms`)
//! writes into a staging folder inside it (`.musclebench-<command>.partial/`), created before any
//! computation (so an output folder that cannot be written is found at once). When the command
//! has succeeded, [`OutputDir::commit`] gives every file mode 0644 and renames it into place,
//! `summary.json` last but one, then removes the files that the previous run of the same command
//! listed in its `run_info.json` and this one did not write, and renames the new `run_info.json`
//! into place last: the command line, the version, the git revision the binary was built from
//! (if known), the start and end times (UTC), the files written (relative to the folder), the
//! runs or trials that failed, and `complete: true`. Files that other commands wrote into the
//! same folder are left alone.
//!
//! A command that writes one file ([`OutputFile`]: `simulate`, `scene --record`) writes it to a
//! temporary name beside it (`.<name>.musclebench-partial`), renamed when complete.
//!
//! A command that fails or is interrupted by SIGINT, SIGTERM or SIGHUP ([`handle_signals`])
//! removes its staging folder or temporary file and the folders it created, so the previous
//! complete results stay as they were. A SIGKILL cannot be handled: its staging folder is left,
//! and removed by the next run of the same command into the same folder. A folder or file that
//! would overwrite one of the command's inputs, or an output folder inside an input folder, is
//! refused before any work.

use std::collections::BTreeSet;
use std::fs::File;
use std::path::{Component, Path, PathBuf};
use std::sync::Mutex;
use std::time::SystemTime;

use serde_json::{Value, json};

/// The record of the last complete run of a command in its output folder.
pub const RUN_INFO: &str = "run_info.json";
/// The file written last but one.
pub const SUMMARY: &str = "summary.json";

/// Why an output could not be prepared or put in place.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file or folder could not be created, written, renamed or removed.
    #[error("{}: cannot {action}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What was being done.
        action: &'static str,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The output would overwrite an input.
    #[error("{}: would overwrite the input {}; choose another output", output.display(), input.display())]
    OverwritesInput {
        /// The output file.
        output: PathBuf,
        /// The input it is.
        input: PathBuf,
    },
    /// The output folder is (inside) a folder the command reads.
    #[error("{}: is inside the input folder {}; choose another output folder", output.display(), input.display())]
    InsideInput {
        /// The output folder.
        output: PathBuf,
        /// The input folder.
        input: PathBuf,
    },
    /// The signal handler cannot be installed.
    #[error("cannot install the handler of SIGINT and SIGTERM: {0}")]
    Signals(#[source] std::io::Error),
    /// Another process is writing the same command's output into the same folder.
    #[error("{}: another `musclebench {command}` is writing into this folder", dir.display())]
    Busy {
        /// The output folder.
        dir: PathBuf,
        /// The command.
        command: String,
    },
}

fn io(path: &Path, action: &'static str) -> impl FnOnce(std::io::Error) -> OutputError {
    let path = path.to_path_buf();
    move |source| OutputError::Io {
        path,
        action,
        source,
    }
}

/// What a signal handler or a failed command must remove: a staging folder or a temporary
/// file, then the folders created for it (deepest first, only if empty).
struct Pending {
    temporary: PathBuf,
    created: Vec<PathBuf>,
}

/// Every output in progress in this process.
static PENDING: Mutex<Vec<Pending>> = Mutex::new(Vec::new());

fn pending() -> std::sync::MutexGuard<'static, Vec<Pending>> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

fn clean_up(p: &Pending) {
    // A worker thread may still be creating files in it: a few tries.
    for _ in 0..3 {
        let result = if p.temporary.is_dir() {
            std::fs::remove_dir_all(&p.temporary)
        } else {
            std::fs::remove_file(&p.temporary)
        };
        if result.is_ok() || !p.temporary.exists() {
            break;
        }
    }
    for dir in &p.created {
        let _ = std::fs::remove_dir(dir);
    }
}

fn forget(temporary: &Path) -> Option<Pending> {
    let mut list = pending();
    let index = list.iter().position(|p| p.temporary == temporary)?;
    Some(list.swap_remove(index))
}

/// Removes every output in progress in this process (staging folders, temporary files, the
/// folders created for them), after waiting for a commit in progress to finish, and exits with
/// `code` without unwinding: for a signal, or a panic hook that exits.
pub fn remove_pending_outputs_and_exit(code: i32) -> ! {
    let list = pending();
    for p in list.iter() {
        clean_up(p);
    }
    std::process::exit(code)
}

/// Installs the handler of SIGINT, SIGTERM and SIGHUP: it waits for a commit in progress to
/// finish, removes every output in progress (staging folders, temporary files, the folders
/// created for them), says so on stderr and exits with 128 + the signal's number.
pub fn handle_signals() -> Result<(), OutputError> {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
            .map_err(OutputError::Signals)?;
        std::thread::spawn(move || {
            if let Some(signal) = signals.forever().next() {
                eprintln!("interrupted: no output written, earlier results left as they were");
                remove_pending_outputs_and_exit(128 + signal);
            }
        });
    }
    Ok(())
}

/// `path` made absolute, its longest existing ancestor resolved (symbolic links, `..`).
fn resolved(path: &Path) -> PathBuf {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut rest = Vec::new();
    let mut base = absolute.as_path();
    loop {
        if let Ok(real) = base.canonicalize() {
            let mut out = real;
            for part in rest.iter().rev() {
                out.push(part);
            }
            return out;
        }
        match (base.parent(), base.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                base = parent;
            }
            _ => return absolute,
        }
    }
}

/// Creates `dir` and its missing ancestors; returns those it created, deepest first.
fn create_dirs(dir: &Path) -> Result<Vec<PathBuf>, OutputError> {
    let mut missing = Vec::new();
    let mut next = Some(dir);
    while let Some(d) = next.filter(|d| !d.as_os_str().is_empty() && !d.exists()) {
        missing.push(d.to_path_buf());
        next = d.parent();
    }
    std::fs::create_dir_all(dir).map_err(io(dir, "create the folder"))?;
    Ok(missing)
}

/// The inputs of a command: files it reads and folders it reads from.
fn check_inputs(output: &Path, inputs: &[PathBuf], folder: bool) -> Result<(), OutputError> {
    let target = resolved(output);
    for input in inputs {
        let input_path = resolved(input);
        if input_path.is_dir() {
            if folder && target.starts_with(&input_path) {
                return Err(OutputError::InsideInput {
                    output: output.to_path_buf(),
                    input: input.clone(),
                });
            }
        } else if target == input_path || same_file(&target, &input_path) {
            return Err(OutputError::OverwritesInput {
                output: output.to_path_buf(),
                input: input.clone(),
            });
        }
    }
    Ok(())
}

#[cfg(unix)]
fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_a: &Path, _b: &Path) -> bool {
    false
}

#[cfg(unix)]
fn make_readable(file: &Path) -> Result<(), OutputError> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(file, std::fs::Permissions::from_mode(0o644))
        .map_err(io(file, "set the mode of"))
}

#[cfg(not(unix))]
fn make_readable(_file: &Path) -> Result<(), OutputError> {
    Ok(())
}

/// One output file, written under a temporary name beside it and renamed when complete.
#[derive(Debug)]
pub struct OutputFile {
    path: PathBuf,
    temporary: PathBuf,
    done: bool,
}

impl OutputFile {
    /// Checks that `path` is none of `inputs`, creates its folder and the temporary file (so a
    /// place that cannot be written is found before any work) and returns it open for writing.
    pub fn prepare(path: &Path, inputs: &[PathBuf]) -> Result<(Self, File), OutputError> {
        check_inputs(path, inputs, false)?;
        let name = path.file_name().ok_or_else(|| OutputError::Io {
            path: path.to_path_buf(),
            action: "write to a path without a file name",
            source: std::io::Error::from(std::io::ErrorKind::InvalidInput),
        })?;
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut list = pending();
        let created = create_dirs(&dir)?;
        let temporary = dir.join(format!(".{}.musclebench-partial", name.to_string_lossy()));
        let file = match File::create(&temporary) {
            Ok(f) => f,
            Err(e) => {
                for d in &created {
                    let _ = std::fs::remove_dir(d);
                }
                return Err(io(&temporary, "create")(e));
            }
        };
        list.push(Pending {
            temporary: temporary.clone(),
            created,
        });
        Ok((
            Self {
                path: path.to_path_buf(),
                temporary,
                done: false,
            },
            file,
        ))
    }

    /// Where to write.
    pub fn temporary(&self) -> &Path {
        &self.temporary
    }

    /// Gives the file mode 0644 and renames it into place.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let _list = pending();
        make_readable(&self.temporary)?;
        std::fs::rename(&self.temporary, &self.path).map_err(io(&self.path, "write"))?;
        self.done = true;
        drop(_list);
        forget(&self.temporary);
        Ok(())
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if let Some(p) = forget(&self.temporary)
            && !self.done
        {
            clean_up(&p);
        }
    }
}

/// An output folder being written: see the [module](self).
#[derive(Debug)]
pub struct OutputDir {
    dir: PathBuf,
    command: String,
    staging: PathBuf,
    inputs: Vec<PathBuf>,
    previous: Vec<PathBuf>,
    started: SystemTime,
    /// Holds the staging folder's lock while the command runs.
    _lock: Option<File>,
    done: bool,
}

impl OutputDir {
    /// Checks `dir` against `inputs` (files the command reads must not be overwritten, folders
    /// it reads must not hold the output), creates it and the staging folder (removing one left
    /// by a killed run of the same `command`), and reads the previous `run_info.json`.
    pub fn prepare(dir: &Path, command: &str, inputs: &[PathBuf]) -> Result<Self, OutputError> {
        let started = SystemTime::now();
        check_inputs(dir, inputs, true)?;
        let previous = previous_files(dir, command);
        // An input file in the folder that the previous run wrote would be replaced or removed.
        for file in &previous {
            check_inputs(&dir.join(file), inputs, false)?;
        }
        for name in [SUMMARY, RUN_INFO] {
            check_inputs(&dir.join(name), inputs, false)?;
        }
        let mut list = pending();
        let created = create_dirs(dir)?;
        let staging = dir.join(format!(".musclebench-{command}.partial"));
        let undo = |error: OutputError| {
            for d in &created {
                let _ = std::fs::remove_dir(d);
            }
            error
        };
        if staging.exists() {
            if let Ok(old) = File::open(&staging)
                && old.try_lock().is_err()
            {
                return Err(undo(OutputError::Busy {
                    dir: dir.to_path_buf(),
                    command: command.to_string(),
                }));
            }
            std::fs::remove_dir_all(&staging)
                .map_err(io(&staging, "remove the folder"))
                .map_err(undo)?;
        }
        std::fs::create_dir(&staging)
            .map_err(io(dir, "create a folder in"))
            .map_err(undo)?;
        // Where folders cannot be locked, two runs into one folder are not detected.
        let lock = File::open(&staging).ok().filter(|f| f.try_lock().is_ok());
        list.push(Pending {
            temporary: staging.clone(),
            created,
        });
        Ok(Self {
            dir: dir.to_path_buf(),
            command: command.to_string(),
            staging,
            inputs: inputs.to_vec(),
            previous,
            started,
            _lock: lock,
            done: false,
        })
    }

    /// The folder the command writes into.
    pub fn staging(&self) -> &Path {
        &self.staging
    }

    /// The final place of a path inside [`staging`](Self::staging).
    pub fn final_path(&self, staged: &Path) -> PathBuf {
        staged
            .strip_prefix(&self.staging)
            .map_or_else(|_| staged.to_path_buf(), |r| self.dir.join(r))
    }

    /// Puts the staged files in place (see the [module](self)), `failed` listed in
    /// `run_info.json`; returns the files now in the folder from this run, `run_info.json` last.
    pub fn commit(mut self, failed: &[String]) -> Result<Vec<PathBuf>, OutputError> {
        let list = pending();
        let mut files = Vec::new();
        staged_files(&self.staging, Path::new(""), &mut files)?;
        files.retain(|f| f != Path::new(RUN_INFO));
        files.sort();
        // Summary last.
        if let Some(i) = files.iter().position(|f| f == Path::new(SUMMARY)) {
            let summary = files.remove(i);
            files.push(summary);
        }
        for file in &files {
            check_inputs(&self.dir.join(file), &self.inputs, false)?;
            make_readable(&self.staging.join(file))?;
        }
        let info = json!({
            "command": self.command,
            "command_line": std::env::args_os()
                .map(|a| a.to_string_lossy().into_owned())
                .collect::<Vec<_>>(),
            "version": env!("CARGO_PKG_VERSION"),
            "git_revision": option_env!("MUSCLEBENCH_GIT_REVISION"),
            "started_utc": utc(self.started),
            "finished_utc": utc(SystemTime::now()),
            "complete": true,
            "failed": failed,
            "files": files.iter().map(|f| slash_path(f)).collect::<Vec<_>>(),
        });
        let info_file = self.staging.join(RUN_INFO);
        std::fs::write(
            &info_file,
            serde_json::to_string_pretty(&info).unwrap_or_default() + "\n",
        )
        .map_err(io(&info_file, "write"))?;
        make_readable(&info_file)?;
        for file in &files {
            let to = self.dir.join(file);
            if let Some(parent) = to.parent() {
                std::fs::create_dir_all(parent).map_err(io(parent, "create the folder"))?;
            }
            std::fs::rename(self.staging.join(file), &to).map_err(io(&to, "write"))?;
        }
        let written: BTreeSet<&PathBuf> = files.iter().collect();
        for stale in self.previous.iter().filter(|f| !written.contains(f)) {
            let path = self.dir.join(stale);
            if path.is_file() {
                std::fs::remove_file(&path).map_err(io(&path, "remove the stale file"))?;
                // Its folders, up to the output folder, if now empty.
                let mut parent = path.parent();
                while let Some(p) = parent.filter(|p| *p != self.dir && p.starts_with(&self.dir)) {
                    if std::fs::remove_dir(p).is_err() {
                        break;
                    }
                    parent = p.parent();
                }
            }
        }
        let to = self.dir.join(RUN_INFO);
        std::fs::rename(&info_file, &to).map_err(io(&to, "write"))?;
        self.done = true;
        let _ = std::fs::remove_dir_all(&self.staging);
        drop(list);
        forget(&self.staging);
        let mut out: Vec<PathBuf> = files.iter().map(|f| self.dir.join(f)).collect();
        out.push(to);
        Ok(out)
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if let Some(p) = forget(&self.staging)
            && !self.done
        {
            clean_up(&p);
        }
    }
}

/// The files below `dir` (relative to the staging root, `prefix` the part so far).
fn staged_files(dir: &Path, prefix: &Path, out: &mut Vec<PathBuf>) -> Result<(), OutputError> {
    let here = dir.join(prefix);
    for entry in std::fs::read_dir(&here).map_err(io(&here, "read the folder"))? {
        let entry = entry.map_err(io(&here, "read the folder"))?;
        let relative = prefix.join(entry.file_name());
        if entry.path().is_dir() {
            staged_files(dir, &relative, out)?;
        } else {
            out.push(relative);
        }
    }
    Ok(())
}

/// `path` with `/` between its parts, as `run_info.json` lists it.
fn slash_path(path: &Path) -> String {
    path.components()
        .map(|c| c.as_os_str().to_string_lossy())
        .collect::<Vec<_>>()
        .join("/")
}

/// The files of `dir/run_info.json` if it is `command`'s; only plain relative paths.
fn previous_files(dir: &Path, command: &str) -> Vec<PathBuf> {
    let Ok(text) = std::fs::read_to_string(dir.join(RUN_INFO)) else {
        return Vec::new();
    };
    let Ok(info) = serde_json::from_str::<Value>(&text) else {
        return Vec::new();
    };
    if info["command"].as_str() != Some(command) {
        return Vec::new();
    }
    info["files"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(Value::as_str)
        .map(PathBuf::from)
        .filter(|p| {
            p.components().next().is_some()
                && p.components().all(|c| matches!(c, Component::Normal(_)))
        })
        .collect()
}

/// `time` as `YYYY-MM-DDThh:mm:ssZ`.
pub fn utc(time: SystemTime) -> String {
    let seconds = time
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let days = (seconds / 86_400) as i64;
    let of_day = seconds % 86_400;
    let (year, month, day) = civil_from_days(days);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        of_day / 3600,
        of_day / 60 % 60,
        of_day % 60
    )
}

/// The proleptic Gregorian date `days` after 1970-01-01 (H. Hinnant's algorithm: eras of
/// 400 years of 146 097 days, years starting on 1 March).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let day_of_era = z.rem_euclid(146_097);
    let year_of_era =
        (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let mp = (5 * day_of_year + 2) / 153;
    let day = (day_of_year - (153 * mp + 2) / 5 + 1) as u32;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    (year, month, day)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn utc_dates_of_known_instants() {
        let at = |s: u64| utc(SystemTime::UNIX_EPOCH + Duration::from_secs(s));
        assert_eq!(at(0), "1970-01-01T00:00:00Z");
        // 2000-02-29 (a leap day of a century leap year) 12:34:56: 11 016 days after the epoch.
        assert_eq!(
            at(11_016 * 86_400 + 12 * 3600 + 34 * 60 + 56),
            "2000-02-29T12:34:56Z"
        );
        // 2100-03-01: 2100 is no leap year; 47 541 days after the epoch.
        assert_eq!(at(47_541 * 86_400), "2100-03-01T00:00:00Z");
        // The last second of 1999.
        assert_eq!(at(946_684_799), "1999-12-31T23:59:59Z");
    }
}
