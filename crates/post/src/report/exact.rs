//! The exact steady wave sampled like the SPH profiles and bed lines.

use super::*;

/// Samples the exact wave (crest at x = `xc`, pointing along +x) like the SPH profiles.
pub(super) fn exact_profile(
    w: &StreamWave,
    label: &str,
    x_phase: f64,
    x: f64,
    z: &[f64],
    rho: f64,
) -> Profile {
    let zs = w.surface(x_phase);
    let mut p = Profile {
        label: label.into(),
        x,
        z: z.to_vec(),
        surface: zs,
        ..Default::default()
    };
    for &zz in z {
        if zz <= zs + 1e-12 {
            let (u, v) = w.velocity(x_phase, zz);
            p.flow.u.push(u);
            p.flow.v.push(v);
            p.flow.p.push(w.pressure(x_phase, zz, rho));
        } else {
            p.flow.u.push(f64::NAN);
            p.flow.v.push(f64::NAN);
            p.flow.p.push(f64::NAN);
        }
    }
    p
}

pub(super) fn exact_bed(
    w: &StreamWave,
    label: &str,
    x: &[f64],
    x_crest: f64,
    z: f64,
    rho: f64,
) -> BedLine {
    let mut b = BedLine {
        label: label.into(),
        z,
        x: x.to_vec(),
        ..Default::default()
    };
    for &xx in x {
        let (u, v) = w.velocity(xx - x_crest, z);
        b.flow.u.push(u);
        b.flow.v.push(v);
        b.flow.p.push(w.pressure(xx - x_crest, z, rho));
    }
    b
}

/// The exact wave sampled as the report samples SPH: a profile under its crest (x = 0) and
/// its trough (L/2) with `n` points from `z0` to the surface, a bed line at `z0` from the
/// crest to the trough with `nb` points.
pub fn exact_field(w: &StreamWave, z0: f64, n: usize, nb: usize, rho: f64) -> Field {
    let l = w.wavelength();
    let zc = crate::probes::spaced(z0, w.surface(0.0), Some(n), None);
    let zt = crate::probes::spaced(z0, w.surface(0.5 * l), Some(n), None);
    let xb = crate::probes::spaced(0.0, 0.5 * l, Some(nb), None);
    Field {
        crests: vec![exact_profile(w, "crest", 0.0, 0.0, &zc, rho)],
        troughs: vec![exact_profile(w, "trough", 0.5 * l, 0.5 * l, &zt, rho)],
        beds: vec![exact_bed(w, "crest-trough", &xb, 0.0, z0, rho)],
    }
}

/// RMS of a - b over the samples with z at least `support` below `surface` (nearer it the
/// surface truncates the kernel and the Shepard sums read the particles below).
pub(super) fn rms_diff(a: &[f64], b: &[f64], z: &[f64], surface: f64, support: f64) -> f64 {
    let d: Vec<f64> = a
        .iter()
        .zip(b)
        .zip(z)
        .filter(|(_, z)| **z <= surface - support)
        .map(|((x, y), _)| x - y)
        .collect();
    checks::rms(&d)
}
