//! Which files in an output directory are fractrack's own: a manifest per directory, so a
//! command replaces or removes only what an earlier fractrack command wrote there.
//!
//! A command that writes into a directory the user names (`--out DIR`) calls [`guard`] once
//! for it. From then on, in that directory and every directory below it:
//!
//! - a file written through [`crate::writer`] is recorded, once it is in place, in the
//!   directory's manifest [`MANIFEST_FILE`] (a text file, one `file NAME` line per file);
//! - an existing file that is *not* in the manifest is never replaced: the write fails with an
//!   error naming the file ("… exists and fractrack did not write it"), unless the command was
//!   given `--force` ([`guard`]'s `force`);
//! - [`remove_if_ours`] removes a file only if the manifest lists it;
//! - each temporary is recorded (`tmp NAME PID`) before it is created and forgotten once it is
//!   renamed or removed. A process killed outright (SIGKILL, a power cut) leaves its
//!   temporaries behind; the next command into the directory removes those whose recording
//!   process no longer runs — files it can prove are fractrack's own, never anything else;
//! - the destination is recorded with its temporary, *before* the rename that puts it in
//!   place (the intent), so that no instant exists at which a file fractrack put in place is
//!   not listed: a process stopped between the rename and the next store of the manifest
//!   leaves a file that the next command may replace. A write that is abandoned (an error,
//!   Ctrl-C before the rename) takes back the record of a destination it had added, and the
//!   next command takes back the record of a killed process's destination that never came
//!   to exist.
//!
//! Outside a guarded directory (the library used on its own, tests) nothing is recorded or
//! refused. The manifest itself is replaced atomically (temporary + rename).

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::write_error::WriteError;

/// The manifest's file name in each directory fractrack writes into.
pub const MANIFEST_FILE: &str = ".fractrack-manifest";

const HEADER: &str =
    "# fractrack manifest: the files fractrack wrote in this directory (do not edit)";

/// The guarded roots and the manifests read so far (one lock: manifest updates are rare and
/// small next to the files they describe).
static STATE: Mutex<State> = Mutex::new(State {
    roots: Vec::new(),
    dirs: None,
});

struct State {
    /// guarded directories and whether each was given `--force`
    roots: Vec<(PathBuf, bool)>,
    /// manifests by directory, read on first use
    dirs: Option<HashMap<PathBuf, Manifest>>,
}

/// One directory's manifest: the files fractrack wrote, the temporaries being written.
#[derive(Debug, Default, Clone, PartialEq, Eq)]
struct Manifest {
    files: BTreeSet<String>,
    /// temporary name → the process that records it
    pending: BTreeMap<String, u32>,
}

impl Manifest {
    fn parse(text: &str) -> Manifest {
        let mut m = Manifest::default();
        for line in text.lines() {
            if let Some(name) = line.strip_prefix("file ") {
                if one_component(name) {
                    m.files.insert(name.to_owned());
                }
            } else if let Some(rest) = line.strip_prefix("tmp ")
                && let Some((name, pid)) = rest.rsplit_once(' ')
                && let Ok(pid) = pid.parse()
                && destination_of(name).is_some()
                && one_component(name)
            {
                m.pending.insert(name.to_owned(), pid);
            }
            // comments, lines this version does not know, and names that are not one plain
            // file name of this directory (`../x`, `/etc/x`: a planted manifest): a manifest
            // only ever grants ownership of the directory's own files, so such a line grants
            // none, and no temporary is removed but a `.NAME.RANDOM.tmp` of the directory
        }
        m
    }

    fn text(&self) -> String {
        let mut s = String::from(HEADER);
        s.push('\n');
        for f in &self.files {
            s.push_str("file ");
            s.push_str(f);
            s.push('\n');
        }
        for (t, pid) in &self.pending {
            s.push_str(&format!("tmp {t} {pid}\n"));
        }
        s
    }
}

/// A name the manifest may list: one plain component of its own directory (not empty, not
/// `.` or `..`, no separator, no NUL).
fn one_component(name: &str) -> bool {
    !name.is_empty() && name != "." && name != ".." && !name.contains(['/', '\\', '\0'])
}

/// A file name fits on a manifest line: no line break (a name with one is never recorded,
/// so it is never treated as fractrack's).
fn recordable(name: &str) -> bool {
    !name.contains(['\n', '\r'])
}

