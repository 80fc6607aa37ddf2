//! Blow-up detection after a step: non-finite values, fluid removed en masse or in all, dt
//! held at its floor; and the message that names the particles involved.

use super::{BlowUpLimits, LoopState, MIN_MASS_REMOVAL};
use crate::step::backend::{Backend, HostParticles, RemovalReason, Removed, Selection};
use crate::step::params::SimParams;
use flume_core::layout::CaseDir;
use std::fmt::Write as _;

/// A blow-up found after a step.
pub(super) struct BlowUpFound {
    pub(super) why: String,
    /// Particles to name, with the quantity.
    pub(super) suspects: Vec<(u32, &'static str)>,
}

/// The host copies the diagnosis downloads into, kept between steps.
#[derive(Default)]
pub(super) struct Scratch {
    /// The state at the step's start (where the backend keeps it).
    pub(super) good: HostParticles,
    /// The state after the step.
    pub(super) diag: HostParticles,
    /// The fluid after the step.
    pub(super) fluid: HostParticles,
    bad_ids: Vec<u32>,
}

/// What one step did, as the checks need it.
pub(super) struct StepReport<'a> {
    /// The backend saw a non-finite value.
    pub(super) blow_up: bool,
    /// The particles removed in the step.
    pub(super) removed: &'a [Removed],
    /// Fluid particles before the step.
    pub(super) fluid_before: usize,
}

/// Checks one step against the limits; `None` when the run goes on.
pub(super) fn diagnose(
    backend: &mut dyn Backend,
    step: &StepReport<'_>,
    st: &LoopState,
    lim: &BlowUpLimits,
    params: &SimParams,
    dir: &CaseDir,
    scratch: &mut Scratch,
) -> Option<BlowUpFound> {
    let removed = step.removed;
    if step.blow_up {
        Some(non_finite(backend, removed, scratch))
    } else if lim.removed_step > 0.0
        && removed.len() >= MIN_MASS_REMOVAL
        && removed.len() as f64 > lim.removed_step * step.fluid_before as f64
    {
        let dens = removed
            .iter()
            .filter(|r| r.reason == RemovalReason::Density)
            .count();
        Some(BlowUpFound {
            why: format!(
                "{} fluid particles removed in one step ({} with density outside [{}, {}] kg/m^3, {} out of the domain), more than run.blowup_removed_step = {} of the fluid",
                removed.len(),
                dens,
                params.rho_min,
                params.rho_max,
                removed.len() - dens,
                lim.removed_step
            ),
            suspects: named_removals(removed),
        })
    } else if lim.removed_total > 0.0
        && st.removed as f64 > lim.removed_total * st.fluid_initial.max(1) as f64
    {
        Some(BlowUpFound {
            why: format!(
                "{} of {} fluid particles have escaped or been removed, more than run.blowup_removed_total = {} (see {})",
                st.removed,
                st.fluid_initial,
                lim.removed_total,
                dir.removed_log().display()
            ),
            suspects: named_removals(removed),
        })
    } else if lim.dt_floor_steps > 0 && st.floor_run >= lim.dt_floor_steps {
        Some(dt_at_floor(backend, st, params, &mut scratch.fluid))
    } else {
        None
    }
}

/// The removed particles with why each was removed.
fn named_removals(removed: &[Removed]) -> Vec<(u32, &'static str)> {
    removed.iter().map(|r| (r.id, r.reason.as_str())).collect()
}

