//! Finding and running the three programs.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The repository root (the root package's manifest directory).
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Directory holding this build's binaries (target/<profile>), built on first use.
fn bin_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        // The test executable lives in target/<profile>/deps/.
        let exe = std::env::current_exe().expect("test executable path");
        let dir = exe
            .parent()
            .and_then(Path::parent)
            .expect("target/<profile>")
            .to_path_buf();
        let profile = dir
            .file_name()
            .and_then(|s| s.to_str())
            .unwrap_or("debug")
            .to_string();
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let mut cmd = Command::new(cargo);
        cmd.current_dir(repo()).args([
            "build", "--bins", "-p", "gencase", "-p", "solver", "-p", "post",
        ]);
        // `cargo test` builds tests with the `test` profile into target/debug; build the
        // binaries with the same settings so they are optimised.
        match profile.as_str() {
            "release" => {
                cmd.arg("--release");
            }
            _ => {
                cmd.args(["--profile", "test"]);
            }
        }
        let status = cmd.status().expect("running cargo build for the binaries");
        assert!(status.success(), "building the binaries failed");
        dir
    })
}

/// Path of program `name`, failing loudly if it was not built.
pub fn bin(name: &str) -> PathBuf {
    let p = bin_dir().join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    assert!(
        p.is_file(),
        "binary {} not found after building",
        p.display()
    );
    p
}

/// Asserts that `text` (`what`, as the message names it) holds each of `needles`.
#[track_caller]
pub fn assert_contains(what: &str, text: &str, needles: &[&str]) {
    for needle in needles {
        assert!(text.contains(needle), "{what} lacks `{needle}`:\n{text}");
    }
}

/// Copies the folder `from` with everything in it to `to`.
pub fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let dst = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &dst);
        } else {
            std::fs::copy(e.path(), &dst).unwrap();
        }
    }
}

/// Runs program `name` with `args` in `cwd`.
pub fn run(name: &str, args: &[&str], cwd: &Path) -> Output {
    Command::new(bin(name))
        .args(args)
        .current_dir(cwd)
        .env("NO_COLOR", "1")
        .output()
        .unwrap_or_else(|e| panic!("cannot start {name}: {e}"))
}

/// Runs program `name` and asserts success, returning stdout.
pub fn run_ok(name: &str, args: &[&str], cwd: &Path) -> String {
    succeeded(&run(name, args, cwd), &format!("{name} {args:?}"))
}

/// Asserts that `what` (a program run) succeeded, showing its output if not; returns stdout.
pub fn succeeded(out: &Output, what: &str) -> String {
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{what} failed ({:?}):\nstdout:\n{stdout}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// Runs program `name` and asserts success, returning stderr (shown on failure).
pub fn run_ok_stderr(name: &str, args: &[&str], cwd: &Path) -> String {
    let out = run(name, args, cwd);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{err}");
    err
}

#[path = "../../crates/post/src/testutil/read_back.rs"]
mod read_back;
pub use read_back::{python_on, read_csv, vtk_or_skip, vtk_script};

/// Reads a legacy VTK file with the real VTK library; returns (point count, array names).
/// Panics if python3-vtk9 is missing unless OPENFLUME_SKIP_VTK=1.
pub fn vtk_summary(path: &Path) -> Option<(usize, Vec<String>)> {
    if !vtk_or_skip(path) {
        return None;
    }
    let script = vtk_script(
        "vtkPolyDataReader",
        r#"
print(d.GetNumberOfPoints())
print(",".join(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())))
"#,
    );
    let text = python_on(&script, path, "VTK");
    let mut lines = text.lines();
    let n = lines.next().unwrap().trim().parse().unwrap();
    let names = lines
        .next()
        .unwrap_or("")
        .split(',')
        .filter(|s| !s.is_empty())
        .map(String::from)
        .collect();
    Some((n, names))
}

/// Prints `what`: `found` against `want` and the deviation, then asserts that `found` is within
/// the fraction `tol` of `want`, |found / want - 1| < tol (NaN fails).
#[track_caller]
pub fn assert_near(what: &str, found: f64, want: f64, tol: f64) {
    let dev = found / want - 1.0;
    let shown = format!(
        "{what}: {found} vs {want} ({:+.2} %, allowed {} %)",
        100.0 * dev,
        100.0 * tol
    );
    println!("{shown}");
    assert!(dev.abs() < tol, "{shown}");
}
