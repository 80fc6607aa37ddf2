//! The CPU backend: f64 positions and densities, f32 velocities and hot-loop arithmetic, a
//! cell list sorted once per step, one fused interaction pass per half step, parallel
//! over particles with rayon. Nothing is allocated in the step loop: every buffer is sized once
//! and reused (a removal only shortens them).

pub use crate::equations::Particle;
pub use crate::equations::{integration as integrate, interaction as interact, neighbours};

use crate::equations::floating::{self, RigidBody};
use crate::equations::integration::{Update, ALIVE, BAD_DENSITY, OUT_OF_DOMAIN};
use crate::equations::interaction::{Consts, Hot, PassStats};
use crate::equations::neighbours::CellList;
use crate::motion::{PaddleKinematics, PaddleState};
use crate::step::backend::{
    Backend, HostParticles, Load, LoadBody, PhaseTimes, RemovalReason, Removed, Selection,
    StageStats, StateError, StepStats,
};
use crate::step::input::{check_normals, check_particles};
use crate::step::params::SimParams;
use crate::step::Grid;
use flume_core::case::BoundaryCondition;
use flume_core::eos::tait_pressure;
use flume_core::particles::{Kind, ParticleSet};
use rayon::prelude::*;
use std::time::Instant;

/// Errors building the CPU backend: its input cannot be stepped.
pub type CpuError = crate::step::input::InputError;

/// The CPU backend.
pub struct CpuBackend {
    params: SimParams,
    consts: Consts,
    cells: CellList,
    parts: Vec<Particle>,
    scratch: Vec<Particle>,
    hot: Hot,
    ace: Vec<[f32; 2]>,
    drho: Vec<f32>,
    /// Shifting sums of the corrector's pass (sorted order; unused without shifting).
    shift: Vec<interact::ShiftSums>,
    removed: Vec<Removed>,
    fluid: usize,
    times: PhaseTimes,
    /// mDBC state (None with DBC).
    mdbc: Option<Mdbc>,
    /// The floating bodies (docs/physics.md §6.7), their state in f64.
    floating: Vec<RigidBody>,
    /// The hot data and cell list hold an interaction pass's inputs (a step or
    /// [`CpuBackend::compute_rates`] ran since the state was set).
    prepared: bool,
    /// The settling's relaxation rate [1/s] (docs/physics.md §5.4; 0 outside the settling).
    settle_rate: f32,
}

/// The mDBC state of the CPU backend.
struct Mdbc {
    /// Interface vector of each particle, indexed by id (zero for fluid).
    normals: Vec<[f32; 2]>,
    /// The boundary densities of the last mDBC pass, sorted order.
    rho: Vec<f64>,
    /// The kernel in f64.
    kernel: flume_core::kernel::Wendland<f64>,
    /// The paddle's velocity and acceleration at the state's time.
    paddle: PaddleKinematics,
}

impl CpuBackend {
    /// Uploads `set`: moving particles are taken at their rest positions and placed at
    /// `rest + paddle.displacement` with the paddle's velocity; fixed ones at rest. Fluid
    /// particles already outside the domain or the density bounds are removed (and recorded).
    pub fn new(
        set: &ParticleSet,
        params: SimParams,
        paddle: PaddleKinematics,
    ) -> Result<Self, CpuError> {
        Self::with_normals(set, None, params, paddle)
    }

