//! `open_run.py`: a ParaView Python script that opens the run's particle series with the probe
//! sets overlaid.
//!
//! What the script does (ParaView 5.11's `paraview.simple`, Debian bookworm's `paraview` and
//! `python3-paraview`):
//! - opens the particle series and the probe sets by paths relative to its own folder, so a
//!   case directory copied or moved elsewhere still opens (absolute paths only where no
//!   relative path exists);
//! - shows the fluid (a Threshold keeping `Type` 0), the boundary on `--boundary`;
//! - colours by velocity magnitude (`--color Press`, `Rhop`), over a range taken over the fluid
//!   in every frame (not the first frame's), with a colour bar naming the array and its unit;
//! - frames the wetted region (the fluid's bounds over the series) in a 2-D parallel view of
//!   the x-z plane, z up;
//! - without a display (no `DISPLAY`/`WAYLAND_DISPLAY`) or under `pvbatch` it never opens a
//!   window: `--png FILE` saves the last frame (or `--time T`), `--animation DIR` one PNG per
//!   frame; where ParaView renders only through X (Debian) it reruns itself under `xvfb-run`.
//!   With a display and no picture asked for, `pvpython open_run.py` opens the interactive
//!   view; in the GUI's Python shell (Run Script) it loads into the open session.

use crate::PostError;
use std::path::{Component, Path, PathBuf};

/// A probe set's series for the script.
pub struct Overlay {
    /// Name shown in ParaView's pipeline browser.
    pub name: String,
    /// Its `.vtk.series` index.
    pub series: PathBuf,
    /// Whether it has a `Vel` array (the script also looks at the file's arrays itself).
    pub has_vel: bool,
}

/// `p` made absolute (against the current directory) with `.` and `..` resolved lexically.
fn normalized(p: &Path) -> PathBuf {
    let abs = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let mut out = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if !matches!(
                    out.components().next_back(),
                    None | Some(Component::RootDir | Component::Prefix(_))
                ) {
                    out.pop();
                }
            }
            c => out.push(c),
        }
    }
    out
}

