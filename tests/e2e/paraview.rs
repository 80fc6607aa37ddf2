//! ParaView end to end: post's open_run.py under pvbatch, on a tiny dam break with a grid
//! probe, run from a copy of the case in another folder, with no display.
//!
//! Needs ParaView's `pvbatch`/`pvpython` (Debian: `paraview`, `python3-paraview`; `xvfb` and
//! `xauth` for pictures without a display); fails loudly when they are missing unless
//! OPENFLUME_SKIP_PARAVIEW=1.

use crate::cases::dam_break;
use crate::harness::{copy_dir, run_ok, succeeded};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The small dam break (400 fluid particles), 11 frames to 0.2 s.
fn dam() -> String {
    dam_break("dam", 0.005, "", "run: {tmax: 0.2, tout: 0.02}\n")
}

/// A grid probe over the spreading water and a few elevation gauges.
const PROBES: &str = "
case: dam
probes:
  - {name: field, kind: grid, min: [0.01, 0.005], max: [0.4, 0.1], spacing: 0.01, variables: [u, w, p]}
  - {name: gauges, kind: elevation, x_range: [0.05, 0.3], spacing: 0.05}
";

const FRAMES: usize = 11;

/// `prog` on PATH, or `None` (after a note) when missing and OPENFLUME_SKIP_PARAVIEW=1.
fn paraview_prog(prog: &str) -> Option<PathBuf> {
    let found = std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join(prog))
            .find(|p| p.is_file())
    });
    if found.is_none() {
        if std::env::var("OPENFLUME_SKIP_PARAVIEW").as_deref() == Ok("1") {
            eprintln!("{prog} missing; skipping the ParaView test (OPENFLUME_SKIP_PARAVIEW=1)");
            return None;
        }
        panic!(
            "{prog} not found: install ParaView (Debian: apt install paraview python3-paraview \
             xvfb xauth; scripts/test.sh does), or set OPENFLUME_SKIP_PARAVIEW=1"
        );
    }
    found
}

