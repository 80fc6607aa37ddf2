//! Plots (PNG and SVG) with plotters: time series at gauges and profiles along lines, so a user
//! can look rather than read. The font is bundled (DejaVu Sans, `assets/`) and registered at
//! start, so nothing depends on the system's fonts. Files are written atomically.
//!
//! Every curve is drawn: past the palette's ten colours the curves are split into panels of
//! ten, stacked in one picture, each panel's title saying which curves it holds. A curve
//! with no finite point (a probe dry at every time) still has its legend entry, marked
//! `(dry: no fluid)`. Times in titles and legends are rounded to the output interval
//! ([`time_digits`], [`fmt_time`]).

use crate::PostError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";
const SIZE: (u32, u32) = (1000, 600);
/// Curves a panel holds: one colour each from the palette.
pub const PER_PANEL: usize = COLOURS.len();

/// Decimals for times `dt` apart: one more than the interval needs (`0.1` s: 2, `t = 0.60
/// s`; `0.005` s: 4), between 1 and 6.
pub fn time_digits(dt: f64) -> usize {
    if !(dt.is_finite() && dt > 0.0) {
        return 2;
    }
    ((-dt.log10() - 1e-9).ceil() + 1.0).clamp(1.0, 6.0) as usize
}

/// Decimals for a series of output times: from their median interval ([`time_digits`]).
pub fn series_digits(times: &[f64]) -> usize {
    let mut d: Vec<f64> = times
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .collect();
    if d.is_empty() {
        return 2;
    }
    d.sort_by(f64::total_cmp);
    time_digits(d[d.len() / 2])
}

/// A time for a title or legend, `digits` decimals (`0.60`, not `0.600133824`).
pub fn fmt_time(t: f64, digits: usize) -> String {
    format!("{t:.digits$}")
}

/// What [`write_counted`] drew.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Drawn {
    /// The files written (PNG and SVG).
    pub files: Vec<PathBuf>,
    /// Curves drawn, each with its legend entry.
    pub curves: usize,
    /// Panels in the picture (one unless there are more curves than [`PER_PANEL`]).
    pub panels: usize,
    /// Labels of the curves with no finite point (dry at every time).
    pub dry: Vec<String>,
}

/// Registers the bundled font as `sans-serif` (once; later calls do nothing).
pub fn register_font() -> Result<(), PostError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok {
        Ok(())
    } else {
        Err(PostError::msg(
            "the bundled font (DejaVuSans.ttf) could not be loaded".to_string(),
        ))
    }
}

/// One curve: a legend label and its points; NaN points break the line (no fluid there).
pub struct Curve {
    /// Legend label.
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
}

/// What to draw.
pub struct Chart<'a> {
    /// Title.
    pub title: &'a str,
    /// x-axis label with unit.
    pub x_label: &'a str,
    /// y-axis label with unit.
    pub y_label: &'a str,
    /// The curves.
    pub curves: &'a [Curve],
    /// Draw markers at the points too.
    pub markers: bool,
}

impl<'a> Chart<'a> {
    /// A chart of `curves` against time (`time [s]` on the x axis), without markers.
    pub fn time_series(title: &'a str, y_label: &'a str, curves: &'a [Curve]) -> Self {
        Self {
            title,
            x_label: "time [s]",
            y_label,
            curves,
            markers: false,
        }
    }
}

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * lo.abs().max(1.0) {
        let pad = 0.05 * lo.abs().max(1e-3);
        return (lo - pad, hi + pad);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Line colours: the Tableau 10 palette (distinct on white, no pale yellow), cycled.
const COLOURS: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

fn colour(k: usize) -> RGBAColor {
    let (r, g, b) = COLOURS[k % COLOURS.len()];
    RGBColor(r, g, b).to_rgba()
}

/// Where the legend covers the fewest points of the curves (the segments between points
/// sampled too): the corners first, then the middle of either side. `x` and `y` are the axis
/// ranges, `plot` the plotting area and `legend` the legend box, in pixels. Returns the
/// position and how many sampled points it covers.
fn legend_position(
    curves: &[Curve],
    x: (f64, f64),
    y: (f64, f64),
    plot: (u32, u32),
    legend: (f64, f64),
) -> (SeriesLabelPosition, usize) {
    use SeriesLabelPosition::*;
    let (pw, ph) = (plot.0 as f64, plot.1 as f64);
    let to_px = |p: (f64, f64)| {
        (
            (p.0 - x.0) / (x.1 - x.0) * pw,
            (y.1 - p.1) / (y.1 - y.0) * ph,
        )
    };
    let mut pts = Vec::new();
    for c in curves {
        for w in c.points.windows(2) {
            if !(w[0].0.is_finite()
                && w[0].1.is_finite()
                && w[1].0.is_finite()
                && w[1].1.is_finite())
            {
                continue;
            }
            let (a, b) = (to_px(w[0]), to_px(w[1]));
            let n = ((b.0 - a.0).hypot(b.1 - a.1) / 4.0)
                .ceil()
                .clamp(1.0, 400.0) as usize;
            for i in 0..=n {
                let f = i as f64 / n as f64;
                pts.push((a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1)));
            }
        }
        if let [p] = c.points.as_slice() {
            pts.push(to_px(*p));
        }
    }
    let (lw, lh) = legend;
    let mid = |len: f64, l: f64| (len - l) / 2.0;
    let cands = [
        (UpperRight, pw - lw - 5.0, 5.0),
        (UpperLeft, 5.0, 5.0),
        (LowerRight, pw - lw - 5.0, ph - lh - 5.0),
        (LowerLeft, 5.0, ph - lh - 5.0),
        (MiddleRight, pw - lw - 5.0, mid(ph, lh)),
        (MiddleLeft, 5.0, mid(ph, lh)),
    ];
    let covered = |x0: f64, y0: f64| {
        pts.iter()
            .filter(|p| p.0 >= x0 && p.0 <= x0 + lw && p.1 >= y0 && p.1 <= y0 + lh)
            .count()
    };
    let mut best = (UpperRight, usize::MAX);
    for (pos, x0, y0) in cands {
        let n = covered(x0, y0);
        if n < best.1 {
            best = (pos, n);
        }
    }
    best
}