/// The path from directory `from` to `to`, `/`-separated, or `None` where they share nothing
/// below the filesystem's root (another drive, or `/home/...` against `/tmp/...`: an absolute
/// path travels better then), or where `to` is `from` itself.
pub fn relative(from: &Path, to: &Path) -> Option<String> {
    let (from, to) = (normalized(from), normalized(to));
    let a: Vec<Component> = from.components().collect();
    let b: Vec<Component> = to.components().collect();
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let shared_dirs = a[..common]
        .iter()
        .filter(|c| matches!(c, Component::Normal(_)))
        .count();
    if shared_dirs == 0 || common == b.len() {
        return None;
    }
    let mut parts: Vec<String> = vec!["..".into(); a.len() - common];
    parts.extend(
        b[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    Some(parts.join("/"))
}

/// A Python string literal (JSON's escapes are Python's).
fn py_lit(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "''".into())
}

/// The literal for `target` as the script in `dir` opens it: relative where possible.
fn py_path(dir: &Path, target: &Path) -> String {
    match relative(dir, target) {
        Some(r) => py_lit(&r),
        None => py_lit(&normalized(target).to_string_lossy()),
    }
}

/// The script's text for a script in the current directory; see [`script_for`].
pub fn script(particles: &Path, overlays: &[Overlay]) -> String {
    script_for(Path::new("open_run.py"), particles, overlays)
}

/// The script's text, to be written at `script_path`, for the particle series `particles`
/// and the `overlays`; paths in it are relative to `script_path`'s folder.
pub fn script_for(script_path: &Path, particles: &Path, overlays: &[Overlay]) -> String {
    let dir = normalized(script_path)
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let mut s = String::from(HEADER);
    s.push_str("# The run's files, relative to this script's folder (keep it inside the case).\n");
    s.push_str(&format!("PARTICLES = {}\n", py_path(&dir, particles)));
    s.push_str("PROBES = [  # (name, series, has Vel)\n");
    for o in overlays {
        s.push_str(&format!(
            "    ({}, {}, {}),\n",
            py_lit(&o.name),
            py_path(&dir, &o.series),
            if o.has_vel { "True" } else { "False" }
        ));
    }
    s.push_str("]\n");
    s.push_str("# where post wrote this script (used only where Python gives no __file__)\n");
    s.push_str(&format!(
        "WRITTEN_IN = {}\n\n",
        py_lit(&dir.to_string_lossy())
    ));
    s.push_str(BODY);
    s
}

/// Writes the script to `path` atomically.
pub fn write(path: &Path, particles: &Path, overlays: &[Overlay]) -> Result<(), PostError> {
    flume_core::fsio::write_string_atomic(path, &script_for(path, particles, overlays)).map_err(
        |source| PostError::Io {
            path: path.to_path_buf(),
            source,
        },
    )
}

/// The script's opening comment: what it is, the Debian packages, how to run it.
const HEADER: &str = r##"# open_run.py, written by `post`: the run's particle frames in ParaView, the fluid coloured
# by velocity over the whole series, the probe sets overlaid. 2-D flume in the x-z plane (VTK
# points are (x, 0, z)); SI units.
#
# Debian/Ubuntu: `pvpython` and `pvbatch` come with the packages `paraview` and
# `python3-paraview` (apt install paraview python3-paraview); pictures without a display also
# need `xvfb` and `xauth` (this ParaView renders through X; the script reruns itself under
# `xvfb-run` when there is no display).
#
#   pvpython open_run.py                     interactive window (needs a display)
#   pvbatch open_run.py --png run.png        the last frame as a picture, then exit
#   pvbatch open_run.py --png t1.png --time 1.0
#   pvbatch open_run.py --animation frames/  one PNG per output time (frames/frame_0000.png...)
#   pvpython open_run.py --help              every option: --color Press|Rhop, --range MIN MAX,
#                                            --boundary, --no-probes, --xrange X0 X1,
#                                            --size WxH, --no-interact
# In the ParaView GUI: View > Python Shell > Run Script loads it into the open session.
# Without a display, and under pvbatch, no window is opened (nothing waits for input).
# The colour range is the coloured array's over the fluid in every frame (at most 200 frames,
# evenly spaced; --range MIN MAX to set it), fixed for the whole animation.
# Paths are relative to this file's folder: copy or move the whole case and it still opens.
"##;

/// The script after its settings: options, pipeline, camera, pictures.
const BODY: &str = r##"import argparse, math, os, shutil, sys

UNITS = {'Vel': 'm/s', 'Press': 'Pa', 'Rhop': 'kg/m^3', 'Type': '-', 'Idp': '-'}
# the probe sets' name for each particle array, to colour them alike
PROBE_ARRAYS = {'Vel': ('Vel',), 'Press': ('p', 'pressure'), 'Rhop': ('rho', 'density')}
RANGE_FRAMES = 200  # frames read for the colour range and the camera (evenly spaced)


def here():
    """The folder this script is in (where it was written, when run without a file name)."""
    try:
        return os.path.dirname(os.path.abspath(__file__))
    except NameError:
        return WRITTEN_IN


def at_here(p):
    return p if os.path.isabs(p) else os.path.normpath(os.path.join(here(), p))


def run_as_program():
    """True under `pvpython/pvbatch open_run.py ...`, false in the GUI's Python shell."""
    argv = getattr(sys, 'argv', None) or ['']
    try:
        me = os.path.basename(os.path.abspath(__file__))
    except NameError:
        return False
    return os.path.basename(argv[0]) == me


def has_display():
    if sys.platform.startswith('linux') or 'bsd' in sys.platform:
        return bool(os.environ.get('DISPLAY') or os.environ.get('WAYLAND_DISPLAY'))
    return True


def renders_through_x():
    """Whether this ParaView needs an X server to render (Debian's build: no offscreen)."""
    try:
        import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (registers the render windows)
        from vtkmodules.vtkRenderingCore import vtkRenderWindow
        return vtkRenderWindow().GetClassName() == 'vtkXOpenGLRenderWindow'
    except Exception:
        return False


def options(argv):
    p = argparse.ArgumentParser(
        prog='open_run.py',
        description='Open the run in ParaView: fluid particles coloured over the whole '
        'series, probe sets overlaid; save pictures with --png or --animation.')
    p.add_argument('--png', metavar='FILE', help='save a picture of the last frame (or --time) and exit')
    p.add_argument('--animation', metavar='DIR|PATTERN',
                   help='save one PNG per output time: DIR/frame_0000.png..., or a pattern such as run_%%04d.png')
    p.add_argument('--time', type=float, metavar='T', help='the output time to show or save [s] (nearest frame)')
    p.add_argument('--color', metavar='ARRAY', help='particle array to colour by: Vel (magnitude, the default), Press, Rhop')
    p.add_argument('--range', nargs=2, type=float, metavar=('MIN', 'MAX'),
                   help='colour range (default: over the fluid in every frame)')
    p.add_argument('--boundary', action='store_true', help='show the boundary particles too (grey)')
    p.add_argument('--no-probes', action='store_true', help='do not overlay the probe sets')
    p.add_argument('--xrange', nargs=2, type=float, metavar=('X0', 'X1'), help='frame only this part of the flume [m]')
    p.add_argument('--size', metavar='WxH', help='picture size in pixels (default: from the wetted region, 1600 wide)')
    p.add_argument('--no-interact', action='store_true', help='load and render, but do not open the interactive window')
    return p.parse_args(argv)


AS_PROGRAM = run_as_program()
OPTS = options((getattr(sys, 'argv', None) or [''])[1:] if AS_PROGRAM else [])
PICTURES = bool(OPTS.png or OPTS.animation)

# Debian's ParaView renders through X: without a display, go round again under xvfb-run.
if PICTURES and not has_display() and renders_through_x():
    xvfb = shutil.which('xvfb-run')
    from paraview import servermanager as _sm
    _batch = _sm.vtkProcessModule.GetProcessType() == _sm.vtkProcessModule.PROCESS_BATCH
    prog = shutil.which('pvbatch' if _batch else 'pvpython')
    if AS_PROGRAM and xvfb and prog and not os.environ.get('OPEN_RUN_XVFB'):
        import subprocess
        os.environ['OPEN_RUN_XVFB'] = '1'
        # -noreset: the server stays up between ParaView's X connections
        cmd = [xvfb, '-a', '-s', '-screen 0 1920x1200x24 -noreset', prog,
               os.path.abspath(__file__)] + sys.argv[1:]
        for attempt in range(3):
            print('open_run.py: no display; rendering under xvfb-run', flush=True)
            rc = subprocess.call(cmd)
            if 0 <= rc < 128:
                break
            # killed by a signal (128 + n from xvfb-run): mostly an X server not up in time
        sys.exit(rc if rc >= 0 else 1)
    sys.exit('open_run.py: no display, and this ParaView renders through X: run '
             '`xvfb-run -a pvbatch open_run.py --png FILE` (Debian: apt install xvfb xauth)')

from paraview.simple import *  # noqa: E402,F403
from paraview import servermanager as sm  # noqa: E402

BATCH = sm.vtkProcessModule.GetProcessType() == sm.vtkProcessModule.PROCESS_BATCH
INTERACT = AS_PROGRAM and not BATCH and has_display() and not PICTURES and not OPTS.no_interact


def fail(msg):
    sys.exit('open_run.py: ' + msg)


def timesteps(src):
    t = src.TimestepValues
    if t is None:
        return []
    try:
        return [float(v) for v in t]
    except TypeError:
        return [float(t)]


def nearest(times, t):
    return min(range(len(times)), key=lambda i: abs(times[i] - t)) if times else 0


def set_prop(proxy, name, value):
    try:
        setattr(proxy, name, value)
        return True
    except Exception:
        return False


parts_path = at_here(PARTICLES)
if not os.path.exists(parts_path):
    fail('cannot find the particle frames at ' + parts_path +
         ' (this script opens them relative to its own folder: keep it inside the case)')
parts = OpenDataFile(parts_path)
if parts is None:
    fail('ParaView cannot open ' + parts_path)
RenameSource('particles', parts)
times = timesteps(parts)
t_first = times[0] if times else 0.0
parts.UpdatePipeline(t_first)
arrays = list(parts.PointData.keys())


def type_range(name, lo, hi):
    '''The particles whose Type is lo to hi, a Threshold on parts named name.'''
    kept = Threshold(Input=parts)
    kept.Scalars = ['POINTS', 'Type']
    kept.LowerThreshold = lo
    kept.UpperThreshold = hi
    set_prop(kept, 'ThresholdMethod', 'Between')
    RenameSource(name, kept)
    return kept


# fluid only (Type 0); the boundary on request
if 'Type' in arrays:
    fluid = type_range('fluid', 0, 0)
else:
    print('open_run.py: the frames have no Type array; showing every particle')
    fluid = parts

color = OPTS.color or next((a for a in ('Vel', 'Press', 'Rhop') if a in arrays), None)
if color is None or color not in arrays:
    fail('no particle array %r to colour by; the frames hold %s' % (color, ', '.join(arrays)))
ncomp = parts.PointData[color].GetNumberOfComponents()
comp = -1 if ncomp > 1 else 0  # -1: magnitude
title = (color + ' magnitude' if comp < 0 else color) + ' [%s]' % UNITS.get(color, '-')

# colour range and wetted region over the series (one pass over the frames)
if len(times) > RANGE_FRAMES:
    scan = [times[round(i * (len(times) - 1) / (RANGE_FRAMES - 1))] for i in range(RANGE_FRAMES)]
else:
    scan = times or [t_first]
lo, hi = math.inf, -math.inf
box = [math.inf, -math.inf] * 3
dp = None
for t in scan:
    fluid.UpdatePipeline(t)
    info = fluid.GetDataInformation()
    npts = info.GetNumberOfPoints()
    if npts == 0:
        continue
    a = fluid.PointData[color]
    if a is not None:
        r = a.GetRange(comp)
        if all(math.isfinite(v) for v in r):
            lo, hi = min(lo, r[0]), max(hi, r[1])
    b = info.GetBounds()
    for k in range(3):
        box[2 * k] = min(box[2 * k], b[2 * k])
        box[2 * k + 1] = max(box[2 * k + 1], b[2 * k + 1])
    if dp is None:
        # particle spacing from the first frame's packing (the fluid starts on a lattice)
        dp = math.sqrt(max(b[1] - b[0], 1e-12) * max(b[5] - b[4], 1e-12) / npts)
if OPTS.range:
    lo, hi = OPTS.range
if not (math.isfinite(lo) and math.isfinite(hi)):
    lo, hi = 0.0, 1.0
if hi <= lo:
    hi = lo + max(abs(lo) * 1e-6, 1e-12)
if not math.isfinite(box[0]):
    parts.UpdatePipeline(t_first)
    box = list(parts.GetDataInformation().GetBounds())
if OPTS.xrange:
    box[0], box[1] = min(OPTS.xrange), max(OPTS.xrange)
print('open_run.py: %d frames, t = %.4g to %.4g s; %s from %.4g to %.4g over the fluid' % (
    len(times), t_first, times[-1] if times else t_first, title, lo, hi))

if AS_PROGRAM and not has_display() and not PICTURES:
    # no window to open, and rendering would need one
    print('open_run.py: no display, so no window; save pictures with --png FILE or --animation DIR')
    sys.exit(0)

# picture size and camera: the x-z plane seen from -y, z up, fitted to the wetted region
w = max(box[1] - box[0], 1e-9)
h = max(box[5] - box[4], 1e-9)
BAR = 0.16  # fraction of the width kept for the colour bar
if OPTS.size:
    try:
        W, H = (int(v) for v in OPTS.size.lower().split('x'))
    except ValueError:
        fail('--size: expected WxH in pixels, e.g. 1600x600, got ' + OPTS.size)
else:
    W = 1600
    H = int(min(max(W * (1.0 - BAR) * 1.25 * h / w, 360), 1200))
view = GetActiveViewOrCreate('RenderView')
if AS_PROGRAM:
    view.ViewSize = [W, H]
else:
    W, H = view.ViewSize
    W, H = max(W, 1), max(H, 1)
vis_w = w / (1.0 - BAR - 0.03)
scale = max(0.6 * h, 0.5 * vis_w * H / W)  # half the visible height
vis_w = 2.0 * scale * W / H
cx = box[0] - 0.03 * vis_w + 0.5 * vis_w if vis_w * (1.0 - BAR) > w else 0.5 * (box[0] + box[1])
cz = 0.5 * (box[4] + box[5])
set_prop(view, 'InteractionMode', '2D')
view.CameraParallelProjection = 1
view.CameraFocalPoint = [cx, 0.0, cz]
view.CameraPosition = [cx, -10.0 * max(w, h), cz]
view.CameraViewUp = [0.0, 0.0, 1.0]
view.CameraParallelScale = scale
set_prop(view, 'OrientationAxesVisibility', 0 if PICTURES else 1)
px_per_m = H / (2.0 * scale)
psize = min(max((dp or 0.0) * px_per_m * 1.1, 1.0), 12.0)

Hide(parts, view)
disp = Show(fluid, view)
disp.SetRepresentationType('Points')
disp.PointSize = psize
ColorBy(disp, ('POINTS', color, 'Magnitude') if comp < 0 else ('POINTS', color))
lut = GetColorTransferFunction(color)
luts = [color]
bar = GetScalarBar(lut, view)
bar.Title = title
bar.ComponentTitle = ''
set_prop(bar, 'WindowLocation', 'Any Location')
set_prop(bar, 'Orientation', 'Vertical')
bar.Position = [1.0 - BAR + 0.03, 0.1]
set_prop(bar, 'ScalarBarLength', 0.8)
disp.SetScalarBarVisibility(view, True)

if OPTS.boundary and 'Type' in arrays:
    bound = type_range('boundary', 1, 255)
    bd = Show(bound, view)
    bd.SetRepresentationType('Points')
    bd.PointSize = psize
    ColorBy(bd, None)
    bd.AmbientColor = [0.55, 0.55, 0.55]
    bd.DiffuseColor = [0.55, 0.55, 0.55]

for name, rel, has_vel in ([] if OPTS.no_probes else PROBES):
    path = at_here(rel)
    if not os.path.exists(path):
        print('open_run.py: missing ' + path + ', skipped')
        continue
    src = OpenDataFile(path)
    RenameSource(name, src)
    src.UpdatePipeline(t_first)
    keys = list(src.PointData.keys())
    cls = src.GetDataInformation().GetDataClassName() or ''
    d = Show(src, view)
    if cls in ('vtkImageData', 'vtkStructuredPoints', 'vtkStructuredGrid'):
        d.SetRepresentationType('Surface')  # a grid probe: the field itself
    else:
        d.SetRepresentationType('Points')
        d.PointSize = 7
        d.RenderPointsAsSpheres = 1
    arr = next((a for a in PROBE_ARRAYS.get(color, ()) if a in keys), None)
    if arr is not None:
        ColorBy(d, ('POINTS', arr, 'Magnitude') if arr == 'Vel' else ('POINTS', arr))
        if arr not in luts:
            luts.append(arr)
    else:
        ColorBy(d, None)
        d.AmbientColor = [1.0, 0.2, 0.1]
        d.DiffuseColor = [1.0, 0.2, 0.1]

# the series' range, fixed (after every ColorBy, which rescales to the data at hand)
for a in luts:
    f = GetColorTransferFunction(a)
    set_prop(f, 'AutomaticRescaleRangeMode', 'Never')
    f.RescaleTransferFunction(lo, hi)
    GetOpacityTransferFunction(a).RescaleTransferFunction(lo, hi)
    set_prop(f, 'NanOpacity', 0.0)  # dry probe cells (NaN) see-through
    if a != color:
        HideScalarBarIfNotNeeded(f, view)

label = Text(Text='')
RenameSource('time', label)
ld = Show(label, view)
set_prop(ld, 'WindowLocation', 'Upper Left Corner')
set_prop(ld, 'FontSize', 14)

scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()


def go_to(t):
    scene.AnimationTime = t
    view.ViewTime = t
    label.Text = 't = %.3f s' % t


def save(path):
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    SaveScreenshot(path, view, ImageResolution=[W, H])


show_at = times[nearest(times, OPTS.time)] if (times and OPTS.time is not None) else (times[-1] if times else 0.0)
go_to(show_at)
if OPTS.png:
    save(OPTS.png)
    print('open_run.py: wrote %s (t = %.4g s, %dx%d)' % (OPTS.png, show_at, W, H))
if OPTS.animation:
    pat = OPTS.animation
    if '%' not in pat:
        pat = pat[:-4] + '_%04d.png' if pat.lower().endswith('.png') else os.path.join(pat, 'frame_%04d.png')
    for i, t in enumerate(times or [show_at]):
        go_to(t)
        save(pat % i)
    print('open_run.py: wrote %d pictures %s' % (len(times or [show_at]), pat))
if PICTURES:
    pass
elif INTERACT:
    Render(view)
    Interact(view)
else:
    Render(view)
"##;

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(dir: &Path) -> String {
        let ov = [
            Overlay {
                name: "gauges".into(),
                series: dir.join("case/post/vtk/gauges.vtk.series"),
                has_vel: false,
            },
            Overlay {
                name: "field".into(),
                series: dir.join("case/post/vtk/field.vtk.series"),
                has_vel: true,
            },
        ];
        let p = dir.join("case/post/open_run.py");
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        write(&p, &dir.join("case/frames/parts.vtk.series"), &ov).unwrap();
        std::fs::read_to_string(&p).unwrap()
    }

    #[test]
    fn relative_paths_go_through_the_common_folder() {
        let rel = |a: &str, b: &str| relative(Path::new(a), Path::new(b));
        for (from, to, want) in [
            (
                "/tmp/c/post",
                "/tmp/c/frames/p.series",
                "../frames/p.series",
            ),
            ("/tmp/c/post", "/tmp/c/post/vtk/g.series", "vtk/g.series"),
            ("/tmp/c/./x/../post", "/tmp/c/frames/p", "../frames/p"),
            ("/tmp/a/b/post", "/tmp/c/p", "../../../c/p"),
        ] {
            assert_eq!(rel(from, to).as_deref(), Some(want), "{from} to {to}");
        }
        // nothing shared below the root: absolute
        assert_eq!(rel("/home/u/post", "/tmp/c/p"), None);
        assert_eq!(rel("/a", "/a"), None);
    }

    #[test]
    fn the_script_opens_the_series_relative_to_itself() {
        let dir = tempfile::tempdir().unwrap();
        let text = sample(dir.path());
        for want in [
            "PARTICLES = \"../frames/parts.vtk.series\"\n",
            "(\"gauges\", \"vtk/gauges.vtk.series\", False)",
            "(\"field\", \"vtk/field.vtk.series\", True)",
            "os.path.dirname(os.path.abspath(__file__))",
        ] {
            assert!(text.contains(want), "{want}: {text}");
        }
        // the absolute folder appears only as the fallback for a missing __file__
        let abs = normalized(dir.path()).to_string_lossy().into_owned();
        let with_abs: Vec<&str> = text.lines().filter(|l| l.contains(&abs)).collect();
        assert_eq!(with_abs.len(), 1, "{with_abs:?}");
        assert!(with_abs[0].starts_with("WRITTEN_IN = "));
    }

    #[test]
    fn the_script_shows_the_fluid_coloured_over_the_series() {
        let text = script(Path::new("/tmp/c/frames/parts.vtk.series"), &[]);
        // a Threshold on Type keeping 0 (fluid); the boundary only on --boundary
        for want in [
            "    kept = Threshold(Input=parts)\n    kept.Scalars = ['POINTS', 'Type']\n",
            "    kept.LowerThreshold = lo\n    kept.UpperThreshold = hi\n",
            "fluid = type_range('fluid', 0, 0)\n",
            "if OPTS.boundary and 'Type' in arrays:",
            "Hide(parts, view)",
            // the range over every frame, fixed after the ColorBy calls (which rescale)
            "for t in scan:\n    fluid.UpdatePipeline(t)",
            "'AutomaticRescaleRangeMode', 'Never'",
            // velocity magnitude by default, a titled colour bar, a 2-D x-z camera
            "OPTS.color or next((a for a in ('Vel'",
            "'Vel': 'm/s', 'Press': 'Pa'",
            "bar.Title = title",
            "view.CameraParallelProjection = 1",
            "view.CameraViewUp = [0.0, 0.0, 1.0]",
            "view.CameraPosition = [cx, -10.0 * max(w, h), cz]",
            // pictures and the documented options
            "SaveScreenshot(path, view, ImageResolution=[W, H])",
        ] {
            assert!(text.contains(want), "{want}");
        }
        let rescale = text.find("f.RescaleTransferFunction(lo, hi)").unwrap();
        let last_color_by = text.rfind("ColorBy(").unwrap();
        assert!(rescale > last_color_by, "a later ColorBy resets the range");
        assert!(!text.contains("RescaleTransferFunctionToDataRange("));
        for opt in [
            "--png",
            "--animation",
            "--time",
            "--color",
            "--boundary",
            "--no-interact",
        ] {
            assert!(text.contains(&format!("'{opt}'")), "{opt}");
        }
        assert!(text.contains("python3-paraview"));
    }

    #[test]
    fn the_script_never_waits_for_input_headless() {
        let text = script(Path::new("/tmp/c/frames/parts.vtk.series"), &[]);
        // one Interact call, under INTERACT, which needs a display, no pvbatch, no picture
        assert_eq!(text.matches("Interact(").count(), 1, "{text}");
        assert!(text.contains("elif INTERACT:\n    Render(view)\n    Interact(view)\n"));
        let def = text
            .lines()
            .find(|l| l.starts_with("INTERACT = "))
            .expect("INTERACT defined");
        for need in [
            "AS_PROGRAM",
            "not BATCH",
            "has_display()",
            "not PICTURES",
            "not OPTS.no_interact",
        ] {
            assert!(def.contains(need), "{def} lacks {need}");
        }
        assert!(text.contains("os.environ.get('DISPLAY') or os.environ.get('WAYLAND_DISPLAY')"));
        // headless without a picture: it exits before anything renders
        let exit = text
            .find("if AS_PROGRAM and not has_display() and not PICTURES:")
            .unwrap();
        let first_render = text.find("UpdateAnimationUsingDataTimeSteps").unwrap();
        assert!(exit < first_render);
    }

    #[test]
    fn the_script_compiles_as_python() {
        let dir = tempfile::tempdir().unwrap();
        sample(dir.path());
        let p = dir.path().join("case/post/open_run.py");
        let out = match std::process::Command::new("python3")
            .args(["-m", "py_compile"])
            .arg(&p)
            .output()
        {
            Ok(o) => o,
            Err(e) => {
                eprintln!("no python3 ({e}); skipping the syntax check");
                return;
            }
        };
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
