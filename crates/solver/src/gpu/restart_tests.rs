//! GPU checkpoints: a backend restarted from another's exported state continues as the original
//! does (within rounding; measured and printed).

use super::tests::{dam_break, gpu_or_skip};
use super::GpuBackend;
use crate::motion::PaddleState;
use crate::step::backend::{Backend, HostParticles, Selection};

/// Dam break (400 fluid particles), 60 steps of a fixed dt; backend B is built fresh and
/// imports A's state after 30: after 30 more steps each, every particle (by id) agrees within
/// 1e-7 m, 1e-5 m/s and 1e-4 kg/m^3. Not bitwise: the atomic counting sort orders particles
/// within a cell differently from run to run, so the f32 sums round differently; one f32 step
/// of a cell offset is about 2e-9 m here, and 30 steps of such differences were measured at up
/// to 1.9e-9 m (two uninterrupted GPU runs differ alike).
#[test]
fn gpu_restart_continues_as_the_original() {
    let (Some(ga), Some(gb)) = (
        gpu_or_skip("gpu_restart_continues_as_the_original"),
        gpu_or_skip("gpu_restart_continues_as_the_original"),
    ) else {
        return;
    };
    let (set, p) = dam_break(0.01, 0.2, 0.2, 0.6, 0.4);
    let dt = p.dt_initial;
    let mut a = GpuBackend::with_gpu(ga, &set, p, Default::default()).unwrap();
    for _ in 0..30 {
        assert!(!a.step(dt, &PaddleState::default()).blow_up);
    }
    let state = a.export_state().unwrap();
    let mut b = GpuBackend::with_gpu(gb, &set, p, Default::default()).unwrap();
    b.import_state(&state).unwrap();
    assert_eq!(
        b.export_state().unwrap(),
        state,
        "the state round trip is exact"
    );
    for _ in 0..30 {
        assert!(!a.step(dt, &PaddleState::default()).blow_up);
        assert!(!b.step(dt, &PaddleState::default()).blow_up);
    }
    let (mut ha, mut hb) = (HostParticles::default(), HostParticles::default());
    a.download(Selection::All, &mut ha);
    b.download(Selection::All, &mut hb);
    assert_eq!(ha.set.len(), hb.set.len());
    let mut at = vec![usize::MAX; set.len()];
    for (s, &id) in hb.set.id.iter().enumerate() {
        at[id as usize] = s;
    }
    let (mut dx, mut dv, mut dr) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..ha.set.len() {
        let j = at[ha.set.id[i] as usize];
        for k in 0..2 {
            dx = dx.max((ha.set.pos[i][k] - hb.set.pos[j][k]).abs());
            dv = dv.max((ha.set.vel[i][k] - hb.set.vel[j][k]).abs() as f64);
        }
        dr = dr.max((ha.set.rho[i] - hb.set.rho[j]).abs() as f64);
    }
    println!("gpu restart: after 30 more steps |dx| {dx:.2e} m, |dv| {dv:.2e} m/s, |drho| {dr:.2e} kg/m^3");
    assert!(
        dx < 1e-7 && dv < 1e-5 && dr < 1e-4,
        "dx {dx:e} dv {dv:e} drho {dr:e}"
    );
}
