//! Frames × probes: finding the run's frames, choosing output times, and sampling each probe
//! set through `flume_core::interp::Sampler` (the same code as the solver's gauges) over the
//! fluid particles of each frame. Frames are read and sampled in parallel (rayon), probes of
//! one frame too; the sampler buckets particles in a cell list of side 2h.

use crate::probes::{num, ProbeKind, ProbeSet, Source, TimesSpec, Variable};
use crate::PostError;
use flume_core::case::CaseError;
use flume_core::interp::{InterpSettings, Sampler};
use flume_core::layout::CaseDir;
use flume_core::vtk::{read_frame, read_series, Frame};
use flume_core::{Kind, ResolvedCase};
use rayon::prelude::*;
use std::path::PathBuf;

/// One output frame of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameRef {
    /// Simulated time [s].
    pub time: f64,
    /// The VTK file.
    pub path: PathBuf,
}

/// The run's frames in time order: from the series index `frames/parts.vtk.series` if there is
/// one, else every `frames/part_*.vtk` (time from the title line).
pub fn list_frames(dir: &CaseDir) -> Result<Vec<FrameRef>, PostError> {
    let fdir = dir.frames_dir();
    let series = dir.series();
    let mut frames = if series.is_file() {
        let entries = read_series(&series)?;
        let mut out = Vec::with_capacity(entries.len());
        for e in entries {
            let path = fdir.join(&e.name);
            if !path.is_file() {
                return Err(PostError::msg(format!(
                    "{}: lists {} (t = {} s), which does not exist",
                    series.display(),
                    e.name,
                    e.time
                )));
            }
            out.push(FrameRef { time: e.time, path });
        }
        out
    } else if fdir.is_dir() {
        let mut names: Vec<PathBuf> = std::fs::read_dir(&fdir)
            .map_err(|source| PostError::Io {
                path: fdir.clone(),
                source,
            })?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with("part_") && n.ends_with(".vtk"))
            })
            .collect();
        names.sort();
        let mut out = Vec::new();
        for path in names {
            let time = title_time(&path).ok_or_else(|| {
                PostError::msg(format!(
                    "{}: no time in the title line, and no {} to give one",
                    path.display(),
                    series.display()
                ))
            })?;
            out.push(FrameRef { time, path });
        }
        out
    } else {
        return Err(PostError::msg(format!(
            "{}: no output frames (the directory does not exist): run `solver` on the case first",
            fdir.display()
        )));
    };
    if frames.is_empty() {
        return Err(PostError::msg(format!(
            "{}: no output frames: run `solver` on the case first",
            fdir.display()
        )));
    }
    frames.sort_by(|a, b| a.time.total_cmp(&b.time));
    Ok(frames)
}

fn title_time(path: &std::path::Path) -> Option<f64> {
    use std::io::Read;
    let mut buf = [0u8; 256];
    let n = std::fs::File::open(path).ok()?.read(&mut buf).ok()?;
    let text = String::from_utf8_lossy(&buf[..n]);
    let title = text.lines().nth(1)?;
    title.split("t=").nth(1)?.trim().parse().ok()
}

