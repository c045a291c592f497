//! [`CrashSafeFile`]: a file written through a shared memory map, so that every byte written is
//! the kernel's at once and survives the process's death at any instruction: a plugin that
//! segfaults, aborts, calls `exit()` or is killed in the middle of its step loses nothing
//! written before, and no write costs a system call (a `write` per control tick costs
//! ~1.3 µs, 10 % of a 10 kHz loop on the beam rig; a copy into the map ~0.1 µs).
//!
//! It lives in the host because it exists for the plugin boundary: a plugin shares the
//! process, and what the process wrote must outlive it.
//!
//! A thread of its own syncs the file to the disk (`fdatasync`, which writes back the map's
//! dirty pages too) every [`SYNC_INTERVAL`], so a power cut loses at most that much and a slow
//! disk never stalls the writer (a sync under heavy I/O can take seconds).
//!
//! The file grows in chunks, each written as zeros through the file (not the map) before it is
//! mapped: a full disk is an `ENOSPC` error of that write, never a `SIGBUS` in the map. Until
//! [`CrashSafeFile::trim`] (and on drop) the file ends in the unwritten zeros of its last
//! chunk; a reader of a crashed run's file cuts after its last whole line.

use memmap2::MmapMut;
use std::fs::{File, OpenOptions};
use std::io;
use std::os::unix::fs::FileExt;
use std::path::Path;
use std::sync::mpsc::{channel, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// How often the background thread syncs the file to the disk.
pub const SYNC_INTERVAL: Duration = Duration::from_millis(250);

/// The first chunk a file grows by, bytes; later ones double, up to [`MAX_CHUNK_BYTES`].
const MIN_CHUNK_BYTES: u64 = 1 << 16;

/// The largest chunk a file grows by, bytes.
const MAX_CHUNK_BYTES: u64 = 64 << 20;

/// Zeros written to grow the file, in blocks of this size.
static ZEROS: [u8; 1 << 16] = [0; 1 << 16];

/// A file written through a shared map (see the module doc).
pub struct CrashSafeFile {
    file: File,
    /// The map of the file's whole length, `None` when the file is trimmed.
    map: Option<MmapMut>,
    /// Bytes written.
    len: u64,
    /// The file's length: written bytes, then zeros.
    capacity: u64,
    /// Dropped to stop the syncing thread.
    _stop_syncing: Option<Sender<()>>,
    /// The first error of a background sync, reported by [`CrashSafeFile::sync`].
    sync_error: Arc<Mutex<Option<String>>>,
}

impl CrashSafeFile {
    /// Creates (or truncates) `path`, readable and writable, empty.
    pub fn create(path: &Path) -> io::Result<Self> {
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(true)
            .open(path)?;
        let sync_error = Arc::new(Mutex::new(None));
        let stop = file
            .try_clone()
            .ok()
            .map(|clone| sync_every_interval(clone, sync_error.clone()));
        Ok(Self {
            file,
            map: None,
            len: 0,
            capacity: 0,
            _stop_syncing: stop,
            sync_error,
        })
    }

    /// Appends `bytes`, growing the file first when they do not fit (an error then leaves the
    /// bytes written before as they were).
    pub fn write_all(&mut self, bytes: &[u8]) -> io::Result<()> {
        let end = self.len + bytes.len() as u64;
        if end > self.capacity || (self.map.is_none() && end > 0) {
            self.grow(end)?;
        }
        let map = self
            .map
            .as_mut()
            .ok_or_else(|| io::Error::other("no map"))?;
        let (start, end) = (to_usize(self.len)?, to_usize(end)?);
        map[start..end].copy_from_slice(bytes);
        self.len += bytes.len() as u64;
        Ok(())
    }

    /// Bytes written.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Whether nothing is written.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The bytes written.
    pub fn written(&self) -> &[u8] {
        let len = usize::try_from(self.len).unwrap_or(0);
        self.map.as_ref().map_or(&[][..], |m| &m[..len])
    }

    /// Syncs what is written to the disk now (`msync`, as `fdatasync` would); an error of an
    /// earlier background sync is returned here.
    pub fn sync(&self) -> io::Result<()> {
        let earlier = self.sync_error.lock().ok().and_then(|mut e| e.take());
        if let Some(e) = earlier {
            return Err(io::Error::other(e));
        }
        match &self.map {
            Some(map) => map.flush(),
            None => self.file.sync_data(),
        }
    }

    /// Cuts what is written back to its first `len` bytes (no more than are written).
    pub fn cut(&mut self, len: u64) -> io::Result<()> {
        self.len = self.len.min(len);
        self.trim()
    }

    /// Ends the file at the bytes written: the zeros after them go (a later write grows it
    /// again).
    pub fn trim(&mut self) -> io::Result<()> {
        self.map = None;
        self.file.set_len(self.len)?;
        self.capacity = self.len;
        Ok(())
    }

    /// Grows the file (zeros through the file) to hold at least `end` bytes and maps it whole.
    /// When the disk fills first, the file keeps the zeros that were written (mapped, so the
    /// bytes that fit are still written) and the error is returned if `end` does not fit.
    fn grow(&mut self, end: u64) -> io::Result<()> {
        let chunk = self.capacity.clamp(MIN_CHUNK_BYTES, MAX_CHUNK_BYTES);
        let target = end.max(self.capacity + chunk);
        self.map = None;
        let mut at = self.capacity;
        let mut failed = None;
        while at < target {
            let n = usize::try_from(target - at)
                .unwrap_or(ZEROS.len())
                .min(ZEROS.len());
            if let Err(e) = self.file.write_all_at(&ZEROS[..n], at) {
                failed = Some(e);
                break;
            }
            at += n as u64;
        }
        if failed.is_some() {
            // A block written in part is given back: the file ends at the last whole block
            // (best effort: the write's error is the one to report).
            let _ = self.file.set_len(at);
        }
        self.capacity = at;
        if self.capacity > 0 {
            // SAFETY: the file is this process's own, created by `create` and open
            // read-write; every byte of the mapped length was written above (or before), so
            // the disk holds it and no access faults. Only this struct changes the file's
            // length, after dropping the map; another process that truncated it would be
            // outside forcelab's contract (the supervising process reads the log only after
            // this one has exited).
            self.map = Some(unsafe { MmapMut::map_mut(&self.file)? });
        }
        match failed {
            Some(e) if end > self.capacity => Err(e),
            _ => Ok(()),
        }
    }
}

impl Drop for CrashSafeFile {
    fn drop(&mut self) {
        // Best effort: a file left with zeros after its last line reads as whole lines.
        let _ = self.trim();
    }
}

/// Starts the thread that syncs `file` every [`SYNC_INTERVAL`] until the returned sender is
/// dropped; the first error goes to `error`.
fn sync_every_interval(file: File, error: Arc<Mutex<Option<String>>>) -> Sender<()> {
    let (stop, stopped) = channel::<()>();
    std::thread::spawn(move || {
        while let Err(RecvTimeoutError::Timeout) = stopped.recv_timeout(SYNC_INTERVAL) {
            if let Err(e) = file.sync_data() {
                if let Ok(mut slot) = error.lock() {
                    slot.get_or_insert_with(|| e.to_string());
                }
            }
        }
    });
    stop
}

/// An offset as an index of the map.
fn to_usize(v: u64) -> io::Result<usize> {
    usize::try_from(v).map_err(|_| io::Error::other("the file is larger than the address space"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(name: &str) -> std::path::PathBuf {
        std::env::temp_dir().join(format!("forcelab-crash-safe-{}-{name}", std::process::id()))
    }

    #[test]
    fn bytes_are_in_the_file_before_it_is_trimmed_and_exactly_after() {
        let p = path("grow");
        let mut f = CrashSafeFile::create(&p).unwrap();
        let line = b"0.001,2.5,-3\n";
        for _ in 0..200_000 {
            f.write_all(line).unwrap();
        }
        let n = 200_000 * line.len() as u64;
        assert_eq!(f.len(), n);
        // Another reader sees every line now, then zeros to the end of the chunk.
        let seen = std::fs::read(&p).unwrap();
        assert!(seen.len() as u64 > n);
        assert_eq!(&seen[..line.len()], line);
        assert_eq!(
            seen[..n as usize].iter().filter(|&&b| b == b'\n').count(),
            200_000
        );
        assert!(seen[n as usize..].iter().all(|&b| b == 0));
        f.sync().unwrap();
        f.trim().unwrap();
        assert_eq!(std::fs::metadata(&p).unwrap().len(), n);
        f.write_all(b"more\n").unwrap();
        drop(f);
        let text = std::fs::read(&p).unwrap();
        assert_eq!(text.len() as u64, n + 5);
        assert!(text.ends_with(b"-3\nmore\n"));
        std::fs::remove_file(&p).unwrap();
    }

    #[test]
    fn a_full_device_is_an_error_not_a_fault() {
        let full = Path::new("/dev/full");
        if !full.exists() {
            return;
        }
        let mut f = CrashSafeFile::create(full).unwrap();
        let e = f.write_all(b"x\n").unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::StorageFull);
        assert!(f.write_all(b"x\n").is_err(), "still no map");
    }

    #[test]
    fn cut_keeps_a_prefix() {
        let p = path("cut");
        let mut f = CrashSafeFile::create(&p).unwrap();
        f.write_all(b"h\n1\n2\n").unwrap();
        f.cut(4).unwrap();
        assert_eq!(f.written(), b"");
        drop(f);
        assert_eq!(std::fs::read(&p).unwrap(), b"h\n1\n");
        std::fs::remove_file(&p).unwrap();
    }
}
