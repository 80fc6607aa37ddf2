//! A user's folder with the names a case directory has, where gencase is told to write a case:
//! gencase's unit tests and, by path, the end-to-end tests (tests/e2e/gencase.rs) check that it
//! survives.

use std::path::Path;

/// The sub-folders a case directory has, each given a file of the user's, [`MINE`].
pub const SUBS: [&str; 4] = ["frames", "gauges", "post", "checkpoints"];

/// The user's file in each of [`SUBS`].
pub const MINE: &str = "mine.txt";

/// Writes the user's folder `d`: [`SUBS`] each holding [`MINE`], and a `run_log.csv` of theirs.
pub fn users_folder(d: &Path) {
    for sub in SUBS {
        std::fs::create_dir_all(d.join(sub)).unwrap();
        std::fs::write(d.join(sub).join(MINE), sub).unwrap();
    }
    std::fs::write(d.join("run_log.csv"), "my log").unwrap();
}

/// Asserts that every file of [`users_folder`] is still in `d`.
#[track_caller]
pub fn assert_users_files_kept(d: &Path) {
    for sub in SUBS {
        assert!(d.join(sub).join(MINE).is_file(), "{sub}/{MINE} removed");
    }
    assert!(d.join("run_log.csv").is_file(), "run_log.csv removed");
}