/// The frames the `times` section selects, or a located error for a time not in the run.
pub fn select_times(
    frames: &[FrameRef],
    spec: &TimesSpec,
    src: &Source,
) -> Result<Vec<FrameRef>, CaseError> {
    let (Some(first), Some(last)) = (frames.first(), frames.last()) else {
        return Err(src.err("times", "the run has no output frames: run `solver` first"));
    };
    let (t0, t1) = (first.time, last.time);
    let min_gap = frames
        .windows(2)
        .map(|w| w[1].time - w[0].time)
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min);
    let gap = if min_gap.is_finite() { min_gap } else { 0.0 };
    let tol = |t: f64| 1e-6 * t.abs().max(1.0) + 1e-3 * gap;
    let span = format!(
        "the run's {} frames go from t = {t0} s to t = {t1} s",
        frames.len()
    );
    let nearest = |t: f64| {
        frames
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1.time - t).abs().total_cmp(&(b.1.time - t).abs()))
            .map_or(0, |(i, _)| i)
    };
    if let Some((key, t)) = [("times.list", &spec.list), ("times.nearest", &spec.nearest)]
        .into_iter()
        .find_map(|(k, l)| l.as_ref()?.iter().find(|t| !t.is_finite()).map(|t| (k, *t)))
    {
        return Err(src.err(
            key,
            format!("{} is not a time: give finite times in seconds", num(t)),
        ));
    }
    let mut idx: Vec<usize> = if let Some(list) = &spec.list {
        let mut v = Vec::new();
        for &t in list {
            let i = nearest(t);
            if (frames[i].time - t).abs() > tol(t) {
                return Err(src.err(
                    "times.list",
                    format!("t = {} s is not an output time ({span}; the nearest is {} s); use `times: {{nearest: [...]}}` to take the nearest frame", num(t), frames[i].time),
                ));
            }
            v.push(i);
        }
        v
    } else if let Some(list) = &spec.nearest {
        let mut v = Vec::new();
        for &t in list {
            if t < t0 - gap - tol(t) || t > t1 + gap + tol(t) {
                return Err(src.err(
                    "times.nearest",
                    format!("t = {} s is not in the run ({span})", num(t)),
                ));
            }
            v.push(nearest(t));
        }
        v
    } else {
        // `end` is the run's last output time
        let a = spec.from.map_or(f64::NEG_INFINITY, |v| v.resolve(t1));
        let b = spec.to.map_or(f64::INFINITY, |v| v.resolve(t1));
        let v: Vec<usize> = (0..frames.len())
            .filter(|&i| frames[i].time >= a - tol(a) && frames[i].time <= b + tol(b))
            .collect();
        if v.is_empty() {
            let field = if a > t1 { "times.from" } else { "times" };
            return Err(src.err(
                field,
                format!(
                    "no output frame in the range [{}, {}] s ({span})",
                    num(a),
                    num(b)
                ),
            ));
        }
        v
    };
    if idx.is_empty() {
        let key = if spec.list.is_some() {
            "times.list"
        } else {
            "times.nearest"
        };
        return Err(src.err(
            key,
            format!("selects no output time ({span}): give at least one time"),
        ));
    }
    idx.sort_unstable();
    idx.dedup();
    let every = spec.every.unwrap_or(1);
    Ok(idx
        .into_iter()
        .step_by(every)
        .map(|i| frames[i].clone())
        .collect())
}

/// The point arrays every frame must hold for what the probes file asks, and what needs each:
/// a frame written without one (`run.output_arrays`) is refused with a message naming it,
/// never sampled with the reader's placeholders (velocity 0, density 1000, all fluid).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Needs {
    /// (array, what needs it).
    pub arrays: Vec<(&'static str, String)>,
}

impl Needs {
    /// What `lf`'s probe sets `sets`, crests and report need. Every sum needs `Rhop` (the
    /// particles' volumes m/rho; pressure comes from `Press`, else from `Rhop` by the Tait
    /// law) and, unless `include_boundary`, `Type` (fluid from walls); u and v need `Vel`, and
    /// so do crests' profiles and the report.
    pub fn of(lf: &crate::probes::LinesFile, sets: &[ProbeSet]) -> Self {
        let mut arrays = vec![(
            "Rhop",
            "the particles' volumes m/rho in every kernel sum".to_string(),
        )];
        if !lf.include_boundary {
            arrays.push((
                "Type",
                "telling fluid particles from wall particles in every sum".to_string(),
            ));
        }
        let mut vel: Vec<String> = sets
            .iter()
            .filter(|s| {
                s.vars
                    .iter()
                    .any(|v| matches!(v, Variable::U | Variable::V))
            })
            .map(|s| format!("probe set `{}`", s.name))
            .collect();
        if !lf.crests.is_empty() {
            vel.push("the crests' profiles".into());
        }
        if lf.report.is_some() {
            vel.push("the report".into());
        }
        if !vel.is_empty() {
            arrays.push(("Vel", format!("u and v of {}", vel.join(", "))));
        }
        Self { arrays }
    }

    /// Ok when `frame` holds every array needed; else one error naming the missing arrays,
    /// the file, what needs them and how to write them.
    pub fn check(&self, frame: &Frame) -> Result<(), flume_core::vtk::VtkError> {
        let missing: Vec<&(&str, String)> = self
            .arrays
            .iter()
            .filter(|(a, _)| !frame.arrays.has(a))
            .collect();
        if missing.is_empty() {
            return Ok(());
        }
        let names: Vec<&str> = missing.iter().map(|(a, _)| *a).collect();
        let why: Vec<String> = missing
            .iter()
            .map(|(a, w)| {
                if missing.len() > 1 {
                    format!("{w} ({a})")
                } else {
                    w.clone()
                }
            })
            .collect();
        frame.require_for(&names, &why.join("; "))
    }
}