    /// As [`CpuBackend::new`], with the boundary normals of `set` (gencase's `Normal` array,
    /// in `set`'s order), which `boundary: mdbc` needs.
    pub fn with_normals(
        set: &ParticleSet,
        normals: Option<&[[f32; 2]]>,
        params: SimParams,
        paddle: PaddleKinematics,
    ) -> Result<Self, CpuError> {
        check_normals(set, normals, params.boundary)?;
        check_particles(set)?;
        let mdbc = match (params.boundary, normals) {
            (BoundaryCondition::Mdbc, Some(nv)) => {
                let top = set.id.iter().copied().max().unwrap_or(0) as usize;
                let mut by_id = vec![[0.0f32; 2]; top + 1];
                for (i, &id) in set.id.iter().enumerate() {
                    by_id[id as usize] = nv[i];
                }
                Some(Mdbc {
                    normals: by_id,
                    rho: vec![0.0; set.len()],
                    kernel: flume_core::kernel::Wendland::new(params.h),
                    paddle,
                })
            }
            _ => None,
        };
        let n = set.len();
        let mut parts = Vec::with_capacity(n);
        for i in 0..n {
            let (pos, rho) = (set.pos[i], set.rho[i] as f64);
            let kind = set.kind[i];
            let (p, v) = match kind {
                Kind::Fluid => (pos, set.vel[i]),
                Kind::Fixed => (pos, [0.0; 2]),
                Kind::Moving => {
                    crate::equations::integration::paddle_place(pos, &paddle, params.flap_hinge)
                }
            };
            parts.push(Particle {
                pos: p,
                pos_pre: p,
                rest: pos,
                rho,
                rho_pre: rho,
                vel: v,
                vel_pre: v,
                id: set.id[i],
                kind,
                removed: ALIVE,
            });
        }
        let grid = Grid::new(&params);
        let cells = CellList::on(&grid);
        let mut this = Self {
            params,
            consts: Consts::new(&params, &grid),
            cells,
            scratch: parts.clone(),
            parts,
            hot: Hot {
                off: vec![[0.0; 2]; n],
                vel: vec![[0.0; 2]; n],
                rho: vec![[0.0; 2]; n],
                press: vec![0.0; n],
                key: vec![0; n],
                lanes: Default::default(),
            },
            ace: vec![[0.0; 2]; n],
            drho: vec![0.0; n],
            shift: vec![[0.0; 3]; n],
            removed: Vec::new(),
            fluid: 0,
            times: PhaseTimes::default(),
            mdbc,
            floating: Vec::new(),
            prepared: false,
            settle_rate: 0.0,
        };
        let d = params.domain;
        for p in this.parts.iter_mut().filter(|p| p.kind == Kind::Fluid) {
            let inside = p.pos[0] >= d.min[0]
                && p.pos[0] <= d.max[0]
                && p.pos[1] >= d.min[1]
                && p.pos[1] <= d.max[1];
            if !inside {
                p.removed = OUT_OF_DOMAIN;
            } else if !(p.rho >= params.rho_min && p.rho <= params.rho_max) {
                p.removed = BAD_DENSITY;
            }
        }
        this.record_removed();
        this.fluid = this
            .parts
            .iter()
            .filter(|p| p.kind == Kind::Fluid && p.removed == ALIVE)
            .count();
        Ok(this)
    }

    /// Records the particles marked removed (they are dropped at the next sort).
    fn record_removed(&mut self) -> usize {
        let before = self.removed.len();
        for p in self.parts.iter().filter(|p| p.removed != ALIVE) {
            self.removed.push(Removed {
                id: p.id,
                pos: p.pos,
                rho: p.rho,
                reason: if p.removed == OUT_OF_DOMAIN {
                    RemovalReason::OutOfDomain
                } else {
                    RemovalReason::Density
                },
            });
        }
        self.removed.len() - before
    }

    /// Refreshes the hot arrays from the particles at the half step, keeping the cell list of
    /// the step's start (offsets are taken from each particle's recorded cell, so relative
    /// vectors stay exact). A pair can only be missed if it was beyond 2h at the step's start
    /// and is within 2h by less than the two particles' half-step motion: its kernel gradient,
    /// proportional to (1 - q/2)^3, is then below (v dt / 4h)^3, about 1e-8 of its peak, so the
    /// second sort DualSPHysics does is skipped.
    fn refresh_hot(&mut self) {
        let t0 = Instant::now();
        let hot = &mut self.hot;
        let (cells, parts, p) = (&self.cells, &self.parts, &self.params);
        hot.off
            .par_iter_mut()
            .zip(hot.vel.par_iter_mut())
            .zip(hot.rho.par_iter_mut())
            .zip(hot.press.par_iter_mut())
            .zip(hot.key.par_iter())
            .enumerate()
            .with_min_len(2048)
            .for_each(|(s, ((((off, vel), rho), press), key))| {
                let q = &parts[s];
                let c = (*key >> 1) as usize;
                let o = cells.cell_origin(c % cells.nx, c / cells.nx);
                *off = [(q.pos[0] - o[0]) as f32, (q.pos[1] - o[1]) as f32];
                *vel = q.vel;
                *rho = [q.rho as f32, (1.0 / q.rho) as f32];
                *press = tait_pressure(q.rho, p.rho0, p.b, p.gamma) as f32;
            });
        self.times.neighbours += t0.elapsed();
    }