fn absolute(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

fn split(path: &Path) -> Option<(PathBuf, String)> {
    let path = absolute(path);
    let name = path.file_name()?.to_str()?.to_owned();
    let dir = path.parent()?.to_path_buf();
    Some((dir, name))
}

impl State {
    /// The guard covering `dir` (the innermost guarded root above or at it), if any.
    fn guard_of(&self, dir: &Path) -> Option<bool> {
        self.roots
            .iter()
            .filter(|(root, _)| dir.starts_with(root))
            .max_by_key(|(root, _)| root.components().count())
            .map(|&(_, force)| force)
    }

    fn manifest(&mut self, dir: &Path) -> &mut Manifest {
        let dirs = self.dirs.get_or_insert_with(HashMap::new);
        dirs.entry(dir.to_path_buf()).or_insert_with(|| {
            let mut m = std::fs::read_to_string(dir.join(MANIFEST_FILE))
                .map(|t| Manifest::parse(&t))
                .unwrap_or_default();
            let before = m.clone();
            remove_orphans(dir, &mut m);
            remove_orphan_stores(dir);
            if m != before {
                let _ = store(dir, &m);
            }
            m
        })
    }
}

/// Whether process `pid` may still be running. Where that cannot be known (no `/proc`), every
/// process counts as running, so nothing is removed.
fn may_be_running(pid: u32) -> bool {
    if pid == std::process::id() {
        // an earlier process of the same number: this one records its temporaries in LIVE
        return false;
    }
    let proc = Path::new("/proc");
    !proc.is_dir() || proc.join(pid.to_string()).exists()
}

/// Removes the temporaries of processes that have ended (see the module docs).
fn remove_orphans(dir: &Path, m: &mut Manifest) {
    let live = crate::temporaries::live_temporaries();
    let mut unclaimed = Vec::new();
    m.pending.retain(|name, pid| {
        if may_be_running(*pid) || live.contains(&dir.join(name.as_str())) {
            return true;
        }
        let path = dir.join(name.as_str());
        if let Some(dest) = destination_of(name) {
            // the killed process's intent: a destination it never put in place is not ours
            if std::fs::symlink_metadata(dir.join(dest)).is_err() {
                unclaimed.push(dest.to_owned());
            }
        }
        match std::fs::symlink_metadata(&path) {
            Ok(meta) if meta.is_file() => std::fs::remove_file(&path).is_err(),
            // gone already, or not a plain file (never ours to remove)
            _ => false,
        }
    });
    for dest in unclaimed {
        m.files.remove(&dest);
    }
}

/// The destination a temporary of [`crate::writer`] was written for: `.NAME.RANDOM.tmp` →
/// `NAME`.
fn destination_of(temporary: &str) -> Option<&str> {
    let inner = temporary.strip_prefix('.')?.strip_suffix(".tmp")?;
    let (dest, _random) = inner.rsplit_once('.')?;
    (!dest.is_empty()).then_some(dest)
}

/// How the temporaries of a manifest's store begin: `.fractrack-manifest.PID.RANDOM.tmp`.
const STORE_PREFIX: &str = ".fractrack-manifest.";

/// Removes the temporaries of manifest stores that a process that no longer runs left in
/// `dir` (killed between creating one and renaming it): the process id in the name says
/// whose it was.
fn remove_orphan_stores(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let live = crate::temporaries::live_temporaries();
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(pid) = name
            .to_str()
            .and_then(|n| n.strip_prefix(STORE_PREFIX))
            .and_then(|n| n.strip_suffix(".tmp"))
            .and_then(|n| n.split_once('.'))
            .and_then(|(pid, _)| pid.parse::<u32>().ok())
        else {
            continue;
        };
        let path = e.path();
        let plain = std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_file());
        if plain && !may_be_running(pid) && !live.contains(&path) {
            let _ = std::fs::remove_file(&path);
        }
    }
}

/// Writes `m` as `dir`'s manifest, atomically.
/// Its temporary is one of this process's temporaries while it exists, so that a signal
/// handler removes it too.
fn store(dir: &Path, m: &Manifest) -> io::Result<()> {
    let mut tmp = tempfile::Builder::new()
        .prefix(&format!("{STORE_PREFIX}{}.", std::process::id()))
        .suffix(".tmp")
        .tempfile_in(dir)?;
    let tmp_path = tmp.path().to_path_buf();
    crate::temporaries::register(&tmp_path);
    let stored = tmp
        .write_all(m.text().as_bytes())
        .and_then(|()| tmp.persist(dir.join(MANIFEST_FILE)).map_err(|e| e.error));
    crate::temporaries::unregister(&tmp_path);
    stored.map(drop)
}