/// The particles of one frame that the sums run over.
pub struct FluidFrame {
    /// Time [s].
    pub time: f64,
    /// Positions [m].
    pub pos: Vec<[f64; 2]>,
    /// Velocities [m/s].
    pub vel: Vec<[f32; 2]>,
    /// Densities [kg/m^3].
    pub rho: Vec<f32>,
    /// Pressures [Pa] (from the file, or from the Tait law when it has no `Press`).
    pub press: Vec<f32>,
}

impl FluidFrame {
    /// Reads `frame`, keeping fluid particles (and boundary ones if `include_boundary`);
    /// refuses a frame that lacks an array in `needs`.
    pub fn read(
        frame: &FrameRef,
        case: &ResolvedCase,
        include_boundary: bool,
        needs: &Needs,
    ) -> Result<Self, PostError> {
        let f = read_frame(&frame.path)?;
        needs.check(&f)?;
        let p = &f.particles;
        let c = &case.constants;
        let press_all: Vec<f32> = match &f.press {
            Some(v) => v.clone(),
            None => p
                .rho
                .iter()
                .map(|&r| {
                    flume_core::eos::tait_pressure(r as f64, c.rho0, case.derived.b, c.gamma) as f32
                })
                .collect(),
        };
        let keep: Vec<usize> = (0..p.len())
            .filter(|&i| include_boundary || p.kind[i] == Kind::Fluid)
            .collect();
        Ok(Self {
            time: frame.time,
            pos: keep.iter().map(|&i| p.pos[i]).collect(),
            vel: keep.iter().map(|&i| p.vel[i]).collect(),
            rho: keep.iter().map(|&i| p.rho[i]).collect(),
            press: keep.iter().map(|&i| press_all[i]).collect(),
        })
    }

    /// A sampler over these particles.
    pub fn sampler(&self, case: &ResolvedCase, settings: InterpSettings) -> Sampler<'_> {
        Sampler::new(
            &self.pos,
            &self.vel,
            &self.rho,
            &self.press,
            case.derived.mass,
            case.derived.h,
            case.dp,
            settings,
        )
    }
}

/// Still-water level used as eta = 0 (0 when the case has none).
pub fn eta_reference(case: &ResolvedCase) -> f64 {
    case.still_water_level.unwrap_or(0.0)
}

/// Samples one set on one frame: `points × vars` values, NaN where there is no fluid.
pub fn sample_set(s: &Sampler, set: &ProbeSet, eta_ref: f64) -> Vec<f64> {
    set.points
        .par_iter()
        .flat_map_iter(|p| {
            if set.kind == ProbeKind::Elevation {
                let eta = s
                    .elevation(p.x, p.z, set.z_top)
                    .map_or(f64::NAN, |z| z - eta_ref);
                return vec![eta];
            }
            let smp = if set.kind == ProbeKind::Face {
                // on the face itself: half the kernel's support lies in the body
                s.sample_above([p.x, p.z], 0.5 * s.settings.threshold)
            } else {
                s.sample([p.x, p.z])
            };
            set.vars
                .iter()
                .map(|v| match v {
                    Variable::U => smp.vel.map_or(f64::NAN, |v| v[0]),
                    Variable::V => smp.vel.map_or(f64::NAN, |v| v[1]),
                    Variable::Pressure => smp.press.unwrap_or(f64::NAN),
                    Variable::Density => smp.rho.unwrap_or(f64::NAN),
                    Variable::KernelSum => smp.kernel_sum,
                    Variable::Elevation => f64::NAN,
                })
                .collect()
        })
        .collect()
}

/// Sampled values: `values[set][time][point * vars + var]`, NaN where there is no fluid.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampled {
    /// Output times [s].
    pub times: Vec<f64>,
    /// Values per set, per time.
    pub values: Vec<Vec<Vec<f64>>>,
}

