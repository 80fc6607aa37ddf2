//! Plots (PNG and SVG) with plotters: time series at gauges and profiles along lines, so a user
//! can look rather than read. The font is bundled (DejaVu Sans, `assets/`) and registered at
//! start, so nothing depends on the system's fonts. Files are written atomically.

use crate::PostError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";
const SIZE: (u32, u32) = (1000, 600);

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
        .map(|k| k.label.chars().count())
        .max()
        .unwrap_or(0);
    Some((
        chars as f64 * 7.5 + 60.0,
        c.curves.len() as f64 * 16.0 + 25.0,
    ))
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, c: &Chart) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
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
    let mut chart = ChartBuilder::on(&root)
        .caption(c.title, (FAMILY, 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(c.x_label)
        .y_desc(c.y_label)
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()
        .map_err(|e| e.to_string())?;
    for (k, curve) in c.curves.iter().enumerate() {
        let color = colour(k);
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
                .map_err(|e| e.to_string())?;
            if first {
                ann.label(curve.label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
                first = false;
            }
            if c.markers {
                chart
                    .draw_series(seg.iter().map(|&p| Circle::new(p, 3, color.filled())))
                    .map_err(|e| e.to_string())?;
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
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

/// Draws `chart` to `<stem>.png` and `<stem>.svg`, atomically; returns the two paths.
pub fn write(stem: &Path, chart: &Chart) -> Result<Vec<PathBuf>, PostError> {
    register_font()?;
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
    let plot_err =
        |p: &Path, m: String| PostError::msg(format!("{}: cannot draw the plot: {m}", p.display()));
    // PNG: drawn to a temporary name in the same directory, then renamed.
    let name = png
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("plot.png");
    let tmp = dir.join(format!(".{name}.tmp.png"));
    let r = draw(BitMapBackend::new(&tmp, SIZE).into_drawing_area(), chart);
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
        SVGBackend::with_string(&mut text, SIZE).into_drawing_area(),
        chart,
    )
    .map_err(|m| plot_err(&svg, m))?;
    flume_core::fsio::write_string_atomic(&svg, &text).map_err(|source| PostError::Io {
        path: svg.clone(),
        source,
    })?;
    Ok(vec![png, svg])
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
            &Chart {
                title: "eta at gauges",
                x_label: "time [s]",
                y_label: "eta [m]",
                curves: &curves,
                markers: false,
            },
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
