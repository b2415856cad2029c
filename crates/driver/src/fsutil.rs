//! Writes that cannot half-happen: a temporary file in the target's
//! directory, synced, then renamed over the target, so a crash leaves either
//! the old file or the new one, never a mix. And the one check every command
//! that writes makes first: the output is none of its inputs.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// An output that names one of the inputs (the same path, a symlink to it
/// or a hard link of it).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputIsInput {
    /// The output as given.
    pub output: PathBuf,
    /// The input it is, as given.
    pub input: PathBuf,
}

impl std::fmt::Display for OutputIsInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "refusing to write {}: it is the input {}, which would be lost; write to another file",
            self.output.display(),
            self.input.display()
        )
    }
}

/// Refuses `output` when it is one of `inputs`. Paths are compared after
/// resolving symlinks and `..`, and existing files also by device and
/// inode, so a hard link of an input counts as the input.
pub fn check_output_not_input(output: &Path, inputs: &[&Path]) -> Result<(), OutputIsInput> {
    let output_identity = identity(output);
    let output_path = resolved(output);
    for input in inputs {
        let same_inode = output_identity.is_some() && output_identity == identity(input);
        if same_inode || output_path == resolved(input) {
            return Err(OutputIsInput {
                output: output.to_owned(),
                input: input.to_path_buf(),
            });
        }
    }
    Ok(())
}

/// Device and inode of what `path` names (through symlinks), if it exists.
#[cfg(unix)]
fn identity(path: &Path) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    fs::metadata(path).ok().map(|it| (it.dev(), it.ino()))
}

#[cfg(not(unix))]
fn identity(_path: &Path) -> Option<(u64, u64)> {
    None
}

/// The absolute path with symlinks resolved; for a file that does not exist
/// yet, its resolved directory joined with its name.
fn resolved(path: &Path) -> PathBuf {
    if let Ok(it) = path.canonicalize() {
        return it;
    }
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_owned());
    match (absolute.parent(), absolute.file_name()) {
        (Some(parent), Some(name)) => parent
            .canonicalize()
            .unwrap_or_else(|_| parent.to_owned())
            .join(name),
        _ => absolute,
    }
}

/// Replaces (or creates) `path` with `contents` atomically, keeping the
/// permissions of an existing file. A symlink is written through: its
/// target gets the new contents and the link stays.
pub fn write_atomic(path: &Path, contents: &[u8]) -> io::Result<()> {
    let staged = stage(&[(path, contents)])?;
    staged.rename_all()
}

/// Files written in full beside their targets and synced, not yet in
/// place. Dropped without [`Staged::rename_all`], the temporaries are
/// removed.
#[derive(Debug)]
pub struct Staged {
    /// (temporary, target), in the order the renames happen.
    files: Vec<(PathBuf, PathBuf)>,
    renaming: bool,
}

/// Writes each `(path, contents)` to a temporary file in the directory of
/// the file `path` finally names (through symlinks), so the rename that
/// puts it in place stays on one file system.
pub fn stage(files: &[(&Path, &[u8])]) -> io::Result<Staged> {
    let mut staged = Staged {
        files: Vec::new(),
        renaming: false,
    };
    for (path, contents) in files {
        // Absolute, so a caller that records the rename to finish it later
        // can do so from another directory.
        let target = std::path::absolute(link_target(path)?)?;
        if target.is_dir() {
            return Err(io::Error::new(
                io::ErrorKind::IsADirectory,
                format!("{} is a directory", target.display()),
            ));
        }
        let tmp_path = temporary_for(&target)?;
        // Registered before it exists, so a failure below removes it.
        staged.files.push((tmp_path.clone(), target.clone()));
        let mut file = fs::File::create(&tmp_path)?;
        file.write_all(contents)?;
        if let Ok(meta) = fs::metadata(&target) {
            file.set_permissions(meta.permissions())?;
        }
        file.sync_all()?;
    }
    Ok(staged)
}

impl Staged {
    /// (temporary, target) of each file.
    pub fn files(&self) -> &[(PathBuf, PathBuf)] {
        &self.files
    }