    /// Bins and reorders the particles by cell (dropping removed ones) and fills the hot
    /// arrays.
    fn sort_and_prepare(&mut self) {
        let t0 = Instant::now();
        let parts = &self.parts;
        let n = parts.len();
        let kept = self.cells.sort(n, |i| {
            (
                parts[i].pos,
                parts[i].kind == Kind::Fluid,
                parts[i].removed != ALIVE,
            )
        });
        let perm = self.cells.perm();
        self.scratch.resize(n, parts[0]);
        self.scratch[..kept]
            .par_iter_mut()
            .zip(perm[..kept].par_iter())
            .with_min_len(2048)
            .for_each(|(d, &i)| *d = parts[i as usize]);
        std::mem::swap(&mut self.parts, &mut self.scratch);
        self.parts.truncate(kept);
        let hot = &mut self.hot;
        hot.rho.truncate(kept);
        hot.press.truncate(kept);
        hot.off.truncate(kept);
        hot.vel.truncate(kept);
        hot.key.truncate(kept);
        let cells = &self.cells;
        hot.key
            .par_iter_mut()
            .enumerate()
            .with_min_len(2048)
            .for_each(|(s, key)| *key = cells.key_of(perm[s] as usize));
        self.ace.truncate(kept);
        self.drho.truncate(kept);
        self.shift.truncate(kept);
        self.times.neighbours += t0.elapsed();
        // the offsets, velocities, densities and pressures from the sorted records
        self.refresh_hot();
    }

    /// mDBC (no-op with DBC): boundary densities and velocities from their ghost nodes, the
    /// paddle moving as `paddle` says, before an interaction pass (see
    /// [`crate::equations::mdbc::cpu_pass`]).
    fn apply_mdbc(&mut self, paddle: PaddleKinematics) {
        let Some(m) = self.mdbc.as_mut() else { return };
        let t0 = Instant::now();
        m.paddle = paddle;
        crate::equations::mdbc::cpu_pass(
            &self.cells,
            &mut self.hot,
            &mut self.parts,
            &mut m.rho,
            &m.normals,
            &self.params,
            &m.kernel,
            paddle,
            &self.floating,
        );
        self.times.interaction += t0.elapsed();
    }

    /// mDBC after the corrector: the boundary densities are those of the last ghost-node pass,
    /// (at the half step, clamped to rho0 there), not the DBC continuity update the integrator
    /// applied.
    fn restore_mdbc_rho(&mut self) {
        let Some(m) = self.mdbc.as_ref() else { return };
        self.parts
            .par_iter_mut()
            .zip(m.rho.par_iter())
            .with_min_len(2048)
            .for_each(|(q, &r)| {
                if q.kind != Kind::Fluid {
                    q.rho = r;
                }
            });
    }

    /// One interaction pass; with `sums` (the corrector's, when shifting) also the shifting sums;
    /// `matrices`: the kernel gradient correction's, afresh or the step's first pass's.
    fn interact(&mut self, sums: bool, matrices: interact::Matrices) -> PassStats {
        let t0 = Instant::now();
        let st = interact::interact(
            &self.cells,
            &mut self.hot,
            &self.consts,
            interact::Rates {
                ace: &mut self.ace,
                drho: &mut self.drho,
                shift: &mut self.shift,
            },
            sums,
            matrices,
        );
        self.times.interaction += t0.elapsed();
        st
    }

    /// The floating bodies' predictor (`predictor`) or corrector from the loads of the pass
    /// just run (its inputs: the particles in sorted order at the pass's time, each body's
    /// moment about its centre then).
    fn move_floating(&mut self, dt: f64, predictor: bool) {
        if self.floating.is_empty() {
            return;
        }
        let at: Vec<LoadBody> = self.floating.iter().map(RigidBody::load_body).collect();
        let parts = &self.parts;
        let loads = crate::equations::loads::body_loads(
            &self.cells,
            &self.hot,
            &self.consts,
            |i| parts[i].id,
            |i| parts[i].pos,
            &at,
        );
        let g = self.params.g;
        for (b, l) in self.floating.iter_mut().zip(&loads) {
            if predictor {
                b.predictor(l, g, dt);
            } else {
                b.corrector(l, g, dt);
            }
        }
    }

    /// The particles (for tests).
    pub fn particles(&self) -> &[Particle] {
        &self.parts
    }

    /// The rates of the last pass, in the order of [`CpuBackend::particles`] (for tests).
    pub fn rates(&self) -> (&[[f32; 2]], &[f32]) {
        (&self.ace, &self.drho)
    }

