//! Tests of the CPU backend against analytic results.

use super::*;
use crate::motion::PaddleState;
use crate::step::backend::{Backend, StepStats};
use crate::testutil::{lcg, push_hydrostatic_block};
use crate::timestep::TimeStep;
use flume_core::case::BoxSpec;

/// Test parameters (`dp`, still water `depth`, `coefsound`) in the domain from `min` to `max`.
fn params(dp: f64, depth: f64, coefsound: f64, min: [f64; 2], max: [f64; 2]) -> SimParams {
    SimParams::for_test(dp, depth, coefsound, BoxSpec { min, max })
}

/// Test parameters (dp 0.02, depth 1, coefsound 10) without gravity, in the domain from the
/// origin to `max`.
fn weightless(max: [f64; 2]) -> SimParams {
    let mut p = params(0.02, 1.0, 10.0, [0.0, 0.0], max);
    p.g = 0.0;
    p
}

fn single(pos: [f64; 2], vel: [f32; 2]) -> ParticleSet {
    let mut s = ParticleSet::default();
    s.push(pos, 1000.0, Kind::Fluid);
    s.vel[0] = vel;
    s
}

/// A free-falling particle: the symplectic scheme is exact for constant acceleration, so z and
/// w follow z0 - g t^2/2 and -g t to rounding (f32 velocity), with the variable time step.
#[test]
fn single_particle_free_fall_is_exact() {
    let p = params(0.02, 1.0, 10.0, [0.0, 0.0], [1.0, 10.0]);
    let mut b = CpuBackend::new(&single([0.5, 9.0], [0.0, 0.0]), p, Default::default()).unwrap();
    let mut ts = TimeStep::for_run(&p);
    let mut t = 0.0;
    let mut dts = Vec::new();
    for _ in 0..3000 {
        let dt = ts.dt;
        let st: StepStats = b.step(dt, &PaddleState::default());
        assert!(!st.blow_up);
        t += dt;
        dts.push(dt);
        ts.update(&st);
    }
    let q = b.particles()[0];
    let z = 9.0 - 0.5 * p.g * t * t;
    let w = -p.g * t;
    assert!(
        (q.pos[1] - z).abs() < 2e-5,
        "z {} vs {z} after t = {t}",
        q.pos[1]
    );
    assert!(
        (q.vel[1] as f64 - w).abs() < 1e-4 * w.abs(),
        "w {} vs {w}",
        q.vel[1]
    );
    assert_eq!(q.pos[0], 0.5);
    // the step shrank once 10 |v| exceeded c0
    assert!(
        dts.last().unwrap() < &(0.9 * dts[0]),
        "dt {} -> {}",
        dts[0],
        dts.last().unwrap()
    );
}

/// The precision test through the backend: 0.01 m/s for 10,000 steps of 9.16e-5 s from
/// x = 27 m (no gravity) ends within 1e-6 x of 27.00916 m.
#[test]
fn backend_positions_are_f64() {
    let p = weightless([30.0, 1.0]);
    let mut b = CpuBackend::new(&single([27.0, 0.5], [0.01, 0.0]), p, Default::default()).unwrap();
    for _ in 0..10_000 {
        b.step(9.16e-5, &PaddleState::default());
    }
    let x = b.particles()[0].pos[0];
    let exact = 27.0 + 0.01_f32 as f64 * 9.16e-5 * 1e4;
    assert!((x - exact).abs() < 1e-6 * exact, "x {x} vs {exact}");
    assert!((x - 27.0) > 9e-3);
}