/// The legend's size in pixels (13 px text, about 7.5 px a character, 16 px a line, the
/// sample line and the margins), None when there is no legend.
fn legend_size(c: &Chart) -> Option<(f64, f64)> {
    if !(c.curves.len() > 1 || c.curves.first().is_some_and(|k| !k.label.is_empty())) {
        return None;
    }
    let chars = c
        .curves
        .iter()
        .map(|k| k.label.chars().count() + if is_dry(k) { 16 } else { 0 })
        .max()
        .unwrap_or(0);
    Some((
        chars as f64 * 7.5 + 60.0,
        c.curves.len() as f64 * 16.0 + 25.0,
    ))
}

/// The panels of `c`: the curves in groups of [`PER_PANEL`], each with its title.
fn panels<'a>(c: &Chart<'a>) -> Vec<(String, &'a [Curve])> {
    if c.curves.len() <= PER_PANEL {
        return vec![(c.title.to_string(), c.curves)];
    }
    let n = c.curves.len().div_ceil(PER_PANEL);
    c.curves
        .chunks(PER_PANEL)
        .enumerate()
        .map(|(i, chunk)| {
            let from = i * PER_PANEL + 1;
            (
                format!(
                    "{} (panel {} of {n}: curves {from} to {} of {})",
                    c.title,
                    i + 1,
                    from + chunk.len() - 1,
                    c.curves.len()
                ),
                chunk,
            )
        })
        .collect()
}

fn is_dry(c: &Curve) -> bool {
    !c.points.iter().any(|p| p.0.is_finite() && p.1.is_finite())
}

/// The picture's size: a panel's height per panel.
fn size_for(c: &Chart) -> (u32, u32) {
    let n = c.curves.len().div_ceil(PER_PANEL).max(1) as u32;
    (SIZE.0, SIZE.1 * n)
}

/// What plotters could not draw, in its words.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct DrawError(String);

