//! Incident and reflected irregular waves from three elevation gauges (Mansard & Funke 1980):
//! each gauge's record is Fourier transformed, and at every frequency of the analysis band the
//! three complex amplitudes `B_p` are fitted by least squares with a wave going +x and one going
//! -x, `B_p = Z_I e^{-i k x_p} + Z_R e^{+i k x_p}` (k from the linear dispersion relation at that
//! frequency; the forward transform's sign makes `e^{-ikx}` the +x wave). The incident and
//! reflected variance spectra are `|Z_I|^2` and `|Z_R|^2` (one-sided, as
//! [`crate::spectrum::welch`] scales them), and the reflection coefficient is
//! `Kr = sqrt(m0_R / m0_I)` over the band.
//!
//! Three gauges keep the fit determined at frequencies where one pair of them is a multiple of
//! half a wavelength apart; a frequency at which the fit is still ill-conditioned (the normal
//! matrix's determinant under [`MIN_DETERMINANT`] of its largest value, 9) is left out and
//! counted. Mansard & Funke recommend `x_12 = L_p / 10` and `L_p / 6 < x_13 < L_p / 3`,
//! `x_13 != L_p / 5, 3 L_p / 10`, L_p the wavelength at the peak.

use realfft::num_complex::Complex;
use realfft::RealFftPlanner;

/// The least determinant of the normal matrix, as a fraction of its largest (9), at which a
/// frequency is still fitted.
pub const MIN_DETERMINANT: f64 = 0.05;

/// The three-gauge split over a frequency band.
#[derive(Debug, Clone, PartialEq)]
pub struct IrregularReflection {
    /// The gauges' positions [m].
    pub x: [f64; 3],
    /// The band analysed [Hz].
    pub band: [f64; 2],
    /// Zeroth moment of the incident spectrum over the band [m^2].
    pub m0_incident: f64,
    /// Zeroth moment of the reflected spectrum over the band [m^2].
    pub m0_reflected: f64,
    /// Hm0 of the incident waves, 4 sqrt(m0_I) [m].
    pub hm0_incident: f64,
    /// Hm0 of the reflected waves [m].
    pub hm0_reflected: f64,
    /// Kr = sqrt(m0_R / m0_I) [-].
    pub kr: f64,
    /// Frequencies fitted, and those of the band left out as ill-conditioned.
    pub bins: (usize, usize),
}

/// Why three records cannot be split.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ThreeGaugeError {
    /// The records differ in length or are too short.
    #[error("the three gauge records need the same length, at least 16 samples (got {0:?})")]
    Lengths([usize; 3]),
    /// A record holds a dry sample (NaN).
    #[error("the gauge at x = {0} m has a dry sample (no fluid) in the window")]
    Dry(f64),
    /// No frequency of the band could be fitted.
    #[error("no frequency in the band [{0}, {1}] Hz can be fitted (the band is outside the record's resolution, or every frequency in it is ill-conditioned for these gauge spacings)")]
    NothingFitted(f64, f64),
    /// The incident spectrum is empty.
    #[error("the incident spectrum over the band is zero")]
    NoIncident,
}

