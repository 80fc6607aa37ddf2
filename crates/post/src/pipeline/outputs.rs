//! Writing the sampled sets and the analyses: CSV, VTK, plots and the ParaView script.

use super::*;

/// Each set's CSV, points CSV, VTK series and plots, with the overlays ParaView's script
/// opens.
pub(super) fn write_sets(
    inp: &Inputs,
    out_dir: &Path,
    sep: &CsvStyle,
) -> Result<(Vec<PathBuf>, Vec<paraview::Overlay>), PostError> {
    let (times, lf) = (&inp.sampled.times, &inp.lf);
    let mut files = Vec::new();
    let mut overlays = Vec::new();
    for (k, set) in inp.sets.iter().enumerate() {
        let values = &inp.sampled.values[k];
        let p = out_dir.join(format!("{}.csv", set.name));
        csv_out::write_set(&p, set, times, values, sep, lf.csv.long)?;
        files.push(p);
        let p = out_dir.join(format!("{}_points.csv", set.name));
        csv_out::write_points(&p, set, sep)?;
        files.push(p);
        let idx = probe_vtk::write_set_series(&out_dir.join("vtk"), set, times, values, inp.depth)?;
        overlays.push(paraview::Overlay {
            name: set.name.clone(),
            series: idx.clone(),
            has_vel: set.vars.contains(&Variable::U) && set.vars.contains(&Variable::V),
        });
        files.push(idx);
        if lf.plots {
            files.extend(plot_set(&out_dir.join("plots"), set, times, values)?);
        }
    }
    Ok((files, overlays))
}

/// The solver's gauge plots, the waves and spectra files and each crests file.
pub(super) fn write_analyses(
    inp: &Inputs,
    out_dir: &Path,
    sep: &CsvStyle,
    waves: &[GaugeWaves],
    spectra: &[spectrum::GaugeSpectrum],
    crests: &[CrestResult],
) -> Result<Vec<PathBuf>, PostError> {
    let plots = inp.lf.plots;
    let mut files = Vec::new();
    // the solver's own gauges, sampled far finer than the frames, where the run has them
    if plots {
        files.extend(solver_gauges::plot_all(&inp.dir.gauges_dir(), &out_dir.join("plots"))?.0);
    }
    if !waves.is_empty() {
        files.extend(write_waves(out_dir, waves, &inp.case, sep, plots)?);
    }
    files.extend(spectrum::write(out_dir, spectra, sep, plots)?);
    for c in crests {
        files.extend(write_crests(
            out_dir,
            c,
            inp.depth,
            &inp.case,
            sep,
            plots,
            plot::series_digits(&inp.all_frames.iter().map(|f| f.time).collect::<Vec<_>>()),
        )?);
    }
    Ok(files)
}

/// ParaView's `open_run.py`: the particles (the series, else the first selected frame) and
/// the sets' overlays.
pub(super) fn write_paraview(
    inp: &Inputs,
    out_dir: &Path,
    overlays: &[paraview::Overlay],
) -> Result<PathBuf, PostError> {
    let p = out_dir.join("open_run.py");
    let particles = if inp.dir.series().is_file() {
        inp.dir.series()
    } else {
        inp.frames[0].path.clone()
    };
    paraview::write(&p, &particles, overlays)?;
    Ok(p)
}