/// Samples every set on every frame (frames in parallel).
pub fn sample_all(
    frames: &[FrameRef],
    sets: &[ProbeSet],
    case: &ResolvedCase,
    settings: InterpSettings,
    include_boundary: bool,
    needs: &Needs,
) -> Result<Sampled, PostError> {
    let eta_ref = eta_reference(case);
    let per_frame: Vec<Vec<Vec<f64>>> = frames
        .par_iter()
        .map(|f| {
            let ff = FluidFrame::read(f, case, include_boundary, needs)?;
            let s = ff.sampler(case, settings);
            Ok(sets
                .iter()
                .map(|set| sample_set(&s, set, eta_ref))
                .collect())
        })
        // in frame order, so that an error names the first bad frame, not whichever thread
        // failed first
        .collect::<Vec<Result<_, PostError>>>()
        .into_iter()
        .collect::<Result<_, PostError>>()?;
    let mut values: Vec<Vec<Vec<f64>>> = vec![Vec::with_capacity(frames.len()); sets.len()];
    for fr in per_frame {
        for (k, v) in fr.into_iter().enumerate() {
            values[k].push(v);
        }
    }
    Ok(Sampled {
        times: frames.iter().map(|f| f.time).collect(),
        values,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::probes::{Probe, ProbeSet};
    use crate::testutil;
    use flume_core::case::BoxSpec;

    const DP: f64 = 0.02;

    fn dom() -> BoxSpec {
        BoxSpec {
            min: [-0.5, -0.5],
            max: [3.0, 2.0],
        }
    }

    /// A set of point probes at `pts` measuring `vars`.
    fn points(vars: Vec<Variable>, pts: &[[f64; 2]]) -> ProbeSet {
        set(ProbeKind::Points, vars, pts, 0.0)
    }

    fn set(kind: ProbeKind, vars: Vec<Variable>, pts: &[[f64; 2]], z_top: f64) -> ProbeSet {
        ProbeSet {
            name: "t".into(),
            kind,
            vars,
            points: pts
                .iter()
                .map(|p| Probe {
                    label: String::new(),
                    x: p[0],
                    z: p[1],
                })
                .collect(),
            z_top,
            note: String::new(),
        }
    }

    fn frame_of(s: &flume_core::ParticleSet, press: &[f32]) -> FluidFrame {
        let keep: Vec<usize> = (0..s.len()).filter(|&i| s.kind[i] == Kind::Fluid).collect();
        FluidFrame {
            time: 0.0,
            pos: keep.iter().map(|&i| s.pos[i]).collect(),
            vel: keep.iter().map(|&i| s.vel[i]).collect(),
            rho: keep.iter().map(|&i| s.rho[i]).collect(),
            press: keep.iter().map(|&i| press[i]).collect(),
        }
    }

    #[test]
    fn linear_field_is_exact_at_nodes_and_centres_and_close_elsewhere() {
        // u = 0.5 + 0.3 x - 0.2 z, v = -0.1 + 0.05 x + 0.4 z on a lattice 2 m x 1 m.
        let fu = |x: f64, z: f64| 0.5 + 0.3 * x - 0.2 * z;
        let fv = |x: f64, z: f64| -0.1 + 0.05 * x + 0.4 * z;
        let (s, p) = testutil::block(
            DP,
            0.0,
            2.0,
            |_| 1.0,
            0,
            |x, z| (fu(x, z), fv(x, z), 1000.0, 0.0),
        );
        let case = testutil::case(DP, 1.0, dom());
        let ff = frame_of(&s, &p);
        let smp = ff.sampler(&case, InterpSettings::default());
        let vars = vec![Variable::U, Variable::V, Variable::KernelSum];
        let grad = (0.3f64.hypot(0.2)).max(0.05f64.hypot(0.4));
        // nodes and cell centres at least 2h from every edge of the fluid
        let mut exact = Vec::new();
        for i in 0..10 {
            let x = 0.5 + (i as f64 + 0.5) * DP * 3.0;
            let z = 0.3 + (i as f64 + 0.5) * DP * 2.0;
            exact.push([x - 0.5 * DP * (i % 2) as f64, z]); // nodes: (k + 1/2) dp
            exact.push([x + 0.5 * DP, z + 0.5 * DP]); // cell centres: k dp
        }
        let got = sample_set(&smp, &points(vars.clone(), &exact), 0.0);
        for (k, q) in exact.iter().enumerate() {
            let (u, v, ks) = (got[3 * k], got[3 * k + 1], got[3 * k + 2]);
            assert!((ks - 1.0).abs() < 0.02, "kernel sum {ks} at {q:?}");
            // f32 velocities: rounding of values near 1 is 6e-8
            assert!(
                (u - fu(q[0], q[1])).abs() < 2e-7,
                "u {u} at {q:?}: {}",
                u - fu(q[0], q[1])
            );
            assert!(
                (v - fv(q[0], q[1])).abs() < 2e-7,
                "v at {q:?}: {}",
                v - fv(q[0], q[1])
            );
        }
        // arbitrary points inside: within 2e-3 dp |grad f|
        let mut worst: f64 = 0.0;
        let pts: Vec<[f64; 2]> = (0..200)
            .map(|i| {
                [
                    0.3 + 1.4 * ((i * 37 % 200) as f64 / 200.0),
                    0.2 + 0.55 * ((i * 73 % 200) as f64 / 200.0),
                ]
            })
            .collect();
        let got = sample_set(&smp, &points(vars, &pts), 0.0);
        for (k, q) in pts.iter().enumerate() {
            let eu = (got[3 * k] - fu(q[0], q[1])).abs();
            let ev = (got[3 * k + 1] - fv(q[0], q[1])).abs();
            worst = worst.max(eu.max(ev));
        }
        assert!(
            worst < 2e-3 * DP * grad,
            "worst error {worst:e} = {} dp |grad f|",
            worst / (DP * grad)
        );
    }

    #[test]
    fn hydrostatic_set_gives_rho0_g_depth() {
        // Hydrostatic density from the Tait law, no Press array in the file: post computes the
        // pressure from the density and must find rho0 g (d - z).
        let depth = 1.0;
        let case = testutil::case(DP, depth, dom());
        let (b, g, rho0, gamma) = (
            case.derived.b,
            case.constants.g,
            case.constants.rho0,
            case.constants.gamma,
        );
        let (s, p) = testutil::block(
            DP,
            0.0,
            2.0,
            |_| depth,
            3,
            |_, z| {
                (
                    0.0,
                    0.0,
                    flume_core::eos::hydrostatic_density(z, depth, rho0, g, b, gamma),
                    0.0,
                )
            },
        );
        let dir = tempfile::tempdir().unwrap();
        let cd = testutil::write_case(dir.path(), &case, &[(0.0, s, p)], false);
        let frames = list_frames(&cd).unwrap();
        let pts: Vec<[f64; 2]> = (0..12)
            .map(|i| [1.0 + 0.013 * i as f64, 0.1 + 0.061 * i as f64])
            .collect();
        let st = points(vec![Variable::Pressure, Variable::Density], &pts);
        let out = sample_all(
            &frames,
            std::slice::from_ref(&st),
            &case,
            InterpSettings::default(),
            false,
            &Needs::default(),
        )
        .unwrap();
        let vals = &out.values[0][0];
        for (k, q) in pts.iter().enumerate() {
            let want = rho0 * g * (depth - q[1]);
            // within 0.2 % of the pressure at the bed (Tait is not exactly linear in rho;
            // f32 densities give 0.1 Pa)
            assert!(
                (vals[2 * k] - want).abs() < 2e-3 * rho0 * g * depth,
                "p {} vs {want} at z {}",
                vals[2 * k],
                q[1]
            );
        }
    }

    #[test]
    fn elevation_of_a_flat_lattice_and_its_step_dependence() {
        // Surface (top row + dp/2) at z = 1.0. Threshold 0.4 lies 0.22 dp above it (issue:
        // within 0.03 dp); 0.5 lies on it. The vertical step changes the result by the linear
        // interpolation's error, which grows with the step squared: measured 0.2172 dp at a
        // step of dp/10, 0.2178 dp at dp/4 (the default), 0.2278 dp at dp/2.
        let depth = 1.0;
        let case = testutil::case(DP, depth, dom());
        let (s, p) = testutil::block(DP, 0.0, 2.0, |_| depth, 3, |_, _| (0.0, 0.0, 1000.0, 0.0));
        let ff = frame_of(&s, &p);
        let gauges = set(
            ProbeKind::Elevation,
            vec![Variable::Elevation],
            &[[0.5, 0.0], [1.01, 0.0], [1.333, 0.0]],
            1.5,
        );
        let mut by_step = Vec::new();
        for step in [0.1, 0.25, 0.5] {
            let st = InterpSettings {
                surface_threshold: 0.4,
                step_dp: step,
                ..Default::default()
            };
            let smp = ff.sampler(&case, st);
            let eta = sample_set(&smp, &gauges, depth);
            for e in &eta {
                assert!(
                    (e / DP - 0.22).abs() < 0.03,
                    "step {step} dp: eta = {} dp",
                    e / DP
                );
            }
            by_step.push(eta[0]);
            let half = ff.sampler(
                &case,
                InterpSettings {
                    step_dp: step,
                    ..Default::default()
                },
            );
            for e in sample_set(&half, &gauges, depth) {
                assert!(
                    e.abs() < 0.03 * DP,
                    "threshold 0.5, step {step}: eta = {} dp",
                    e / DP
                );
            }
        }
        let d_quarter = (by_step[1] - by_step[0]).abs() / DP;
        let d_half = (by_step[2] - by_step[0]).abs() / DP;
        assert!(
            d_quarter < 0.002 && d_half < 0.015,
            "step dependence: dp/4 {d_quarter} dp, dp/2 {d_half} dp"
        );
        // a gauge over no fluid reads nothing (NaN, an empty cell), not 0
        let dry = set(
            ProbeKind::Elevation,
            vec![Variable::Elevation],
            &[[2.8, 0.0]],
            1.5,
        );
        assert!(sample_set(&ff.sampler(&case, InterpSettings::default()), &dry, depth)[0].is_nan());
    }

    #[test]
    fn frames_without_an_array_are_refused_never_filled() {
        let case = testutil::case(DP, 1.0, dom());
        let (s, p) = testutil::block(DP, 0.0, 2.0, |_| 1.0, 2, |_, _| (0.3, 0.1, 1001.0, 5.0));
        let pts = [[1.0, 0.5]];
        let uvp = points(vec![Variable::U, Variable::Pressure], &pts);
        let p_only = points(vec![Variable::Pressure, Variable::Density], &pts);
        let lines = |text: &str| -> crate::probes::LinesFile {
            flume_core::case::parse_yaml(std::path::Path::new("l.yaml"), text).unwrap()
        };
        let plain = lines("plots: false\n");
        let with_walls = lines("include_boundary: true\n");
        let run = |arrays: &[&str], st: &ProbeSet, lf: &crate::probes::LinesFile| {
            let dir = tempfile::tempdir().unwrap();
            let cd = testutil::write_case_with(
                dir.path(),
                &case,
                &[(0.0, s.clone(), p.clone())],
                arrays,
            );
            let frames = list_frames(&cd).unwrap();
            let needs = Needs::of(lf, std::slice::from_ref(st));
            sample_all(
                &frames,
                std::slice::from_ref(st),
                &case,
                InterpSettings::default(),
                lf.include_boundary,
                &needs,
            )
            .map(|o| o.values[0][0].clone())
            .map_err(|e| e.to_string())
        };
        // no Vel: u refused (not 0), pressure and density still sampled
        let e = run(&["Rhop", "Press", "Type"], &uvp, &plain).unwrap_err();
        assert!(
            e.contains("part_0000.vtk: the frame has no `Vel` array, needed for u and v of probe set `t`: the run was written with `run.output_arrays` lacking it; rerun the solver with `Vel` in run.output_arrays"),
            "{e}"
        );
        let v = run(&["Rhop", "Press", "Type"], &p_only, &plain).unwrap();
        assert!(
            (v[0] - 5.0).abs() < 1e-4 && (v[1] - 1001.0).abs() < 1e-3,
            "{v:?}"
        );
        // no Rhop: every sum needs the volumes m/rho, pressure too (not 1000 kg/m^3)
        let e = run(&["Vel", "Press", "Type"], &p_only, &plain).unwrap_err();
        assert!(
            e.contains("no `Rhop` array, needed for the particles' volumes m/rho"),
            "{e}"
        );
        // no Type: walls would count as fluid; with include_boundary they are summed anyway
        let e = run(&["Vel", "Rhop"], &p_only, &plain).unwrap_err();
        assert!(
            e.contains("no `Type` array, needed for telling fluid particles from wall particles"),
            "{e}"
        );
        run(&["Vel", "Rhop"], &p_only, &with_walls).unwrap();
        // several missing: one message naming them all
        let e = run(&["Idp"], &uvp, &plain).unwrap_err();
        assert!(
            e.contains("no `Rhop`, `Type` and `Vel` arrays, needed for "),
            "{e}"
        );
        assert!(e.contains("lacking them"), "{e}");
        // no Press: pressure from the density (Tait), as before
        let v = run(&["Vel", "Rhop", "Type"], &uvp, &plain).unwrap();
        assert!((v[0] - 0.3).abs() < 1e-6 && v[1].is_finite(), "{v:?}");
    }

    #[test]
    fn time_selection() {
        let frames: Vec<FrameRef> = (0..11)
            .map(|i| FrameRef {
                time: i as f64 * 0.1,
                path: PathBuf::from(format!("f{i}")),
            })
            .collect();
        let text = "times:\n  list: [0.3, 0.35]\n";
        let file = std::path::Path::new("lines.yaml");
        let src = Source { file, text };
        let pick = |spec: TimesSpec| {
            select_times(&frames, &spec, &src).map(|v| {
                v.iter()
                    .map(|f| (f.time * 10.0).round() as i32)
                    .collect::<Vec<_>>()
            })
        };
        assert_eq!(pick(TimesSpec::default()).unwrap().len(), 11);
        assert_eq!(
            pick(TimesSpec {
                from: Some(0.25.into()),
                to: Some(0.6.into()),
                ..Default::default()
            })
            .unwrap(),
            vec![3, 4, 5, 6]
        );
        // relative to the run's last output time (1 s here)
        assert_eq!(
            pick(TimesSpec {
                from: Some(crate::probes::TimeRef::FromEnd(0.3)),
                to: Some(crate::probes::TimeRef::FromEnd(0.0)),
                ..Default::default()
            })
            .unwrap(),
            vec![7, 8, 9, 10]
        );
        assert_eq!(
            pick(TimesSpec {
                every: Some(5),
                ..Default::default()
            })
            .unwrap(),
            vec![0, 5, 10]
        );
        assert_eq!(
            pick(TimesSpec {
                nearest: Some(vec![0.33, 0.29, 0.96]),
                ..Default::default()
            })
            .unwrap(),
            vec![3, 10]
        );
        assert_eq!(
            pick(TimesSpec {
                list: Some(vec![0.3, 0.7]),
                ..Default::default()
            })
            .unwrap(),
            vec![3, 7]
        );
        let e = pick(TimesSpec {
            list: Some(vec![0.3, 0.35]),
            ..Default::default()
        })
        .unwrap_err();
        assert_eq!(e.line, Some(2));
        assert!(
            e.to_string().contains("t = 0.35 s is not an output time")
                && e.to_string().contains("nearest"),
            "{e}"
        );
        let e = pick(TimesSpec {
            nearest: Some(vec![5.0]),
            ..Default::default()
        })
        .unwrap_err();
        assert!(e.message.contains("not in the run"), "{e}");
        assert!(pick(TimesSpec {
            from: Some(2.0.into()),
            ..Default::default()
        })
        .unwrap_err()
        .message
        .contains("no output frame"));
        // empty or non-finite selections are errors, not a panic or t = 0
        for spec in [
            TimesSpec {
                list: Some(vec![]),
                ..Default::default()
            },
            TimesSpec {
                nearest: Some(vec![]),
                ..Default::default()
            },
        ] {
            let e = pick(spec).unwrap_err();
            assert!(e.message.contains("selects no output time"), "{e}");
        }
        let e = pick(TimesSpec {
            list: Some(vec![f64::NAN]),
            ..Default::default()
        })
        .unwrap_err();
        assert_eq!((e.field.as_str(), e.line), ("times.list", Some(2)), "{e}");
        assert!(e.message.contains("NaN is not a time"), "{e}");
        let e = pick(TimesSpec {
            nearest: Some(vec![1e300]),
            ..Default::default()
        })
        .unwrap_err();
        assert!(e.message.contains("t = 1e300 s is not in the run"), "{e}");
        assert!(select_times(&[], &TimesSpec::default(), &src).is_err());
    }
}
