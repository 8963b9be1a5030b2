//! Noticing that files changed on disk, by polling their modification times.
//!
//! Polling (a few `stat` calls a few times a second) needs no platform watcher and sees files
//! replaced by an editor's rename as well as files written in place.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

/// How often the files are looked at.
pub const POLL_INTERVAL: Duration = Duration::from_millis(200);

/// What a file looked like when last polled: `None` when missing.
type Stamp = Option<(SystemTime, u64)>;

fn stamp(path: &Path) -> Stamp {
    let meta = std::fs::metadata(path).ok()?;
    Some((meta.modified().ok()?, meta.len()))
}

/// What is watched: one file, or the shader files (`.wgsl`, `.vert`, `.frag`) of a folder (files
/// added or removed count as changes too).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Target {
    /// A single file.
    File(PathBuf),
    /// The shader files of a folder.
    ShaderDir(PathBuf),
}

impl Target {
    fn stamps(&self) -> Vec<(PathBuf, Stamp)> {
        match self {
            Target::File(p) => vec![(p.clone(), stamp(p))],
            Target::ShaderDir(dir) => {
                let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
                    .map(|entries| {
                        entries
                            .filter_map(|e| e.ok().map(|e| e.path()))
                            .filter(|p| {
                                p.extension()
                                    .is_some_and(|x| x == "wgsl" || x == "vert" || x == "frag")
                            })
                            .collect()
                    })
                    .unwrap_or_default();
                files.sort();
                files
                    .into_iter()
                    .map(|p| {
                        let s = stamp(&p);
                        (p, s)
                    })
                    .collect()
            }
        }
    }
}

/// A watched target and what it looked like at the last poll.
#[derive(Debug)]
pub struct Watch {
    target: Target,
    seen: Vec<(PathBuf, Stamp)>,
    last_poll: Instant,
}

impl Watch {
    /// Starts watching `target` as it is now.
    pub fn new(target: Target) -> Self {
        Watch {
            seen: target.stamps(),
            target,
            last_poll: Instant::now(),
        }
    }

    /// What is watched.
    pub fn target(&self) -> &Target {
        &self.target
    }

    /// Whether the target changed since the last call that said so; looks at most once per
    /// [`POLL_INTERVAL`].
    pub fn changed(&mut self) -> bool {
        if self.last_poll.elapsed() < POLL_INTERVAL {
            return false;
        }
        self.last_poll = Instant::now();
        let now = self.target.stamps();
        if now == self.seen {
            return false;
        }
        self.seen = now;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rewritten_or_added_file_is_a_change() {
        let dir = std::env::temp_dir().join(format!("artrender-watch-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("ramp.wgsl");
        std::fs::write(&file, "a").unwrap();
        let mut one = Watch::new(Target::File(file.clone()));
        let mut all = Watch::new(Target::ShaderDir(dir.clone()));
        std::thread::sleep(POLL_INTERVAL);
        assert!(!one.changed() && !all.changed());
        std::fs::write(&file, "longer").unwrap();
        std::thread::sleep(POLL_INTERVAL);
        assert!(one.changed() && all.changed());
        std::thread::sleep(POLL_INTERVAL);
        assert!(!one.changed(), "a change is told once");
        std::fs::write(dir.join("common.wgsl"), "b").unwrap();
        std::thread::sleep(POLL_INTERVAL);
        assert!(all.changed() && !one.changed());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
