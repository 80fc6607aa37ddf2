//! Reading written files back with readers of their own: CSV with the csv crate, VTK with the
//! real VTK library through Python (python3-vtk9). Post's unit tests and, by path, the
//! end-to-end harness (tests/e2e/harness.rs) share these.

use std::path::Path;
use std::process::Command;

/// A CSV file read back with the csv crate (`sep` the delimiter): header and rows.
pub fn read_csv(path: &Path, sep: u8) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::ReaderBuilder::new()
        .delimiter(sep)
        .from_path(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

/// Whether the real VTK library is available to Python (python3-vtk9).
pub fn have_python_vtk() -> bool {
    Command::new("/usr/bin/python3")
        .args(["-c", "import vtk"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// Whether the VTK read-back of `path` can run: true with python3-vtk9; without it false (saying
/// so) where OPENFLUME_SKIP_VTK=1, a panic otherwise.
pub fn vtk_or_skip(path: &Path) -> bool {
    if have_python_vtk() {
        return true;
    }
    if std::env::var("OPENFLUME_SKIP_VTK").as_deref() == Ok("1") {
        eprintln!(
            "python3-vtk9 missing; skipping the VTK read-back of {} (OPENFLUME_SKIP_VTK=1)",
            path.display()
        );
        return false;
    }
    panic!("/usr/bin/python3 cannot import vtk: install python3-vtk9 (scripts/test.sh does), or set OPENFLUME_SKIP_VTK=1");
}

/// What every read-back script starts with: `READER` (a VTK reader class) reads `sys.argv[1]`
/// with all its scalars and vectors into `d`, its point data `pd`.
const READ: &str = r#"
import sys, math, vtk
r = vtk.READER()
r.SetFileName(sys.argv[1])
r.ReadAllScalarsOn(); r.ReadAllVectorsOn()
r.Update()
d = r.GetOutput()
pd = d.GetPointData()
"#;

/// The Python script that reads its file with the VTK reader class `reader` (as `d` and `pd`)
/// and then runs `body`.
pub fn vtk_script(reader: &str, body: &str) -> String {
    READ.replace("READER", reader) + body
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