    /// Renames every temporary over its target. A failure leaves the
    /// temporaries not yet renamed in place, for the caller that recorded
    /// them to finish later.
    pub fn rename_all(mut self) -> io::Result<()> {
        self.renaming = true;
        for (idx, (tmp_path, target)) in self.files.iter().enumerate() {
            if idx == 1 && std::env::var_os(ABORT_BETWEEN_RENAMES).is_some() {
                std::process::abort();
            }
            rename_synced(tmp_path, target)?;
        }
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.renaming {
            for (tmp_path, _) in &self.files {
                let _ = fs::remove_file(tmp_path);
            }
        }
    }
}

/// Set in the environment, the process aborts between the first and the
/// second rename of [`Staged::rename_all`]: how the tests kill a run at the
/// worst moment.
pub const ABORT_BETWEEN_RENAMES: &str = "PDDL_REFINE_TEST_ABORT_BETWEEN_RENAMES";

/// Renames and syncs the directory, which is what makes a rename durable.
pub fn rename_synced(from: &Path, to: &Path) -> io::Result<()> {
    fs::rename(from, to)?;
    if let Ok(dir_handle) = fs::File::open(parent_dir(to)) {
        let _ = dir_handle.sync_all();
    }
    Ok(())
}

/// The file a path finally names: itself, or the end of its symlink chain
/// (which need not exist yet).
fn link_target(path: &Path) -> io::Result<PathBuf> {
    let mut current = path.to_owned();
    // A cycle of links is an error for the open that follows anyway; the
    // limit only stops the walk.
    for _ in 0..40 {
        match fs::symlink_metadata(&current) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let link = fs::read_link(&current)?;
                current = parent_dir(&current).join(link);
            }
            _ => return Ok(current),
        }
    }
    Err(io::Error::new(
        io::ErrorKind::InvalidInput,
        "too many levels of symbolic links",
    ))
}

fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    }
}

fn temporary_for(target: &Path) -> io::Result<PathBuf> {
    let file_name = target
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "path has no file name"))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(file_name);
    tmp_name.push(format!("{TEMPORARY_INFIX}{}", std::process::id()));
    Ok(parent_dir(target).join(tmp_name))
}

const TEMPORARY_INFIX: &str = ".tmp";

/// Removes temporaries of `target` that a killed process left behind
/// (`.<name>.tmp<pid>` of a process that no longer runs). Only where the
/// running processes can be listed (`/proc`); elsewhere nothing is removed.
pub fn remove_stale_temporaries(target: &Path) -> Vec<PathBuf> {
    let proc_dir = Path::new("/proc/self");
    let (Ok(target), true) = (link_target(target), proc_dir.exists()) else {
        return Vec::new();
    };
    let Some(name) = target.file_name().and_then(|it| it.to_str()) else {
        return Vec::new();
    };
    let prefix = format!(".{name}{TEMPORARY_INFIX}");
    let Ok(entries) = fs::read_dir(parent_dir(&target)) else {
        return Vec::new();
    };
    let mut removed = Vec::new();
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let Some(pid) = file_name.to_str().and_then(|it| it.strip_prefix(&prefix)) else {
            continue;
        };
        let is_pid = !pid.is_empty() && pid.bytes().all(|it| it.is_ascii_digit());
        if is_pid && !Path::new("/proc").join(pid).exists() && fs::remove_file(entry.path()).is_ok()
        {
            removed.push(entry.path());
        }
    }
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_existing_file_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("pddl-refine-fsutil-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let target = dir.join("x.pddl");
        fs::write(&target, "old").unwrap();
        write_atomic(&target, b"new").unwrap();
        assert_eq!(fs::read_to_string(&target).unwrap(), "new");
        let leftovers: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|it| it.unwrap().file_name())
            .filter(|name| name != "x.pddl")
            .collect();
        assert!(leftovers.is_empty(), "{leftovers:?}");
        fs::remove_dir_all(&dir).unwrap();
    }
}
