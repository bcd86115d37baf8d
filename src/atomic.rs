//! Atomic file writes: the one way hydra-exp writes a file. The content goes to a
//! temporary file in the target's own directory (`tempfile::NamedTempFile`), is flushed and
//! fsynced, and is renamed over the target (`persist`), so a reader, or a run resumed after
//! a kill or a full disk, finds the old file or the new one, never a part of one.
//!
//! Invariant: a write that fails leaves no temporary file behind (the temporary file is
//! removed when it is dropped unpersisted) and the target as it was.

use std::fs::File;
use std::io::{self, Write};
use std::path::Path;

/// Why an atomic write failed.
#[derive(Debug)]
pub enum Error<E> {
    /// Creating, syncing or renaming the file.
    Io(io::Error),
    /// The caller's writer.
    Write(E),
}

/// Writes `path` atomically with `write`, which fills the (empty) temporary file.
pub fn write_with<E>(
    path: &Path,
    write: impl FnOnce(&mut File) -> Result<(), E>,
) -> Result<(), Error<E>> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(Error::Io)?;
    write(tmp.as_file_mut()).map_err(Error::Write)?;
    tmp.as_file_mut().flush().map_err(Error::Io)?;
    tmp.as_file().sync_all().map_err(Error::Io)?;
    tmp.persist(path).map_err(|e| Error::Io(e.error))?;
    Ok(())
}

/// Writes `bytes` to `path` atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_with(path, |f| f.write_all(bytes)).map_err(|e| match e {
        Error::Io(e) | Error::Write(e) => e,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_keeps_the_old_file_and_leaves_nothing_behind() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let p = dir.path().join("a.txt");
        write_bytes(&p, b"old").expect("written");
        let r = write_with(&p, |f| {
            f.write_all(b"half")?;
            Err::<(), io::Error>(io::Error::other("the writer failed"))
        });
        assert!(matches!(r, Err(Error::Write(_))));
        assert_eq!(std::fs::read(&p).expect("readable"), b"old");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .expect("listable")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names, ["a.txt"]);
        write_bytes(&p, b"new").expect("replaced");
        assert_eq!(std::fs::read(&p).expect("readable"), b"new");
    }
}