/// Pressure and viscous forces are antisymmetric in each pair: the total momentum rate of an
/// isolated cluster is zero to f32 rounding.
#[test]
fn pair_forces_conserve_momentum() {
    let dp = 0.02;
    let mut p = params(dp, 1.0, 10.0, [0.0, 0.0], [1.0, 1.0]);
    p.alpha = 0.5; // make viscosity matter
    let mut s = ParticleSet::default();
    let mut seed = 3;
    for i in 0..8 {
        for j in 0..8 {
            let x = 0.4 + i as f64 * dp + 0.3 * dp * (lcg(&mut seed) - 0.5);
            let z = 0.4 + j as f64 * dp + 0.3 * dp * (lcg(&mut seed) - 0.5);
            s.push([x, z], (995.0 + 15.0 * lcg(&mut seed)) as f32, Kind::Fluid);
            let k = s.len() - 1;
            s.vel[k] = [(lcg(&mut seed) - 0.5) as f32, (lcg(&mut seed) - 0.5) as f32];
        }
    }
    let mut b = CpuBackend::new(&s, p, Default::default()).unwrap();
    let st = b.compute_rates();
    assert!(st.visc_max > 0.0);
    let (ace, _) = b.rates();
    let sum = ace
        .iter()
        .fold([0.0f64; 2], |a, v| [a[0] + v[0] as f64, a[1] + v[1] as f64]);
    let mag: f64 = ace
        .iter()
        .map(|v| ((v[0] as f64).powi(2) + (v[1] as f64).powi(2)).sqrt())
        .sum();
    assert!(mag > 1.0, "forces too small to test: {mag}");
    assert!(
        sum[0].abs() < 1e-5 * mag && sum[1].abs() < 1e-5 * mag,
        "net force {sum:?} of total {mag}"
    );

    // A pair alone: equal and opposite, along the line of centres for pressure only.
    let mut s2 = ParticleSet::default();
    s2.push([0.5, 0.5], 1003.0, Kind::Fluid);
    s2.push([0.5 + 0.8 * dp, 0.5 + 0.3 * dp], 1001.0, Kind::Fluid);
    s2.vel[0] = [0.1, -0.2];
    let mut b = CpuBackend::new(&s2, p, Default::default()).unwrap();
    b.compute_rates();
    let (ace, _) = b.rates();
    for k in 0..2 {
        assert!(
            (ace[0][k] + ace[1][k]).abs() < 1e-5 * ace[0][k].abs().max(1e-3),
            "{ace:?}"
        );
    }
}

/// Hydrostatic balance: inside a block of fluid at the hydrostatic density, the pressure
/// gradient (Tait law, (p_a + p_b)/(rho_a rho_b) form) holds the particle against gravity,
/// within 2 %. The discrete sum is biased low by the lattice's kernel-gradient sum (0.994 for
/// h = 1.697 dp) and by the weak compression (rho0/rho)^2: at coefsound 20 and 0.3 m depth
/// that gives 9.68 m/s^2 (a direct f64 evaluation of the sum agrees); at coefsound 10 it would
/// be 9.48, which is why a still tank settles by a slight extra compression.
#[test]
fn hydrostatic_pressure_gradient_balances_gravity() {
    let dp = 0.01;
    let n = 40;
    let depth = n as f64 * dp;
    let p = params(dp, depth, 20.0, [0.0, 0.0], [depth, depth + 0.1]);
    let mut s = ParticleSet::default();
    push_hydrostatic_block(&mut s, &p, n, dp);
    let mut b = CpuBackend::new(&s, p, Default::default()).unwrap();
    b.compute_rates();
    let (ace, drho) = b.rates();
    let parts = b.particles();
    let mut checked = 0;
    for (k, q) in parts.iter().enumerate() {
        let interior =
            (q.pos[0] - depth / 2.0).abs() < 0.1 && q.pos[1] > 0.1 && q.pos[1] < depth - 0.1;
        if interior {
            let a = ace[k];
            assert!(
                (a[1] as f64 - p.g).abs() < 0.02 * p.g,
                "a_z {} at z {}",
                a[1],
                q.pos[1]
            );
            assert!((a[0] as f64).abs() < 0.01 * p.g, "a_x {}", a[0]);
            assert_eq!(drho[k], 0.0, "at rest the density does not change");
            checked += 1;
        }
    }
    assert!(checked > 100, "{checked}");
}

/// A CPU backend over `s` with the paddle sliding at 0.2 m/s from its rest position.
fn with_sliding_paddle(s: &ParticleSet, p: SimParams) -> CpuBackend {
    let paddle = PaddleKinematics {
        displacement: 0.0,
        velocity: 0.2,
        acceleration: 0.0,
    };
    CpuBackend::new(s, p, paddle).unwrap()
}