impl DrawError {
    /// A plotters error (of any backend) in its words.
    fn of(e: impl std::fmt::Display) -> Self {
        Self(e.to_string())
    }
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    c: &Chart,
    marked: &[bool],
) -> Result<(), DrawError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(DrawError::of)?;
    let ps = panels(c);
    let areas = root.split_evenly((ps.len(), 1));
    for (i, ((title, curves), area)) in ps.iter().zip(areas).enumerate() {
        let from = (i * PER_PANEL).min(marked.len());
        let to = (from + curves.len()).min(marked.len());
        draw_panel(
            &area,
            &Chart {
                title,
                curves,
                ..*c
            },
            &marked[from..to],
        )?;
    }
    root.present().map_err(DrawError::of)?;
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    c: &Chart,
    marked: &[bool],
) -> Result<(), DrawError>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = range(c.curves.iter().flat_map(|k| k.points.iter().map(|p| p.0)));
    let (y0, mut y1) = range(c.curves.iter().flat_map(|k| k.points.iter().map(|p| p.1)));
    let legend = legend_size(c);
    if let Some(l) = legend {
        // where the legend would cover the curves everywhere, make room for it above them
        // (the plotting area is about the picture less the label areas, margins and title)
        let (w, h) = root.dim_in_pixel();
        let plot = (w.saturating_sub(100), h.saturating_sub(100));
        if legend_position(c.curves, (x0, x1), (y0, y1), plot, l).1 > 0 {
            let free = (plot.1 as f64 - l.1 - 10.0).max(0.3 * plot.1 as f64);
            y1 += (l.1 + 10.0) / free * (y1 - y0);
        }
    }
    let mut chart = ChartBuilder::on(root)
        .caption(c.title, (FAMILY, 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(DrawError::of)?;
    chart
        .configure_mesh()
        .x_desc(c.x_label)
        .y_desc(c.y_label)
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()
        .map_err(DrawError::of)?;
    for (k, curve) in c.curves.iter().enumerate() {
        let color = colour(k);
        if is_dry(curve) {
            // nothing to draw, but the legend names it
            chart
                .draw_series(LineSeries::new(
                    Vec::<(f64, f64)>::new(),
                    color.stroke_width(2),
                ))
                .map_err(DrawError::of)?
                .label(format!("{} (dry: no fluid)", curve.label))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            continue;
        }
        if marked.get(k) == Some(&true) {
            // markers only: the points picked out of another curve (a load's peaks)
            let pts: Vec<(f64, f64)> = curve
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled())))
                .map_err(DrawError::of)?
                .label(curve.label.clone())
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
            continue;
        }
        // split at NaN: no fluid there, so no line through it
        let mut segs: Vec<Vec<(f64, f64)>> = vec![vec![]];
        for &p in &curve.points {
            if p.0.is_finite() && p.1.is_finite() {
                segs.last_mut().unwrap().push(p);
            } else if !segs.last().unwrap().is_empty() {
                segs.push(vec![]);
            }
        }
        let mut first = true;
        for seg in segs.into_iter().filter(|s| !s.is_empty()) {
            let ann = chart
                .draw_series(LineSeries::new(seg.clone(), color.stroke_width(2)))
                .map_err(DrawError::of)?;
            if first {
                ann.label(curve.label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
                first = false;
            }
            if c.markers {
                chart
                    .draw_series(seg.iter().map(|&p| Circle::new(p, 3, color.filled())))
                    .map_err(DrawError::of)?;
            }
        }
    }
    if let Some(legend) = legend {
        let (pos, _) = legend_position(
            c.curves,
            (x0, x1),
            (y0, y1),
            chart.plotting_area().dim_in_pixel(),
            legend,
        );
        chart
            .configure_series_labels()
            .position(pos)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font((FAMILY, 13))
            .draw()
            .map_err(DrawError::of)?;
    }
    Ok(())
}

/// Draws `chart` to `<stem>.png` and `<stem>.svg`, atomically; returns the two paths.
pub fn write(stem: &Path, chart: &Chart) -> Result<Vec<PathBuf>, PostError> {
    Ok(write_counted(stem, chart)?.files)
}

/// As [`write`], with the curves whose entry in `marked` is true drawn as markers only (no
/// line): points picked out of another curve, such as a load's peaks.
pub fn write_marked(
    stem: &Path,
    chart: &Chart,
    marked: &[bool],
) -> Result<Vec<PathBuf>, PostError> {
    Ok(write_styled(stem, chart, marked)?.files)
}

/// As [`write`], and says what it drew: every curve, in how many panels, which were dry.
pub fn write_counted(stem: &Path, chart: &Chart) -> Result<Drawn, PostError> {
    write_styled(stem, chart, &[])
}