fn lock() -> std::sync::MutexGuard<'static, State> {
    STATE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Guards `root` (which must exist) for the rest of the process: see the module docs. `force`
/// lets writes replace files fractrack did not write there.
pub fn guard(root: &Path, force: bool) {
    let root = absolute(root);
    let mut state = lock();
    state.roots.retain(|(r, _)| *r != root);
    state.roots.push((root.clone(), force));
    // the root's orphans go now, not only when something is written into it
    let _ = state.manifest(&root);
}

/// The error for a file that fractrack may not replace.
fn not_ours() -> io::Error {
    io::Error::new(
        io::ErrorKind::AlreadyExists,
        "it exists and fractrack did not write it (remove it, choose another directory, or pass --force)",
    )
}

/// Refuses, naming it, a destination that exists and is not fractrack's (in a guarded
/// directory without `--force`); every write calls it before its temporary is created, and a
/// command can call it for all its destinations before any work.
pub fn ensure_replaceable(dest: &Path) -> Result<(), WriteError> {
    check_replace(dest).map_err(|source| WriteError::new(dest, source))
}

pub(crate) fn check_replace(dest: &Path) -> io::Result<()> {
    let Some((dir, name)) = split(dest) else {
        return Ok(());
    };
    let mut state = lock();
    let Some(force) = state.guard_of(&dir) else {
        return Ok(());
    };
    if force || std::fs::symlink_metadata(dest).is_err() {
        return Ok(());
    }
    if recordable(&name) && state.manifest(&dir).files.contains(&name) {
        return Ok(());
    }
    Err(not_ours())
}

/// Records a temporary about to be used (before anything is written into it) and the
/// destination it will be renamed to, in one store (the intent: module docs); returns
/// whether the destination was not listed before (an abandoned write then takes its record
/// back, [`forget_temporary`]).
pub(crate) fn note_temporary(tmp: &Path, dest: &Path) -> bool {
    let dest_name = split(dest)
        .filter(|(d, name)| split(tmp).is_some_and(|(t, _)| t == *d) && recordable(name))
        .map(|(_, name)| name);
    let mut claimed = false;
    update(tmp, |m, name| {
        m.pending.insert(name, std::process::id());
        if let Some(dest) = dest_name {
            claimed = m.files.insert(dest);
        }
    });
    claimed
}

/// Forgets a temporary (renamed into place, or removed) and, for a write abandoned before
/// its rename, the record of the destination `unclaim` that its [`note_temporary`] added.
pub(crate) fn forget_temporary(tmp: &Path, unclaim: Option<&Path>) {
    let unclaim = unclaim.and_then(split).map(|(_, name)| name);
    update(tmp, |m, name| {
        m.pending.remove(&name);
        if let Some(dest) = unclaim {
            m.files.remove(&dest);
        }
    });
}

/// Records `dest` as fractrack's own (it has just been put in place by renaming `tmp`, a
/// temporary in the same directory; [`note_temporary`] recorded it already, unless the
/// directory's manifest was unwritable then) and forgets `tmp`, in one store of the
/// manifest: each store replaces the manifest file, which on a file system that discards
/// freed blocks (ext4 `discard`) waits for the disk.
pub(crate) fn record_renamed(tmp: &Path, dest: &Path) {
    let tmp_name = split(tmp).filter(|(dir, _)| split(dest).is_some_and(|(d, _)| d == *dir));
    update(dest, |m, name| {
        m.files.insert(name);
        if let Some((_, tmp_name)) = tmp_name {
            m.pending.remove(&tmp_name);
        }
    });
}

/// Applies `change` to the manifest of `path`'s directory if it is guarded, and stores it.
fn update(path: &Path, change: impl FnOnce(&mut Manifest, String)) {
    let Some((dir, name)) = split(path) else {
        return;
    };
    if !recordable(&name) {
        return;
    }
    let mut state = lock();
    if state.guard_of(&dir).is_none() {
        return;
    }
    let m = state.manifest(&dir);
    let before = m.clone();
    change(m, name);
    if *m != before {
        let m = m.clone();
        // a manifest that cannot be written costs the ownership record, never the output
        let _ = store(&dir, &m);
    }
}

