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

/// The output of the Python `script` run on the file `path` (its `sys.argv[1]`), asserting
/// that `what` (the reader the script uses) could read it.
pub fn python_on(script: &str, path: &Path, what: &str) -> String {
    let out = Command::new("/usr/bin/python3")
        .args(["-c", script, path.to_str().unwrap()])
        .output()
        .expect("running /usr/bin/python3");
    assert!(
        out.status.success(),
        "{what} could not read {}: {}",
        path.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Whether the real VTK library is available to Python (python3-vtk9).
pub fn have_python_vtk() -> bool {
    Command::new("/usr/bin/python3")
        .args(["-c", "import vtk"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// Reads a legacy VTK file with the real VTK library; returns (point count, array names).
/// Panics if python3-vtk9 is missing unless OPENFLUME_SKIP_VTK=1.
pub fn vtk_summary(path: &Path) -> Option<(usize, Vec<String>)> {
    if !have_python_vtk() {
        if std::env::var("OPENFLUME_SKIP_VTK").as_deref() == Ok("1") {
            eprintln!(
                "python3-vtk9 missing; skipping the VTK read-back of {}",
                path.display()
            );
            return None;
        }
        panic!("/usr/bin/python3 cannot import vtk: install python3-vtk9 (the test command does), or set OPENFLUME_SKIP_VTK=1");
    }
    let script = r#"
import sys, vtk
r = vtk.vtkPolyDataReader()
r.SetFileName(sys.argv[1])
r.ReadAllScalarsOn(); r.ReadAllVectorsOn()
r.Update()
d = r.GetOutput()
pd = d.GetPointData()
print(d.GetNumberOfPoints())
print(",".join(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())))
"#;
    let text = python_on(script, path, "VTK");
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
