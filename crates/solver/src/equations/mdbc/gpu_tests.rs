//! mDBC on the GPU: the constants shared with the CPU, the pass against the CPU backend's on
//! random input (a jittered fluid over a 4-layer bed, against a moving paddle and a sloping
//! wall, in each slip mode), and parity of a whole mDBC dam break with the CPU backend.

use crate::cpu::CpuBackend;
use crate::device::layout as types;
use crate::equations::integration::paddle_place;
use crate::equations::mdbc::{
    beyond_support, ghost_value, paddle_wall, slip_velocity, GhostModel, Method, Neighbour,
    SlipMode,
};
use crate::gpu::tests::{dam_break, gpu_or_skip, lcg, side_by_side};
use crate::gpu::GpuBackend;
use crate::motion::PaddleKinematics;
use crate::step::input::InputError;
use crate::step::params::SimParams;
use flume_core::case::MdbcForm;
use flume_core::case::{BoundaryCondition, BoxSpec};
use flume_core::particles::{Kind, ParticleSet};

/// The WGSL constants mDBC shares with the host (`common.wgsl`) have the values of
/// [`crate::equations::mdbc::DET_MIN`], [`crate::equations::mdbc::CLONE_SUM_MIN`],
/// [`crate::equations::mdbc::CLONE_COND_MAX`] and of `types`' `BC_*` / `SLIP_*`.
#[test]
fn shared_constants_match_the_cpu() {
    let src = super::gpu::SOURCE;
    let module = naga::front::wgsl::parse_str(src).unwrap();
    let value = |name: &str| -> naga::Literal {
        let c = module
            .constants
            .iter()
            .map(|(_, c)| c)
            .find(|c| c.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("no constant {name} in mdbc.wgsl"));
        match module.global_expressions[c.init] {
            naga::Expression::Literal(l) => l,
            ref e => panic!("{name} is {e:?}"),
        }
    };
    for (name, v) in [
        ("MDBC_DET_MIN", crate::equations::mdbc::DET_MIN),
        ("MDBC_CLONE_SUM_MIN", crate::equations::mdbc::CLONE_SUM_MIN),
        (
            "MDBC_CLONE_COND_MAX",
            crate::equations::mdbc::CLONE_COND_MAX,
        ),
    ] {
        assert_eq!(value(name), naga::Literal::F32(v as f32), "{name}");
    }
    for (name, v) in [
        ("BC_DBC", types::BC_DBC),
        ("BC_MDBC", types::BC_MDBC),
        ("SLIP_WALL", types::SLIP_WALL),
        ("SLIP_NO_SLIP", types::SLIP_NO_SLIP),
        ("SLIP_FREE_SLIP", types::SLIP_FREE_SLIP),
        ("LAM_MCG", crate::step::LamForm::Mcg as u32),
        ("LAM_LO_SHAO", crate::step::LamForm::LoShao as u32),
    ] {
        assert_eq!(value(name), naga::Literal::U32(v), "{name}");
    }
}

/// The interface vector (boundary particle to the nearest point of the polyline `wall`) of each
/// boundary particle of `set`, zero for fluid: gencase's `Normal` for a tank's walls.
pub(crate) fn polyline_normals(set: &ParticleSet, wall: &[[f64; 2]]) -> Vec<[f32; 2]> {
    (0..set.len())
        .map(|i| {
            if set.kind[i] == Kind::Fluid {
                return [0.0; 2];
            }
            let p = set.pos[i];
            let mut best = (f64::MAX, [0.0f32; 2]);
            for s in wall.windows(2) {
                let (a, b) = (s[0], s[1]);
                let ab = [b[0] - a[0], b[1] - a[1]];
                let t = (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1])
                    / (ab[0] * ab[0] + ab[1] * ab[1]))
                    .clamp(0.0, 1.0);
                let d = [a[0] + t * ab[0] - p[0], a[1] + t * ab[1] - p[1]];
                let r = d[0].hypot(d[1]);
                if r < best.0 {
                    best = (r, [d[0] as f32, d[1] as f32]);
                }
            }
            best.1
        })
        .collect()
}