fn write_styled(stem: &Path, chart: &Chart, marked: &[bool]) -> Result<Drawn, PostError> {
    register_font()?;
    let size = size_for(chart);
    // append (not with_extension: stems like `profiles_t1.000_u` hold dots)
    let with_ext = |e: &str| {
        let mut s = stem.as_os_str().to_owned();
        s.push(e);
        PathBuf::from(s)
    };
    let png = with_ext(".png");
    let svg = with_ext(".svg");
    let dir = stem.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|source| PostError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let plot_err = |p: &Path, m: DrawError| {
        PostError::msg(format!("{}: cannot draw the plot: {m}", p.display()))
    };
    // PNG: drawn to a temporary name in the same directory, then renamed.
    let name = png
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("plot.png");
    let tmp = dir.join(format!(".{name}.tmp.png"));
    let r = draw(
        BitMapBackend::new(&tmp, size).into_drawing_area(),
        chart,
        marked,
    );
    if let Err(m) = r {
        let _ = std::fs::remove_file(&tmp);
        return Err(plot_err(&png, m));
    }
    std::fs::rename(&tmp, &png).map_err(|source| PostError::Io {
        path: png.clone(),
        source,
    })?;
    let mut text = String::new();
    draw(
        SVGBackend::with_string(&mut text, size).into_drawing_area(),
        chart,
        marked,
    )
    .map_err(|m| plot_err(&svg, m))?;
    flume_core::fsio::write_string_atomic(&svg, &text).map_err(|source| PostError::Io {
        path: svg.clone(),
        source,
    })?;
    Ok(Drawn {
        files: vec![png, svg],
        curves: chart.curves.len(),
        panels: panels(chart).len(),
        dry: chart
            .curves
            .iter()
            .filter(|c| is_dry(c))
            .map(|c| c.label.clone())
            .collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_legend_goes_where_the_curves_are_not() {
        let curve = |pts: Vec<(f64, f64)>| Curve {
            label: "c".into(),
            points: pts,
        };
        let at = |c: &[Curve]| {
            format!(
                "{:?}",
                legend_position(c, (0.0, 1.0), (0.0, 1.0), (900, 500), (200.0, 80.0)).0
            )
        };
        // a line across the top: the legend goes below it
        assert_eq!(at(&[curve(vec![(0.0, 0.95), (1.0, 0.95)])]), "LowerRight");
        // a rising line from lower left to upper right: upper left
        assert_eq!(at(&[curve(vec![(0.0, 0.0), (1.0, 1.0)])]), "UpperLeft");
        // nothing in the way: upper right
        assert_eq!(at(&[curve(vec![(0.4, 0.5), (0.6, 0.5)])]), "UpperRight");
    }

    #[test]
    fn twelve_gauges_give_twelve_curves_in_two_panels() {
        let dir = tempfile::tempdir().unwrap();
        let curves: Vec<Curve> = (0..12)
            .map(|g| Curve {
                label: format!("gauge{g:02}"),
                points: if g == 7 {
                    vec![(0.0, f64::NAN), (1.0, f64::NAN)]
                } else {
                    (0..20)
                        .map(|i| (i as f64 * 0.1, (i as f64 * 0.3 + g as f64).sin()))
                        .collect()
                },
            })
            .collect();
        let d = write_counted(
            &dir.path().join("gauges_eta"),
            &Chart::time_series("gauges: eta against time", "eta [m]", &curves),
        )
        .unwrap();
        assert_eq!(d.curves, 12);
        assert_eq!(d.panels, 2);
        assert_eq!(d.dry, vec!["gauge07".to_string()]);
        // every gauge in a legend, the dry one marked; the panels say which curves they hold
        let svg = std::fs::read_to_string(&d.files[1]).unwrap();
        for g in 0..12 {
            // (the SVG writes each text on a line of its own)
            assert!(
                svg.contains(&format!("\ngauge{g:02}")),
                "gauge{g:02} missing"
            );
        }
        for want in [
            "gauge07 (dry: no fluid)",
            "panel 1 of 2: curves 1 to 10 of 12",
            "panel 2 of 2: curves 11 to 12 of 12",
        ] {
            assert!(svg.contains(want), "{want}: {svg}");
        }
        // ten or fewer: one panel, the title as given
        let d = write_counted(
            &dir.path().join("few"),
            &Chart {
                title: "few",
                x_label: "x",
                y_label: "y",
                curves: &curves[..10],
                markers: false,
            },
        )
        .unwrap();
        assert_eq!((d.curves, d.panels), (10, 1));
    }

    #[test]
    fn times_are_rounded_to_the_output_interval() {
        assert_eq!(time_digits(0.1), 2);
        assert_eq!(time_digits(0.05), 3);
        assert_eq!(time_digits(0.005), 4);
        assert_eq!(time_digits(1.0), 1);
        assert_eq!(fmt_time(0.600133824, time_digits(0.1)), "0.60");
        assert_eq!(
            series_digits(&[0.0, 0.100002, 0.2000131, 0.300001, 0.600133824]),
            2
        );
        assert_eq!(fmt_time(16.78, series_digits(&[16.7, 16.8])), "16.78");
    }

    #[test]
    fn draws_png_and_svg_with_the_bundled_font() {
        let dir = tempfile::tempdir().unwrap();
        let curves = vec![
            Curve {
                label: "x=1".into(),
                points: (0..50)
                    .map(|i| (i as f64 * 0.1, (i as f64 * 0.3).sin()))
                    .collect(),
            },
            Curve {
                label: "x=2".into(),
                points: vec![(0.0, 0.0), (1.0, f64::NAN), (2.0, 0.5), (3.0, 0.2)],
            },
        ];
        let files = write(
            &dir.path().join("plots/eta"),
            &Chart::time_series("eta at gauges", "eta [m]", &curves),
        )
        .unwrap();
        let png = std::fs::read(&files[0]).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let svg = std::fs::read_to_string(&files[1]).unwrap();
        assert!(svg.contains("<svg") && svg.contains("eta at gauges"));
        // nothing else left in the directory (no temporary files)
        assert_eq!(
            std::fs::read_dir(dir.path().join("plots")).unwrap().count(),
            2
        );
    }
}