/// A boundary particle's density rate comes from fluid neighbours only, and boundaries do not
/// accelerate.
#[test]
fn boundary_particles_see_only_fluid() {
    let dp = 0.02;
    let p = params(dp, 1.0, 10.0, [0.0, 0.0], [1.0, 1.0]);
    let mut s = ParticleSet::default();
    s.push([0.5, 0.5], 1000.0, Kind::Fixed);
    s.push([0.5 + dp, 0.5], 1000.0, Kind::Moving);
    s.push([0.5, 0.5 + dp], 1000.0, Kind::Fluid);
    s.vel[2] = [0.0, -0.3]; // approaching the wall
    let mut b = with_sliding_paddle(&s, p);
    b.compute_rates();
    let (ace, drho) = b.rates();
    let parts = b.particles().to_vec();
    for (k, q) in parts.iter().enumerate() {
        match q.kind {
            Kind::Fixed => {
                assert_eq!(ace[k], [0.0, 0.0]);
                assert!(drho[k] > 0.0, "compressed by the approaching fluid");
            }
            Kind::Moving => {
                assert_eq!(q.vel, [0.2, 0.0]);
                assert!(drho[k] != 0.0);
            }
            Kind::Fluid => {
                assert!(ace[k][1] > 0.0, "pushed back by the wall's viscosity");
            }
        }
    }
    // Without fluid, boundary densities do not change even if the paddle slides past the bed.
    let mut s = ParticleSet::default();
    s.push([0.5, 0.5], 1000.0, Kind::Fixed);
    s.push([0.5 + dp, 0.5], 1000.0, Kind::Moving);
    s.push([0.9, 0.9], 1000.0, Kind::Fluid);
    let mut b = with_sliding_paddle(&s, p);
    b.compute_rates();
    assert!(b.rates().1.iter().all(|&d| d == 0.0));
}

/// Removal: a fluid particle leaving the domain is removed and recorded, never kept.
#[test]
fn particles_leaving_the_domain_are_removed() {
    let p = weightless([1.0, 1.0]);
    let mut s = single([0.999, 0.5], [10.0, 0.0]);
    s.push([0.5, 0.5], 1000.0, Kind::Fluid);
    s.push([0.2, 0.5], 1400.0, Kind::Fluid); // already out of density bounds
    let mut b = CpuBackend::new(&s, p, Default::default()).unwrap();
    assert_eq!(b.fluid_count(), 2);
    let st = b.step(1e-3, &PaddleState::default());
    assert_eq!(st.removed, 1);
    assert_eq!(b.fluid_count(), 1);
    let mut rem = Vec::new();
    b.take_removed(&mut rem);
    assert_eq!(rem.len(), 2);
    assert_eq!(rem[0].id, 2);
    assert_eq!(rem[0].reason, RemovalReason::Density);
    assert_eq!(rem[1].id, 0);
    assert_eq!(rem[1].reason, RemovalReason::OutOfDomain);
    let mut host = HostParticles::default();
    b.download(Selection::All, &mut host);
    assert_eq!(host.set.id, vec![1]);
    b.step(1e-3, &PaddleState::default());
    assert_eq!(b.total_count(), 1);
    assert_eq!(b.particles().len(), 1);
}

/// A hydrostatic block of fluid resting on a bed of boundary particles, with diffusion `d`.
fn block_on_bed(d: flume_core::case::DensityDiffusion) -> (CpuBackend, SimParams) {
    let dp = 0.01;
    let n = 30;
    let depth = n as f64 * dp;
    let mut p = params(dp, depth, 10.0, [-0.1, -0.1], [depth + 0.1, depth + 0.1]);
    p.diffusion = d;
    let mut s = ParticleSet::default();
    push_hydrostatic_block(&mut s, &p, n, dp);
    for j in 0..4 {
        for i in 0..n {
            s.push(
                [(i as f64 + 0.5) * dp, -(j as f64 + 0.5) * dp],
                1000.0,
                Kind::Fixed,
            );
        }
    }
    (CpuBackend::new(&s, p, Default::default()).unwrap(), p)
}

