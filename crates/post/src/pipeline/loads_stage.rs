//! The loads stage: the solver's body files and the face sets' pressure integrals analysed
//! ([`crate::loads`]), written ([`crate::loads_out`]) and summarised.

use super::*;
use crate::loads::{self, LoadResult, Signal};
use crate::loads_out;

/// The loads' results and each face set's force.
#[derive(Default)]
pub(super) struct LoadsResults {
    pub results: Vec<LoadResult>,
    pub faces: Vec<(String, [Signal; 2])>,
    /// The files read.
    pub read: Vec<PathBuf>,
}

/// The signals of `gauges/forces.csv` and `gauges/bodies.csv` (those the run has) and of the
/// face sets, each analysed over `loads.window` after `loads.smooth`.
pub(super) fn loads_stage(
    inp: &Inputs,
    src: &Source,
    notes: &mut Notes,
) -> Result<LoadsResults, PostError> {
    let mut out = LoadsResults::default();
    let names: Vec<String> = inp.case.bodies.iter().map(|b| b.name.clone()).collect();
    let mut signals = Vec::new();
    for file in ["forces.csv", "bodies.csv"] {
        let p = inp.dir.gauges_dir().join(file);
        if !p.is_file() {
            continue;
        }
        let t = crate::gauge_files::read(&p)?;
        let found = loads::signals_of(&t, &names);
        if found.is_empty() {
            notes.warnings.push(format!(
                "{}: no column names a body of the case ({}): its loads are not analysed",
                p.display(),
                if names.is_empty() {
                    "it has none".to_string()
                } else {
                    names.join(", ")
                }
            ));
        }
        signals.extend(found);
        out.read.push(p);
    }
    for (k, spec) in inp.lf.probes.iter().enumerate() {
        if spec.kind != ProbeKind::Face {
            continue;
        }
        let face = probes::face_geometry(spec, k, &inp.case, src)?;
        let f = loads::face_signals(
            &spec.name,
            &face,
            &inp.sampled.times,
            &inp.sampled.values[k],
        );
        signals.extend(f.iter().cloned());
        out.faces.push((spec.name.clone(), f));
    }
    if signals.is_empty() && inp.lf.loads.is_some() {
        notes.warnings.push(format!(
            "loads: the run has no {} nor {} and the probes file no face set: nothing to analyse",
            inp.dir.gauges_dir().join("forces.csv").display(),
            inp.dir.gauges_dir().join("bodies.csv").display()
        ));
    }
    let spec = inp.lf.loads.unwrap_or_default();
    let window = spec.window.and_then(|w| w.range(inp.run_end));
    if let (Some(w), Some(given)) = (window, spec.window) {
        notes.resolved.push(format!(
            "loads.window {} = [{}, {}] s",
            given.describe(),
            fmt_coord(w[0]),
            fmt_coord(w[1])
        ));
    }
    for s in signals {
        let r = loads::analyse(s, window, spec.smooth.unwrap_or(0.0));
        // a constant signal (Fz through a vertical face) has no waves to warn about
        if r.stats.waves == 0 && !(r.stats.max == r.stats.min) {
            notes.warnings.push(format!(
                "loads: {} has no whole wave in [{}, {}] s ({} samples): its F1/3 and amplitude are empty",
                r.signal.header(),
                fmt_coord(r.window[0]),
                fmt_coord(r.window[1]),
                r.stats.samples
            ));
        }
        out.results.push(r);
    }
    Ok(out)
}

/// Writes `loads.csv`, the face sets' force files and the plots.
pub(super) fn write_loads(
    out_dir: &Path,
    l: &LoadsResults,
    sep: &CsvStyle,
    plots: bool,
) -> Result<Vec<PathBuf>, PostError> {
    let mut files = Vec::new();
    if l.results.is_empty() {
        return Ok(files);
    }
    files.push(loads_out::write_loads_csv(out_dir, &l.results, sep)?);
    for (name, f) in &l.faces {
        files.push(loads_out::write_face_csv(out_dir, name, f, sep)?);
    }
    if plots {
        files.extend(loads_out::plot_loads(&out_dir.join("plots"), &l.results)?);
    }
    Ok(files)
}

/// The summary's loads lines: one per body and component.
pub(super) fn loads_summary(l: &LoadsResults) -> String {
    let mut s = String::new();
    if l.results.is_empty() {
        return s;
    }
    let _ = writeln!(
        s,
        "\nloads ({}; waves by zero up-crossing about the mean, F1/3 the mean of the highest third of their peaks; loads.csv):",
        l.read
            .iter()
            .map(|p| p.display().to_string())
            .chain((!l.faces.is_empty()).then(|| "the face sets' pressure integrals".to_string()))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for r in &l.results {
        let st = &r.stats;
        let _ = writeln!(
            s,
            "  {}: over {}-{} s mean {}, max {}, min {}, {} waves, F1/3 {}, amplitude {}",
            r.signal.header(),
            fmt_coord(r.window[0]),
            fmt_coord(r.window[1]),
            fmt_num(st.mean),
            fmt_num(st.max),
            fmt_num(st.min),
            st.waves,
            fmt_num(st.f13),
            fmt_num(st.amplitude)
        );
    }
    s
}