/// Splits the records `eta` (uniform step `dt`, same length, starting together) of gauges at
/// `x` into incident and reflected spectra over the band `[f_lo, f_hi]`, for still-water depth
/// `depth` and gravity `g`.
pub fn three_gauge(
    x: [f64; 3],
    eta: [&[f64]; 3],
    dt: f64,
    depth: f64,
    g: f64,
    band: [f64; 2],
) -> Result<IrregularReflection, ThreeGaugeError> {
    let n = eta[0].len();
    let lens = eta.map(<[f64]>::len);
    if lens.iter().any(|&l| l != n) || n < 16 {
        return Err(ThreeGaugeError::Lengths(lens));
    }
    for (p, e) in eta.iter().enumerate() {
        if e.iter().any(|v| !v.is_finite()) {
            return Err(ThreeGaugeError::Dry(x[p]));
        }
    }
    let spectra = eta.map(transform);
    let df = 1.0 / (n as f64 * dt);
    // one-sided variance density scale of |X|^2 (as in welch, without a window)
    let scale = 2.0 * dt / n as f64;
    let (mut mi, mut mr, mut fitted, mut left) = (0.0, 0.0, 0, 0);
    let [s0, s1, s2] = &spectra;
    for (bin, ((&b0, &b1), &b2)) in s0.iter().zip(s1).zip(s2).enumerate().skip(1) {
        let f = bin as f64 * df;
        if f < band[0] || f > band[1] {
            continue;
        }
        let k = flume_core::waves::wavenumber(2.0 * std::f64::consts::PI * f, depth, g);
        let b = [b0, b1, b2];
        match fit(x, b, k) {
            Some((zi, zr)) => {
                mi += zi.norm_sqr() * scale * df;
                mr += zr.norm_sqr() * scale * df;
                fitted += 1;
            }
            None => left += 1,
        }
    }
    if fitted == 0 {
        return Err(ThreeGaugeError::NothingFitted(band[0], band[1]));
    }
    if mi <= 0.0 {
        return Err(ThreeGaugeError::NoIncident);
    }
    Ok(IrregularReflection {
        x,
        band,
        m0_incident: mi,
        m0_reflected: mr,
        hm0_incident: 4.0 * mi.sqrt(),
        hm0_reflected: 4.0 * mr.sqrt(),
        kr: (mr / mi).sqrt(),
        bins: (fitted, left),
    })
}

/// The forward real FFT of `e` less its mean.
fn transform(e: &[f64]) -> Vec<Complex<f64>> {
    let n = e.len();
    let mean = e.iter().sum::<f64>() / n as f64;
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut input: Vec<f64> = e.iter().map(|v| v - mean).collect();
    let mut out = fft.make_output_vec();
    // lengths match by construction, so the transform cannot fail
    fft.process(&mut input, &mut out)
        .expect("FFT buffers sized by the planner");
    out
}

/// The least-squares (Z_I, Z_R) of `B_p = Z_I e^{-ikx_p} + Z_R e^{ikx_p}`; None where the
/// normal matrix is ill-conditioned.
fn fit(x: [f64; 3], b: [Complex<f64>; 3], k: f64) -> Option<(Complex<f64>, Complex<f64>)> {
    // x relative to the first gauge keeps the phases small
    let e = |p: usize, s: f64| Complex::from_polar(1.0, s * k * (x[p] - x[0]));
    let s2: Complex<f64> = (0..3).map(|p| e(p, 2.0)).sum();
    let det = 9.0 - s2.norm_sqr();
    if det < MIN_DETERMINANT * 9.0 {
        return None;
    }
    // A^H b: rows conj(e^{-ikx}) = e^{ikx}, conj(e^{ikx}) = e^{-ikx}
    let ri: Complex<f64> = (0..3).map(|p| e(p, 1.0) * b[p]).sum();
    let rr: Complex<f64> = (0..3).map(|p| e(p, -1.0) * b[p]).sum();
    // normal matrix [[3, s2], [conj(s2), 3]]: A^H A with A = [e^{-ikx}, e^{ikx}]
    let zi = (ri * 3.0 - s2 * rr) / det;
    let zr = (rr * 3.0 - s2.conj() * ri) / det;
    Some((zi, zr))
}

#[cfg(test)]
mod tests {
    use super::*;
    use flume_core::wavegen::{discretise, Jonswap, Spacing};
    use std::f64::consts::PI;