/// Random valid mDBC input, spacing `dp`: a fluid block 0.3 m wide and 0.2 m deep whose right
/// part lies over a wall sloping up at 35 degrees from x = 0.3 m (a lattice jittered by up to
/// 0.2 dp, hydrostatic densities plus up to 0.5 kg/m^3 of noise, velocities up to 0.5 m/s) on a
/// 4-layer bed, a 3-layer moving paddle on the left (at rest at x < 0) and 4 layers along the
/// slope (rotated normals); the paddle and the slope rise above the water, so some ghosts have
/// few fluid neighbours (Shepard) or none (rho0). Returns the particles, their interface vectors
/// and the parameters (mDBC, `slip`).
fn mdbc_tank(dp: f64, seed: u64, slip: SlipMode) -> (ParticleSet, Vec<[f32; 2]>, SimParams) {
    let (w, d, top) = (0.3, 0.2, 0.26);
    let th = 35f64.to_radians();
    let (t, n_in) = ([th.cos(), th.sin()], [-th.sin(), th.cos()]);
    let domain = BoxSpec {
        min: [0.0, 0.0],
        max: [w + top / th.tan() + 0.05, top + 0.05],
    };
    let mut p = SimParams::for_test(dp, d, 10.0, domain);
    p.boundary = BoundaryCondition::Mdbc;
    p.slip = slip;
    let mut s = ParticleSet::default();
    let mut seed = seed;
    let (nx, nz) = (((w + d / th.tan()) / dp) as i64, (d / dp).round() as i64);
    for j in 0..nz {
        for i in 0..nx {
            let q = [(i as f64 + 0.5) * dp, (j as f64 + 0.5) * dp];
            // the lattice point's distance from the slope (positive on the water's side)
            if (q[0] - w) * n_in[0] + q[1] * n_in[1] < 0.5 * dp {
                continue;
            }
            let x = q[0] + 0.4 * dp * (lcg(&mut seed) - 0.5);
            let z = q[1] + 0.4 * dp * (lcg(&mut seed) - 0.5);
            let rho = flume_core::eos::hydrostatic_density(z, d, p.rho0, p.g, p.b, p.gamma)
                + (lcg(&mut seed) - 0.5);
            s.push([x, z], rho as f32, Kind::Fluid);
            let k = s.len() - 1;
            s.vel[k] = [(lcg(&mut seed) - 0.5) as f32, (lcg(&mut seed) - 0.5) as f32];
        }
    }
    let mut normals = vec![[0.0f32; 2]; s.len()];
    let mut boundary = |s: &mut ParticleSet, pos: [f64; 2], n: [f64; 2], kind: Kind| {
        s.push(pos, 1000.0, kind);
        normals.push([n[0] as f32, n[1] as f32]);
    };
    for l in 0..4 {
        let o = (l as f64 + 0.5) * dp;
        for i in -3..(w / dp).round() as i64 {
            boundary(&mut s, [(i as f64 + 0.5) * dp, -o], [0.0, o], Kind::Fixed);
        }
        for k in 0..(top / th.sin() / dp) as i64 {
            let u = (k as f64 + 0.5) * dp;
            let pos = [w + u * t[0] - o * n_in[0], u * t[1] - o * n_in[1]];
            boundary(&mut s, pos, [o * n_in[0], o * n_in[1]], Kind::Fixed);
        }
        if l < 3 {
            for j in 0..(top / dp).round() as i64 {
                let pos = [-o, (j as f64 + 0.5) * dp];
                boundary(&mut s, pos, [o, 0.0], Kind::Moving);
            }
        }
    }
    (s, normals, p)
}