/// Removes `path` if it is a file fractrack wrote (listed in its directory's manifest, or
/// anywhere when the directory is not guarded); returns whether it removed it. A file that is
/// not fractrack's is left in place, with an error naming it, unless `--force` was given.
pub fn remove_if_ours(path: &Path) -> Result<bool, WriteError> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.is_file() => {}
        _ => return Ok(false),
    }
    let Some((dir, name)) = split(path) else {
        return Ok(false);
    };
    {
        let mut state = lock();
        if let Some(force) = state.guard_of(&dir) {
            let ours = recordable(&name) && state.manifest(&dir).files.contains(&name);
            if !ours && !force {
                return Err(WriteError::new(path, not_ours()));
            }
        }
    }
    std::fs::remove_file(path).map_err(|source| WriteError::new(path, source))?;
    update(path, |m, name| {
        m.files.remove(&name);
    });
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_manifest_reads_back_what_it_wrote_and_ignores_what_it_does_not_know() {
        let mut m = Manifest::default();
        m.files.insert("timeseries.csv".into());
        m.files.insert("a b.csv".into());
        m.pending.insert(".x.abc.tmp".into(), 42);
        assert_eq!(Manifest::parse(&m.text()), m);
        let odd = Manifest::parse("file\nfile a b\ntmp x notapid\nsomething else\nfile ok\n");
        assert_eq!(odd.files.iter().collect::<Vec<_>>(), ["a b", "ok"]);
        assert!(odd.pending.is_empty());
    }

    #[cfg(unix)]
    #[test]
    fn a_committed_file_is_recorded_and_its_temporary_forgotten_in_one_store() {
        let dir = tempfile::tempdir().unwrap();
        guard(dir.path(), false);
        let manifest = || std::fs::read_to_string(dir.path().join(MANIFEST_FILE)).unwrap();
        let mut f = crate::writer::AtomicFile::create(&dir.path().join("a.csv")).unwrap();
        let tmp = f
            .temp_path()
            .file_name()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let during = manifest();
        assert!(during.contains(&format!("tmp {tmp} ")), "{during}");
        std::io::Write::write_all(&mut f, b"x").unwrap();
        let tmp_path = f.temp_path().to_path_buf();
        f.commit().unwrap();
        let after = manifest();
        assert!(after.contains("file a.csv\n"), "{after}");
        assert!(!after.contains("tmp "), "{after}");
        // the renamed temporary is already forgotten: dropping its registration stores nothing
        let before_forget = std::fs::metadata(dir.path().join(MANIFEST_FILE)).unwrap();
        forget_temporary(&tmp_path, None);
        let after_forget = std::fs::metadata(dir.path().join(MANIFEST_FILE)).unwrap();
        use std::os::unix::fs::MetadataExt;
        assert_eq!(before_forget.ino(), after_forget.ino());
    }

    #[test]
    fn the_destination_is_recorded_before_its_rename_and_taken_back_if_abandoned() {
        let dir = tempfile::tempdir().unwrap();
        guard(dir.path(), false);
        let manifest = || std::fs::read_to_string(dir.path().join(MANIFEST_FILE)).unwrap();
        let f = crate::writer::AtomicFile::create(&dir.path().join("series.csv")).unwrap();
        // a process stopped from here on (after the rename too) leaves a file listed as ours
        assert!(manifest().contains("file series.csv\n"), "{}", manifest());
        drop(f);
        assert!(!manifest().contains("series.csv"), "{}", manifest());
        // a destination that was ours before stays ours when a new write of it is abandoned
        crate::writer::write_file(&dir.path().join("kept.csv"), b"1").unwrap();
        drop(crate::writer::AtomicFile::create(&dir.path().join("kept.csv")).unwrap());
        assert!(manifest().contains("file kept.csv\n"), "{}", manifest());
    }

    #[test]
    fn a_killed_writers_intent_is_kept_only_for_a_file_that_came_to_exist() {
        // a process that no longer runs recorded two writes: one renamed into place (killed
        // before its next store), one killed before the rename
        let dir = tempfile::tempdir().unwrap();
        let dead = u32::MAX - 1;
        std::fs::write(dir.path().join("renamed.csv"), b"x").unwrap();
        std::fs::write(dir.path().join(".never.csv.abc123.tmp"), b"half").unwrap();
        let text = format!(
            "{HEADER}\nfile renamed.csv\nfile never.csv\ntmp .renamed.csv.xyz789.tmp {dead}\n\
             tmp .never.csv.abc123.tmp {dead}\n"
        );
        std::fs::write(dir.path().join(MANIFEST_FILE), text).unwrap();
        // and a store of the manifest it was killed in
        let store_litter = format!("{STORE_PREFIX}{dead}.Ab12Cd.tmp");
        std::fs::write(dir.path().join(&store_litter), b"half a manifest").unwrap();
        std::fs::write(dir.path().join(".fractrack-manifest.x.tmp"), b"?").unwrap();
        guard(dir.path(), false);
        let after = std::fs::read_to_string(dir.path().join(MANIFEST_FILE)).unwrap();
        assert_eq!(after, format!("{HEADER}\nfile renamed.csv\n"));
        assert!(!dir.path().join(&store_litter).exists());
        assert!(
            dir.path().join(".fractrack-manifest.x.tmp").exists(),
            "not provably ours"
        );
        assert!(!dir.path().join(".never.csv.abc123.tmp").exists());
        // and the renamed file may be replaced, as an uninterrupted command's would be
        crate::writer::write_file(&dir.path().join("renamed.csv"), b"y").unwrap();
        assert_eq!(destination_of(".a.b.csv.Xy12Z9.tmp"), Some("a.b.csv"));
        assert_eq!(destination_of(".fractrack-manifest.tmp"), None);
    }

    #[cfg(unix)]
    #[test]
    fn a_file_written_in_place_is_never_reached_through_a_link_nor_if_not_ours() {
        use crate::writer::{Reopen, reopen};
        let dir = tempfile::tempdir().unwrap();
        guard(dir.path(), false);
        let outside = tempfile::tempdir().unwrap();
        let victim = outside.path().join("runs.csv");
        std::fs::write(&victim, b"another study's rows\n").unwrap();
        let link = dir.path().join("runs.csv");
        std::os::unix::fs::symlink(&victim, &link).unwrap();
        for how in [Reopen::Append, Reopen::ReadWrite] {
            let err = reopen(&link, how).unwrap_err().to_string();
            assert!(err.contains("runs.csv"), "{err}");
        }
        assert_eq!(std::fs::read(&victim).unwrap(), b"another study's rows\n");
        // a plain file that fractrack did not write is not appended to either
        std::fs::remove_file(&link).unwrap();
        std::fs::write(&link, b"mine\n").unwrap();
        let err = reopen(&link, Reopen::Append).unwrap_err().to_string();
        assert!(err.contains("did not write it"), "{err}");
        // one of fractrack's is
        std::fs::remove_file(&link).unwrap();
        crate::writer::write_file(&link, b"ours\n").unwrap();
        let mut f = reopen(&link, Reopen::Append).unwrap();
        std::io::Write::write_all(&mut f, b"more\n").unwrap();
        assert_eq!(std::fs::read(&link).unwrap(), b"ours\nmore\n");
        // and a link is refused outside a guarded directory too
        let free = tempfile::tempdir().unwrap();
        let link = free.path().join("runs.csv");
        std::os::unix::fs::symlink(&victim, &link).unwrap();
        let err = reopen(&link, Reopen::Append).unwrap_err().to_string();
        assert!(err.contains("symbolic link"), "{err}");
    }

    #[test]
    fn a_planted_manifest_reaches_no_file_outside_its_directory() {
        let outside = tempfile::tempdir().unwrap();
        let victim = outside.path().join("victim");
        std::fs::write(&victim, b"keep").unwrap();
        let dir = tempfile::tempdir().unwrap();
        let sub = dir.path().join("d");
        std::fs::create_dir(&sub).unwrap();
        std::fs::write(dir.path().join("sibling"), b"keep").unwrap();
        let dead = u32::MAX - 2;
        let text = format!(
            "tmp {} {dead}\ntmp ../sibling {dead}\ntmp ../.sibling.abc123.tmp {dead}\n\
             tmp victim {dead}\nfile ../sibling\nfile {}\n",
            victim.display(),
            victim.display()
        );
        std::fs::write(sub.join(MANIFEST_FILE), &text).unwrap();
        std::fs::write(sub.join("victim"), b"not a temporary").unwrap();
        guard(&sub, false);
        assert_eq!(std::fs::read(&victim).unwrap(), b"keep");
        assert_eq!(std::fs::read(dir.path().join("sibling")).unwrap(), b"keep");
        assert_eq!(
            std::fs::read(sub.join("victim")).unwrap(),
            b"not a temporary"
        );
        // and the names it listed grant nothing
        let parsed = Manifest::parse(&text);
        assert!(
            parsed.files.is_empty() && parsed.pending.is_empty(),
            "{parsed:?}"
        );
        assert!(crate::writer::write_file(&sub.join("victim"), b"x").is_err());
    }
}