    /// Sorts and runs one interaction pass at the current state without stepping (for tests).
    pub fn compute_rates(&mut self) -> StageStats {
        self.prepared = true;
        self.sort_and_prepare();
        if let Some(k) = self.mdbc.as_ref().map(|m| m.paddle) {
            self.apply_mdbc(k);
        }
        let st = self.interact(self.consts.shift_a != 0.0, interact::Matrices::New);
        stage(&st)
    }
}

fn stage(s: &PassStats) -> StageStats {
    StageStats {
        ace_max: (s.ace2_max as f64).sqrt(),
        vel_max: (s.vel2_max as f64).sqrt(),
        visc_max: s.visc_max as f64,
    }
}

impl Backend for CpuBackend {
    fn name(&self) -> &'static str {
        "cpu"
    }

    fn export_state(&mut self) -> Result<crate::step::backend::SimState, StateError> {
        Ok(self.state_out())
    }

    fn import_state(&mut self, state: &crate::step::backend::SimState) -> Result<(), StateError> {
        self.state_in(state)
    }

    fn download_last_good(&mut self, out: &mut HostParticles) -> bool {
        self.download_pre(out);
        true
    }

    fn nonfinite_rates(&self, out: &mut Vec<u32>) {
        self.nonfinite_ids(out);
    }

    fn set_settling(&mut self, rate: f64) {
        self.settle_rate = rate as f32;
    }

    fn step(&mut self, dt: f64, paddle: &PaddleState) -> StepStats {
        let p = self.params;
        let update = |paddle| Update::of(&p, dt, paddle);
        self.prepared = true;
        self.sort_and_prepare();
        if let Some(k) = self.mdbc.as_ref().map(|m| m.paddle) {
            self.apply_mdbc(k);
        }
        let pre = self.interact(false, interact::Matrices::New);
        let t0 = Instant::now();
        self.move_floating(dt, true);
        integrate::predictor(&mut self.parts, &self.ace, &self.drho, &update(paddle.half));
        floating::place_particles(&mut self.parts, &self.floating);
        self.times.integration += t0.elapsed();
        self.refresh_hot();
        self.apply_mdbc(paddle.half);
        let shifting = self.consts.shift_a != 0.0;
        // the correction's matrices of the step's start serve its corrector too (docs/physics.md
        // §4.1.1: the particles have moved by u dt / 2, below a hundredth of h, since)
        let cor = self.interact(shifting, interact::Matrices::Kept);
        let t0 = Instant::now();
        self.move_floating(dt, false);
        let n_removed = integrate::corrector(
            &mut self.parts,
            &self.ace,
            &self.drho,
            &update(paddle.full),
            &p.domain,
            (p.rho_min, p.rho_max),
        );
        floating::place_particles(&mut self.parts, &self.floating);
        if shifting {
            crate::equations::shifting::shift(&mut self.parts, &self.shift, &self.consts, &p, dt);
        }
        if p.damping.is_some() || self.settle_rate > 0.0 {
            let (k, rate, x0) = (&self.consts, self.settle_rate, p.domain.min[0]);
            crate::equations::damping::damp(&mut self.parts, k, rate, x0, dt);
        }
        self.restore_mdbc_rho();
        if let Some(m) = self.mdbc.as_mut() {
            m.paddle = paddle.full;
        }
        if n_removed > 0 {
            self.record_removed();
            self.fluid -= n_removed;
        }
        self.times.integration += t0.elapsed();
        StepStats {
            predictor: stage(&pre),
            corrector: stage(&cor),
            removed: n_removed,
            blow_up: pre.nonfinite || cor.nonfinite || self.fluid == 0,
        }
    }

    fn set_floating(&mut self, bodies: Vec<RigidBody>) -> Result<(), StateError> {
        self.floating = bodies;
        floating::place_particles(&mut self.parts, &self.floating);
        for p in &mut self.parts {
            (p.pos_pre, p.vel_pre) = (p.pos, p.vel);
        }
        self.prepared = false;
        Ok(())
    }

    fn floating(&self) -> &[RigidBody] {
        &self.floating
    }

    fn body_loads(&mut self, bodies: &[LoadBody]) -> Vec<Load> {
        if bodies.is_empty() {
            return Vec::new();
        }
        if !self.prepared {
            self.compute_rates();
        }
        let parts = &self.parts;
        crate::equations::loads::body_loads(
            &self.cells,
            &self.hot,
            &self.consts,
            |i| parts[i].id,
            |i| parts[i].pos,
            bodies,
        )
    }

    fn download(&mut self, sel: Selection, out: &mut HostParticles) {
        out.clear();
        let p = &self.params;
        for q in self
            .parts
            .iter()
            .filter(|q| q.removed == ALIVE && (sel == Selection::All || q.kind == Kind::Fluid))
        {
            let press = tait_pressure(q.rho, p.rho0, p.b, p.gamma) as f32;
            out.push(q.pos, q.vel, q.rho as f32, q.kind, q.id, press);
        }
    }

    fn fluid_count(&self) -> usize {
        self.fluid
    }

    fn total_count(&self) -> usize {
        self.parts.iter().filter(|q| q.removed == ALIVE).count()
    }

    fn take_removed(&mut self, out: &mut Vec<Removed>) {
        out.append(&mut self.removed);
    }

    fn phase_times(&self) -> PhaseTimes {
        self.times
    }
}

