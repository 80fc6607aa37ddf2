//! The report's figures ([`Figs`]) and their links in report.md.

use super::*;

/// The report's figures: drawn under `pd` with `plots`, each file written listed in `files`.
pub(super) struct Figs {
    pub(super) pd: PathBuf,
    pub(super) plots: bool,
    pub(super) files: Vec<PathBuf>,
}

impl Figs {
    /// Draws `chart` as `plots/STEM.png` (and .svg); returns the link for report.md, none
    /// without plots.
    pub(super) fn fig(&mut self, stem: &str, chart: Chart) -> Result<Option<String>, PostError> {
        if !self.plots {
            return Ok(None);
        }
        self.files.extend(plot::write(&self.pd.join(stem), &chart)?);
        Ok(Some(format!("plots/{stem}.png")))
    }

    /// A profile figure: quantity `(name, unit)` across, z up, without markers.
    pub(super) fn profile(
        &mut self,
        stem: &str,
        title: &str,
        (name, unit): (&str, &str),
        curves: &[Curve],
    ) -> Result<Option<String>, PostError> {
        self.lines(stem, title, &format!("{name} [{unit}]"), "z [m]", curves)
    }

    /// A bed-line figure: `x_label` across, quantity `(name, unit)` up, without markers.
    pub(super) fn bed(
        &mut self,
        stem: &str,
        title: &str,
        x_label: &str,
        (name, unit): (&str, &str),
        curves: &[Curve],
    ) -> Result<Option<String>, PostError> {
        self.lines(stem, title, x_label, &format!("{name} [{unit}]"), curves)
    }

    /// A figure of `curves` without markers.
    fn lines(
        &mut self,
        stem: &str,
        title: &str,
        x_label: &str,
        y_label: &str,
        curves: &[Curve],
    ) -> Result<Option<String>, PostError> {
        let chart = Chart {
            title,
            x_label,
            y_label,
            curves,
            markers: false,
        };
        self.fig(stem, chart)
    }
}

/// A figure's image line in report.md, where it was drawn.
pub(super) fn img(m: &mut String, alt: &str, f: Option<String>) {
    if let Some(f) = f {
        let _ = writeln!(m, "\n![{alt}]({f})\n");
    }
}