/// Runs `prog args` in `cwd` with no display, killing it (and what it started) after
/// `limit`: a script that waits for input fails here instead of hanging the suite.
fn run_headless(prog: &Path, args: &[&str], cwd: &Path, limit: Duration) -> Output {
    use std::os::unix::process::CommandExt;
    let out_file = cwd.join(".pv_stdout");
    let err_file = cwd.join(".pv_stderr");
    let mut child = Command::new(prog)
        .args(args)
        .current_dir(cwd)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("OPEN_RUN_XVFB")
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_file).unwrap())
        .stderr(std::fs::File::create(&err_file).unwrap())
        .process_group(0)
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", prog.display()));
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if t0.elapsed() > limit {
            // the whole process group: pvbatch, xvfb-run and its Xvfb
            let _ = Command::new("kill")
                .args(["-KILL", &format!("-{}", child.id())])
                .status();
            let _ = child.wait();
            panic!(
                "{} {args:?} still running after {limit:?} (waiting for input?):\n{}\n{}",
                prog.display(),
                std::fs::read_to_string(&out_file).unwrap_or_default(),
                std::fs::read_to_string(&err_file).unwrap_or_default()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    Output {
        status,
        stdout: std::fs::read(&out_file).unwrap_or_default(),
        stderr: std::fs::read(&err_file).unwrap_or_default(),
    }
}

/// An 8-bit RGB picture.
struct Picture {
    width: u32,
    height: u32,
    rgb: Vec<[u8; 3]>,
}

fn read_png(path: &Path) -> Picture {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut dec = png::Decoder::new(file);
    dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = dec
        .read_info()
        .unwrap_or_else(|e| panic!("{} is not a PNG: {e}", path.display()));
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    assert!(
        ch >= 3,
        "{}: expected colour, got {:?}",
        path.display(),
        info.color_type
    );
    let rgb = buf[..info.buffer_size()]
        .chunks_exact(ch)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    Picture {
        width: info.width,
        height: info.height,
        rgb,
    }
}

/// Checks the picture shows the colour-mapped fluid: not one colour, many colours besides the
/// background, and both the blue (low) and the red (high) end of the colour map in the flow
/// region (the left 80 %, left of the colour bar, which shows every colour whatever the data).
fn assert_coloured(p: &Picture, what: &str) {
    let keep = (p.width as usize * 4) / 5;
    let flow: Vec<[u8; 3]> = p
        .rgb
        .chunks_exact(p.width as usize)
        .flat_map(|row| row[..keep].iter().copied())
        .collect();
    let mut count: HashMap<[u8; 3], usize> = HashMap::new();
    for c in &flow {
        *count.entry(*c).or_default() += 1;
    }
    let (bg, n_bg) = count.iter().max_by_key(|(_, n)| **n).unwrap();
    let n = flow.len();
    assert!(count.len() > 1, "{what}: one colour");
    let fg: Vec<&[u8; 3]> = flow.iter().filter(|c| *c != bg).collect();
    assert!(
        fg.len() * 50 > n,
        "{what}: {} of {n} pixels off the background {bg:?} ({n_bg})",
        fg.len()
    );
    assert!(
        count.len() >= 30,
        "{what}: only {} colours: {count:?}",
        count.len()
    );
    // Cool to Warm: blue at the low end, red at the high end; a range stuck at the first
    // frame's (0 to 1e-38 m/s) paints the whole flow red
    let blue = fg.iter().filter(|c| c[2] as i32 > c[0] as i32 + 60).count();
    let red = fg.iter().filter(|c| c[0] as i32 > c[2] as i32 + 60).count();
    assert!(
        blue * 200 > fg.len() && red * 200 > fg.len(),
        "{what}: the colour map is not spread over the flow ({blue} bluish, {red} reddish of {} \
         coloured pixels)",
        fg.len()
    );
}

#[test]
fn open_run_py_saves_pictures_under_pvbatch_from_a_copied_case() {
    let Some(pvbatch) = paraview_prog("pvbatch") else {
        return;
    };
    let Some(pvpython) = paraview_prog("pvpython") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("dam.yaml"), dam()).unwrap();
    run_ok("gencase", &["dam.yaml", "--out", "dam"], d);
    run_ok(
        "solver",
        &["dam", "--device", "cpu", "--threads", "2", "--quiet"],
        d,
    );
    std::fs::write(d.join("probes.yaml"), PROBES).unwrap();
    run_ok("post", &["probes.yaml", "--quiet", "--no-plots"], d);
    let script = d.join("dam/post/open_run.py");
    assert!(script.is_file());
    let text = std::fs::read_to_string(&script).unwrap();
    assert!(
        text.contains("PARTICLES = \"../frames/parts.vtk.series\""),
        "{text}"
    );
    // the grid probe is image data
    let field = std::fs::read(d.join("dam/post/vtk/field_0000.vtk")).unwrap();
    let head = String::from_utf8_lossy(&field[..200.min(field.len())]).into_owned();
    assert!(
        head.contains("DATASET STRUCTURED_POINTS") && head.contains("DIMENSIONS 40 1 10"),
        "{head}"
    );

    // the case moved elsewhere: the copy opens, the original is gone
    let copy = d.join("elsewhere/copied_dam");
    copy_dir(&d.join("dam"), &copy);
    std::fs::rename(d.join("dam"), d.join("moved_away")).unwrap();
    let copied = copy.join("post/open_run.py");
    let copied = copied.to_str().unwrap();
    let limit = Duration::from_secs(120);

    // headless, no picture asked for: loads, says how to save one, exits
    let o = run_headless(&pvpython, &[copied], d, limit);
    let out = succeeded(&o, "pvpython open_run.py");
    assert!(out.contains("no display"), "{out}");
    assert!(out.contains(&format!("{FRAMES} frames")), "{out}");

    // the last frame as a picture, the default size: 1600 wide
    let o = run_headless(&pvbatch, &[copied, "--png", "out.png"], d, limit);
    let out = succeeded(&o, "pvbatch open_run.py --png out.png");
    assert!(out.contains("wrote out.png"), "{out}");
    let pic = read_png(&d.join("out.png"));
    assert_eq!(pic.width, 1600);
    assert!((360..=1200).contains(&pic.height), "height {}", pic.height);
    assert_eq!(pic.rgb.len(), (pic.width * pic.height) as usize);
    assert_coloured(&pic, "out.png");

    // pressure, boundary shown, a given time and size
    let o = run_headless(
        &pvbatch,
        &[
            copied,
            "--png",
            "press.png",
            "--color",
            "Press",
            "--boundary",
            "--time",
            "0.1",
            "--size",
            "800x400",
        ],
        d,
        limit,
    );
    let out = succeeded(&o, "pvbatch open_run.py --png press.png --color Press");
    assert!(
        out.contains("Press [Pa]") && out.contains("t = 0.1"),
        "{out}"
    );
    let pic = read_png(&d.join("press.png"));
    assert_eq!((pic.width, pic.height), (800, 400));
    assert_coloured(&pic, "press.png");

    // one picture per frame
    let o = run_headless(
        &pvbatch,
        &[copied, "--animation", "anim", "--size", "400x200"],
        d,
        limit,
    );
    succeeded(&o, "pvbatch open_run.py --animation anim");
    for i in 0..FRAMES {
        let p = d.join(format!("anim/frame_{i:04}.png"));
        let pic = read_png(&p);
        assert_eq!((pic.width, pic.height), (400, 200), "{}", p.display());
    }
    assert!(!d.join(format!("anim/frame_{FRAMES:04}.png")).exists());

    // an unknown array fails with the arrays it has
    let o = run_headless(&pvbatch, &[copied, "--color", "Nope"], d, limit);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("Nope") && err.contains("Press"), "{err}");
}