/// Checkpoint and blow-up support (additive: the full state in and out, the step's start).
impl CpuBackend {
    /// The full state between steps, in the current particle order.
    fn state_out(&self) -> crate::step::backend::SimState {
        crate::step::backend::SimState {
            particles: self
                .parts
                .iter()
                .map(|p| crate::step::backend::StateParticle {
                    pos: p.pos,
                    rest: p.rest,
                    rho: p.rho,
                    vel: p.vel,
                    id: p.id,
                    kind: p.kind,
                    removed: p.removed,
                })
                .collect(),
        }
    }

    /// Replaces the particles by `state`'s, in its order. Each record starts as this backend's
    /// particle with the same id (so per-id constants set at construction carry over) and takes
    /// the state's dynamic fields; the `_pre` fields equal the current ones (the predictor
    /// overwrites them before any use). Removal records gathered so far are dropped.
    fn state_in(&mut self, state: &crate::step::backend::SimState) -> Result<(), StateError> {
        let top = self.parts.iter().map(|p| p.id).max().unwrap_or(0) as usize;
        let mut by_id = vec![u32::MAX; top + 1];
        for (i, p) in self.parts.iter().enumerate() {
            by_id[p.id as usize] = i as u32;
        }
        if state.particles.len() > self.parts.len() {
            return Err(StateError::TooMany {
                got: state.particles.len(),
                case: self.parts.len(),
            });
        }
        let mut seen = vec![false; top + 1];
        let mut parts = Vec::with_capacity(state.particles.len());
        for q in &state.particles {
            let k = by_id.get(q.id as usize).copied().unwrap_or(u32::MAX);
            if k == u32::MAX || seen[q.id as usize] {
                return Err(StateError::UnknownId(q.id));
            }
            seen[q.id as usize] = true;
            let mut p = self.parts[k as usize];
            if p.kind != q.kind {
                return Err(StateError::KindMismatch {
                    id: q.id,
                    state: q.kind,
                    case: p.kind,
                });
            }
            p.pos = q.pos;
            p.pos_pre = q.pos;
            p.rest = q.rest;
            p.rho = q.rho;
            p.rho_pre = q.rho;
            p.vel = q.vel;
            p.vel_pre = q.vel;
            p.removed = q.removed;
            parts.push(p);
        }
        self.fluid = parts
            .iter()
            .filter(|p| p.kind == Kind::Fluid && p.removed == ALIVE)
            .count();
        self.scratch = parts.clone();
        self.parts = parts;
        self.removed.clear();
        self.prepared = false;
        Ok(())
    }

    /// The state at the start of the last step (the `_pre` fields), every particle present then.
    fn download_pre(&mut self, out: &mut HostParticles) {
        out.clear();
        let p = &self.params;
        for q in &self.parts {
            let press = tait_pressure(q.rho_pre, p.rho0, p.b, p.gamma) as f32;
            out.push(q.pos_pre, q.vel_pre, q.rho_pre as f32, q.kind, q.id, press);
        }
    }

    /// Ids of particles whose last rates are not finite.
    fn nonfinite_ids(&self, out: &mut Vec<u32>) {
        out.clear();
        for ((p, a), d) in self.parts.iter().zip(&self.ace).zip(&self.drho) {
            if !(a[0].is_finite() && a[1].is_finite() && d.is_finite()) {
                out.push(p.id);
            }
        }
    }
}

#[cfg(test)]
mod tests;