    /// A JONSWAP sea (Hs 0.1 m, Tp 1.31 s, d 1.4 m) with a reflected copy of 30 % of its
    /// amplitude (random phases of its own), sampled every 0.05 s for 400 s at gauges 0.26 and
    /// 0.7 m apart (L_p / 10 and L_p / 3.8): Kr within 0.02 of 0.3 and the incident Hm0 within
    /// 3 % of the incident sea's.
    #[test]
    fn splits_a_jonswap_sea_and_its_reflection() {
        let (d, g) = (1.4, 9.81);
        let sea = Jonswap::new(0.1, 1.31, 3.3).unwrap();
        let inc = discretise(&sea, 0.3, 2.5, 200, Spacing::EqualFrequency, 7).unwrap();
        let refl = discretise(&sea, 0.3, 2.5, 200, Spacing::EqualFrequency, 8).unwrap();
        let x = [4.0, 4.26, 4.7];
        let dt = 0.05;
        let n = 8000;
        let rec = |xg: f64| -> Vec<f64> {
            (0..n)
                .map(|i| {
                    let t = i as f64 * dt;
                    let mut v = 0.0;
                    for (a, r) in inc.iter().zip(&refl) {
                        let w = 2.0 * PI * a.f;
                        let k = flume_core::waves::wavenumber(w, d, g);
                        v += a.amplitude * (k * xg - w * t + a.phase).cos();
                        v += 0.3 * r.amplitude * (-k * xg - w * t + r.phase).cos();
                    }
                    v
                })
                .collect()
        };
        let recs = x.map(rec);
        let r = three_gauge(x, [&recs[0], &recs[1], &recs[2]], dt, d, g, [0.3, 2.5]).unwrap();
        let m0: f64 = inc.iter().map(|c| 0.5 * c.amplitude * c.amplitude).sum();
        let hm0 = 4.0 * m0.sqrt();
        assert!((r.kr - 0.3).abs() < 0.02, "Kr {}", r.kr);
        assert!(
            (r.hm0_incident / hm0 - 1.0).abs() < 0.03,
            "Hm0_I {} vs {hm0}",
            r.hm0_incident
        );
        assert!(r.bins.0 > 100, "{:?}", r.bins);
        // a purely progressive sea has (almost) no reflection
        let prog = |xg: f64| -> Vec<f64> {
            (0..n)
                .map(|i| {
                    let t = i as f64 * dt;
                    inc.iter()
                        .map(|a| {
                            let w = 2.0 * PI * a.f;
                            let k = flume_core::waves::wavenumber(w, d, g);
                            a.amplitude * (k * xg - w * t + a.phase).cos()
                        })
                        .sum()
                })
                .collect()
        };
        let p = x.map(prog);
        let q = three_gauge(x, [&p[0], &p[1], &p[2]], dt, d, g, [0.3, 2.5]).unwrap();
        assert!(q.kr < 0.03, "Kr {} of a progressive sea", q.kr);
    }

    #[test]
    fn bad_records_are_refused() {
        let a = vec![0.0; 100];
        let b = vec![0.0; 99];
        let e = three_gauge([0.0, 0.1, 0.3], [&a, &b, &a], 0.05, 1.0, 9.81, [0.2, 2.0]);
        assert!(matches!(e, Err(ThreeGaugeError::Lengths(_))), "{e:?}");
        let mut c = a.clone();
        c[10] = f64::NAN;
        let e = three_gauge([0.0, 0.1, 0.3], [&a, &a, &c], 0.05, 1.0, 9.81, [0.2, 2.0]);
        assert!(
            matches!(e, Err(ThreeGaugeError::Dry(x)) if x == 0.3),
            "{e:?}"
        );
        let e = three_gauge([0.0, 0.1, 0.3], [&a, &a, &a], 0.05, 1.0, 9.81, [20.0, 30.0]);
        assert!(
            matches!(e, Err(ThreeGaugeError::NothingFitted(..))),
            "{e:?}"
        );
        let e = three_gauge([0.0, 0.1, 0.3], [&a, &a, &a], 0.05, 1.0, 9.81, [0.2, 2.0]);
        assert!(matches!(e, Err(ThreeGaugeError::NoIncident)), "{e:?}");
    }
}