/// Density diffusion on a hydrostatic state. Inside the fluid both terms act like a Laplacian
/// and nearly vanish on the smooth hydrostatic density; at the free surface the kernel support
/// is cut and Molteni's term diffuses the hydrostatic gradient (it raises the surface
/// particles' density), while Fourtakas' term removes the hydrostatic part (up to its
/// reference rho_H = rho0 ((1 + rho0 g dz / B)^(1/gamma) - 1) differing from the Tait column's
/// difference by the factor (1 + rho0 g depth / B)^(-6/7)), so its rate there is a small
/// fraction (below a tenth) of Molteni's.
#[test]
fn density_diffusion_variants() {
    use flume_core::case::DensityDiffusion as D;
    let rates = |d: D| {
        let (mut b, p) = block_on_bed(d);
        b.compute_rates();
        let parts = b.particles().to_vec();
        let drho = b.rates().1.to_vec();
        (parts, drho, p)
    };
    let surface =
        |q: &Particle| q.kind == Kind::Fluid && (q.pos[0] - 0.15).abs() < 0.06 && q.pos[1] > 0.28;
    let near_bed =
        |q: &Particle| q.kind == Kind::Fluid && (q.pos[0] - 0.15).abs() < 0.06 && q.pos[1] < 0.02;
    let max_abs = |parts: &[Particle], drho: &[f32], f: &dyn Fn(&Particle) -> bool| {
        parts
            .iter()
            .zip(drho)
            .filter(|(q, _)| f(q))
            .map(|(_, d)| d.abs() as f64)
            .fold(0.0, f64::max)
    };
    let (pn, dn, _) = rates(D::None);
    let (pm, dm, _) = rates(D::Molteni);
    let (pf, df, _) = rates(D::Fourtakas);
    let (pff, dff, _) = rates(D::FourtakasFull);
    let (none_s, molteni_s, fourtakas_s) = (
        max_abs(&pn, &dn, &surface),
        max_abs(&pm, &dm, &surface),
        max_abs(&pf, &df, &surface),
    );
    eprintln!("surface |drho/dt| max: none {none_s:.3e}, molteni {molteni_s:.3e}, fourtakas {fourtakas_s:.3e}");
    assert_eq!(none_s, 0.0);
    assert!(
        molteni_s > 10.0,
        "Molteni diffuses the hydrostatic gradient at the surface: {molteni_s}"
    );
    assert!(
        fourtakas_s < 0.1 * molteni_s,
        "Fourtakas keeps hydrostatics: {fourtakas_s} vs {molteni_s}"
    );
    // Near the bed: no diffusion for molteni and fourtakas (their rate equals none's), some for
    // fourtakas_full (the fluid-fluid part over a hydrostatic column is small but nonzero in
    // rounding, so compare with Molteni's interior magnitude instead of zero).
    let rate_near = |parts: &[Particle], drho: &[f32]| -> Vec<(u32, f32)> {
        let mut v: Vec<(u32, f32)> = parts
            .iter()
            .zip(drho)
            .filter(|(q, _)| near_bed(q))
            .map(|(q, d)| (q.id, *d))
            .collect();
        v.sort_by_key(|x| x.0);
        v
    };
    let (rn, rm, rf, rff) = (
        rate_near(&pn, &dn),
        rate_near(&pm, &dm),
        rate_near(&pf, &df),
        rate_near(&pff, &dff),
    );
    assert!(!rn.is_empty());
    assert_eq!(rn, rm, "molteni: no diffusion next to a wall");
    assert_eq!(rn, rf, "fourtakas: no diffusion next to a wall");
    assert_ne!(
        rn, rff,
        "fourtakas_full keeps the fluid-fluid part next to a wall"
    );
}

/// Molteni's and Fourtakas' terms smooth a density bump: the bumped particle's density falls,
/// its neighbours' rise.
#[test]
fn density_diffusion_smooths_a_bump() {
    use flume_core::case::DensityDiffusion as D;
    for d in [D::Molteni, D::Fourtakas, D::FourtakasFull] {
        let dp = 0.01;
        let mut p = params(dp, 0.3, 10.0, [0.0, 0.0], [0.3, 0.3]);
        p.diffusion = d;
        p.g = 0.0; // no hydrostatic part
        let mut s = ParticleSet::default();
        for j in 0..20 {
            for i in 0..20 {
                let bump = i == 10 && j == 10;
                s.push(
                    [(i as f64 + 0.5) * dp, (j as f64 + 0.5) * dp],
                    if bump { 1002.0 } else { 1000.0 },
                    Kind::Fluid,
                );
            }
        }
        let mut b = CpuBackend::new(&s, p, Default::default()).unwrap();
        b.compute_rates();
        let parts = b.particles().to_vec();
        let drho = b.rates().1.to_vec();
        for (q, r) in parts.iter().zip(&drho) {
            let dist = ((q.pos[0] - 0.105).powi(2) + (q.pos[1] - 0.105).powi(2)).sqrt();
            if dist < 1e-9 {
                assert!(*r < 0.0, "{d:?}: bump's rate {r}");
            } else if dist < 1.5 * dp {
                assert!(*r > 0.0, "{d:?}: neighbour's rate {r}");
            }
        }
    }
}