/// NaN or infinity in the state or the rates: names the particles that carry it and, since the
/// NaN spreads from a particle that was extreme at the step's start (or was removed in this
/// step), those too, ahead of the rest.
fn non_finite(
    backend: &mut dyn Backend,
    removed: &[Removed],
    scratch: &mut Scratch,
) -> BlowUpFound {
    scratch.bad_ids.clear();
    backend.download(Selection::All, &mut scratch.diag);
    let mut suspects: Vec<(u32, &'static str)> = Vec::new();
    let s = &scratch.diag.set;
    for i in 0..s.len() {
        let what = if !(s.pos[i][0].is_finite() && s.pos[i][1].is_finite()) {
            "position not finite"
        } else if !(s.vel[i][0].is_finite() && s.vel[i][1].is_finite()) {
            "velocity not finite"
        } else if !s.rho[i].is_finite() {
            "density not finite"
        } else {
            continue;
        };
        suspects.push((s.id[i], what));
    }
    for r in removed {
        if !(r.pos[0].is_finite() && r.pos[1].is_finite() && r.rho.is_finite()) {
            suspects.push((r.id, "position or density not finite (removed)"));
        }
    }
    backend.nonfinite_rates(&mut scratch.bad_ids);
    for &id in &scratch.bad_ids {
        if !suspects.iter().any(|s| s.0 == id) {
            suspects.push((id, "acceleration or density rate not finite"));
        }
    }
    let n_bad = suspects.len();
    suspects.truncate(3);
    for r in removed.iter().take(3) {
        if !suspects.iter().any(|s| s.0 == r.id) {
            suspects.push((r.id, r.reason.as_str()));
        }
    }
    if backend.download_last_good(&mut scratch.good) {
        let s = &scratch.good.set;
        let speed = |i: usize| (s.vel[i][0] as f64).hypot(s.vel[i][1] as f64);
        if let Some(i) = (0..s.len()).max_by(|&a, &b| speed(a).total_cmp(&speed(b))) {
            if !suspects.iter().any(|x| x.0 == s.id[i]) {
                suspects.push((s.id[i], "the fastest particle at the step's start"));
            }
        }
    }
    BlowUpFound {
        why: if backend.fluid_count() == 0 {
            "no fluid particle is left".into()
        } else {
            format!("NaN or infinite values in the forces or the state of {n_bad} particles")
        },
        suspects,
    }
}

/// dt held at its floor: names the fastest fluid particles.
fn dt_at_floor(
    backend: &mut dyn Backend,
    st: &LoopState,
    params: &SimParams,
    fluid: &mut HostParticles,
) -> BlowUpFound {
    backend.download(Selection::Fluid, fluid);
    let s = &fluid.set;
    let mut fast: Vec<usize> = (0..s.len()).collect();
    let speed = |i: usize| (s.vel[i][0] as f64).hypot(s.vel[i][1] as f64);
    fast.sort_by(|&a, &b| speed(b).total_cmp(&speed(a)));
    BlowUpFound {
        why: format!(
            "dt has been at the floor dt_min = {:.3e} s for {} consecutive steps (run.blowup_dt_floor_steps); the fastest fluid particles are named",
            params.dt_min, st.floor_run
        ),
        suspects: fast
            .into_iter()
            .take(5)
            .map(|i| (s.id[i], "fastest"))
            .collect(),
    }
}

/// The suspects with their state now and at the step's start (at most 8).
pub(super) fn fmt_particles(
    suspects: &[(u32, &'static str)],
    good: Option<&HostParticles>,
    now: &HostParticles,
    removed: &[Removed],
) -> String {
    let mut out = String::new();
    let total = suspects.len();
    for (id, what) in suspects.iter().take(8) {
        let find = |h: &HostParticles| {
            h.set
                .id
                .iter()
                .position(|x| x == id)
                .map(|i| (h.set.pos[i], Some(h.set.vel[i]), h.set.rho[i] as f64))
        };
        let at = good.and_then(find);
        let cur = find(now).or_else(|| {
            removed
                .iter()
                .find(|r| r.id == *id)
                .map(|r| (r.pos, None, r.rho))
        });
        let _ = write!(out, "\n  particle {id}: {what}");
        if let Some((p, v, r)) = cur {
            let v = v
                .map(|v| format!(", v = ({:.3e}, {:.3e}) m/s", v[0], v[1]))
                .unwrap_or_default();
            let _ = write!(
                out,
                " (now x = {:.4}, z = {:.4} m{v}, rho = {:.3} kg/m^3)",
                p[0], p[1], r
            );
        }
        if let Some((p, v, r)) = at {
            let v = v.unwrap_or([f32::NAN; 2]);
            let _ = write!(
                out,
                "; at the step's start x = {:.4}, z = {:.4} m, |v| = {:.3e} m/s, rho = {:.3} kg/m^3",
                p[0],
                p[1],
                (v[0] as f64).hypot(v[1] as f64),
                r
            );
        }
    }
    if total > 8 {
        let _ = write!(out, "\n  ... and {} more", total - 8);
    }
    out
}