/// The mDBC pass against the CPU backend's ([`crate::equations::mdbc::cpu_pass`], f64 arithmetic on the
/// same f32 inputs), one pass on [`mdbc_tank`] (390 boundary particles) with the paddle
/// displaced by 4.3 mm and moving at 0.2 m/s, in each slip mode: per boundary particle (by id)
/// the density within K = 4 f32 eps of the CPU's, relative (measured: 0.28 eps at worst; the
/// GPU solves for the deviation from rho0, see `shaders/mdbc.wgsl`), the velocity within
/// K_V = 32 eps of the velocity scale, the largest fluid speed plus the paddle's, 0.9 m/s
/// (measured: 3.5 eps here, 12.4 eps at worst over 30 random inputs: a Shepard average of
/// different velocities whose weights sit near the kernel's edge, where W ~ (1 - q/2)^4
/// amplifies the f32 rounding of positions by 4 (2h)/(2h - r)). The same bounds hold against
/// a direct evaluation of [`ghost_value`] / [`slip_velocity`] over all fluid particles at
/// their f64 positions, which also shows that the input exercises every branch: corrected,
/// Shepard and rho0 values, and extrapolated densities below rho0 (clamped). The last two
/// inputs make the paddle a flap hinged at its foot (0, 0), turned by 0.02 rad (its top 5 mm
/// towards the water) and turning at 0.8 rad/s, 3 rad/s^2: the reference then rotates the
/// paddle's normals and takes the flap's rigid velocity and acceleration at each particle
/// ([`paddle_wall`]), so the GPU's rotation (`mdbc.wgsl`'s `paddle_wall`) is held to the same
/// bounds.
#[test]
fn mdbc_pass_matches_cpu() {
    let Some(gpu) = gpu_or_skip("mdbc_pass_matches_cpu") else {
        return;
    };
    const K: f64 = 4.0;
    const K_V: f64 = 32.0;
    let eps = f32::EPSILON as f64;
    let piston = PaddleKinematics {
        displacement: 0.0043,
        velocity: 0.2,
        acceleration: 1.7,
    };
    let flap = PaddleKinematics {
        displacement: 0.02,
        velocity: 0.8,
        acceleration: 3.0,
    };
    let mut flap_clamped = 0;
    for (seed, slip, form, hinge) in [
        (21, SlipMode::Wall, MdbcForm::Extrapolated, None),
        (22, SlipMode::NoSlip, MdbcForm::Extrapolated, None),
        (23, SlipMode::FreeSlip, MdbcForm::Extrapolated, None),
        (24, SlipMode::Wall, MdbcForm::Clone, None),
        (
            25,
            SlipMode::NoSlip,
            MdbcForm::Extrapolated,
            Some([0.0, 0.0]),
        ),
        (26, SlipMode::Wall, MdbcForm::Clone, Some([0.0, 0.0])),
    ] {
        let (set, normals, mut p) = mdbc_tank(0.01, seed, slip);
        p.mdbc_form = form;
        p.flap_hinge = hinge;
        let paddle = if hinge.is_some() { flap } else { piston };
        // the paddle's fastest particle: the flap's top, 0.26 m from the hinge
        let paddle_speed = paddle.velocity * if hinge.is_some() { 0.27 } else { 1.0 };
        // without normals, or with too few, mDBC is refused (as on the CPU)
        assert!(matches!(
            GpuBackend::with_gpu(gpu.clone(), &set, p, paddle),
            Err(crate::device::GpuError::Input(InputError::NoNormals))
        ));
        assert!(matches!(
            GpuBackend::with_gpu_normals(gpu.clone(), &set, Some(&normals[1..]), p, paddle),
            Err(crate::device::GpuError::Input(InputError::NormalsLength { got, want })) if got + 1 == want
        ));
        let mut cpu = CpuBackend::with_normals(&set, Some(&normals), p, paddle).unwrap();
        cpu.compute_rates();
        let mut g =
            GpuBackend::with_gpu_normals(gpu.clone(), &set, Some(&normals), p, paddle).unwrap();
        g.compute_rates().unwrap();
        let raw = g.download_raw().unwrap();
        let mut at = vec![usize::MAX; set.len()];
        for (s, q) in raw.iter().enumerate() {
            at[(q.tag & types::ID_MASK) as usize] = s;
        }
        // the direct reference
        let kernel = flume_core::kernel::Wendland::new(p.h);
        let fluid: Vec<Neighbour> = (0..set.len())
            .filter(|&i| set.kind[i] == Kind::Fluid)
            .map(|i| Neighbour {
                pos: set.pos[i],
                rho: set.rho[i] as f64,
                vel: [set.vel[i][0] as f64, set.vel[i][1] as f64],
            })
            .collect();
        let vscale = set
            .vel
            .iter()
            .map(|v| (v[0] as f64).hypot(v[1] as f64))
            .fold(0.0, f64::max)
            + paddle_speed;
        let (mut methods, mut clamped, mut moving_vel, mut deep) = ([0usize; 3], 0, 0.0f64, 0);
        let (mut worst_rc, mut worst_vc, mut worst_rr, mut worst_vr) =
            (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let mut count = 0;
        for c in cpu.particles().iter().filter(|q| q.kind != Kind::Fluid) {
            let i = c.id as usize;
            let gq = &raw[at[i]];
            let moving = c.kind == Kind::Moving;
            assert_eq!(
                types::tag_kind(gq.tag),
                types::tag_kind(types::tag(0, c.kind))
            );
            let pos = if moving {
                paddle_place(set.pos[i], &paddle, hinge).0
            } else {
                set.pos[i]
            };
            let nv = [normals[i][0] as f64, normals[i][1] as f64];
            let (nv, wall, acc) = if moving {
                paddle_wall(set.pos[i], nv, &paddle, hinge)
            } else {
                (nv, [0.0; 2], [0.0; 2])
            };
            let (want_rho, want_v, gv) = if beyond_support(nv, p.h) {
                deep += 1;
                (p.rho0, wall, None)
            } else {
                let model = GhostModel {
                    form,
                    ..GhostModel::of(&p, &kernel)
                };
                let body = [-acc[0], -p.g - acc[1]];
                let gv = ghost_value(&model, pos, nv, fluid.iter().copied(), body);
                methods[gv.method as usize] += 1;
                clamped += (gv.rho < p.rho0) as usize;
                let v = slip_velocity(slip, wall, gv.vel, nv);
                (gv.rho.max(p.rho0), v, Some(gv))
            };
            let rho = p.rho0 + gq.rho as f64;
            let er = (rho - c.rho).abs() / (eps * c.rho);
            let er_ref = (rho - want_rho).abs() / (eps * want_rho);
            worst_rc = worst_rc.max(er);
            worst_rr = worst_rr.max(er_ref);
            assert!(
                er <= K && er_ref <= K,
                "{slip:?}: rho of {i} ({:?}, {:?}): GPU {rho}, CPU {}, reference {want_rho}",
                c.kind,
                gv.map(|g| g.method),
                c.rho
            );
            for k in 0..2 {
                let ev = (gq.vel[k] as f64 - c.vel[k] as f64).abs();
                let ev_ref = (gq.vel[k] as f64 - want_v[k]).abs();
                worst_vc = worst_vc.max(ev / (eps * vscale));
                worst_vr = worst_vr.max(ev_ref / (eps * vscale));
                assert!(
                    ev <= K_V * eps * vscale && ev_ref <= K_V * eps * vscale,
                    "{slip:?}: vel of {i} ({:?}): GPU {:?}, CPU {:?}, reference {want_v:?}",
                    c.kind,
                    gq.vel,
                    c.vel
                );
            }
            if moving && gv.is_some_and(|g| g.vel.is_some()) {
                moving_vel = moving_vel
                    .max((c.vel[0] as f64 - wall[0]).abs())
                    .max((c.vel[1] as f64 - wall[1]).abs());
            }
            count += 1;
        }
        println!(
            "mdbc pass {slip:?} {form:?} (flap: {}): {count} boundary particles ({} corrected, {} Shepard, {} rho0, {deep} beyond the support; {clamped} clamped to rho0): worst |GPU - CPU| / eps: density {worst_rc:.2} (relative), velocity {worst_vc:.2} (of {vscale:.3} m/s); against the direct reference: {worst_rr:.2}, {worst_vr:.2}",
            hinge.is_some(),
            methods[Method::Corrected as usize],
            methods[Method::Shepard as usize],
            methods[Method::Reference as usize],
        );
        assert_eq!(count, set.len() - set.count(Kind::Fluid));
        // (a flap's inputs share the clamped branch: 3 and 0 clamped here)
        flap_clamped += clamped * usize::from(hinge.is_some());
        assert!(
            methods.iter().all(|&m| m > 0) && (clamped > 0 || hinge.is_some()) && deep > 0,
            "the input must exercise every branch: {methods:?}, {clamped} clamped, {deep} deep"
        );
        // the slip modes do differ at the paddle: wall mode gives it the paddle's velocity
        if slip == SlipMode::Wall {
            assert!(moving_vel < 1e-7, "{moving_vel}");
        } else {
            assert!(moving_vel > 0.05, "{slip:?}: {moving_vel}");
        }
    }
    assert!(flap_clamped > 0, "the flap's inputs must clamp somewhere");
}

/// Parity: the dam break of [`crate::gpu::tests::parity_with_cpu_dam_break`] (0.2 m column, dp
/// 0.01, 400 fluid particles) with `boundary: mdbc` (the tank's interface vectors from its
/// polyline) for 400 steps on both backends, each choosing its own dt: every dt within 1e-4
/// relative of the CPU's, and at the end every particle (by id, boundary ones included) within
/// 1e-6 m, 1e-4 m/s and 1e-3 kg/m^3 of the CPU's (the DBC parity's bounds).
#[test]
fn parity_with_cpu_mdbc_dam_break() {
    let Some(gpu) = gpu_or_skip("parity_with_cpu_mdbc_dam_break") else {
        return;
    };
    let (set, mut p) = dam_break(0.01, 0.2, 0.2, 0.6, 0.4);
    p.boundary = BoundaryCondition::Mdbc;
    let normals = polyline_normals(&set, &[[0.0, 0.4], [0.0, 0.0], [0.6, 0.0], [0.6, 0.4]]);
    let mut cpu = CpuBackend::with_normals(&set, Some(&normals), p, Default::default()).unwrap();
    let mut g =
        GpuBackend::with_gpu_normals(gpu, &set, Some(&normals), p, Default::default()).unwrap();
    let run = side_by_side(&mut cpu, &mut g, &p, set.len(), 400);
    let (hc, hg) = (&run.cpu, &run.gpu);
    let (mut dx, mut dv, mut dr, mut drb, mut vmax, mut rb_max) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (c, s) in run.matched() {
        for k in 0..2 {
            dx = dx.max((hg.set.pos[s][k] - hc.set.pos[c][k]).abs());
            dv = dv.max((hg.set.vel[s][k] - hc.set.vel[c][k]).abs() as f64);
            vmax = vmax.max(hc.set.vel[c][k].abs() as f64);
        }
        let e = (hg.set.rho[s] - hc.set.rho[c]).abs() as f64;
        dr = dr.max(e);
        if hc.set.kind[c] != Kind::Fluid {
            drb = drb.max(e);
            rb_max = rb_max.max(hc.set.rho[c] as f64 - p.rho0);
        }
    }
    println!(
        "mdbc parity after {} steps (t = {:.4} s, max |v| {vmax:.3} m/s, boundary density up to rho0 + {rb_max:.2}): worst dt ratio {:.2e}, |dx| {dx:.2e} m, |dv| {dv:.2e} m/s, |drho| {dr:.2e} kg/m^3 ({drb:.2e} on the boundary) ({:.1} s for both)",
        run.steps,
        run.time,
        run.worst_dt,
        run.elapsed.as_secs_f64()
    );
    assert!(vmax > 0.3, "the column must be collapsing: {vmax}");
    assert!(rb_max > 1.0, "mDBC must load the bed: {rb_max}");
    assert!(run.worst_dt < 1e-4, "dt differs by {:e}", run.worst_dt);
    assert!(
        dx < 1e-6 && dv < 1e-4 && dr < 1e-3,
        "dx {dx:e} dv {dv:e} drho {dr:e}"
    );
}
