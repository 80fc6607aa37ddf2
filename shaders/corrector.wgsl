// Corrector pass (docs/physics.md §5.1; mirrors solver::equations::integration::corrector) with the rates
// at t^(n+1/2): v = v_pre + dt (a - g e_z), r = r_pre + dt (v_pre + v)/2 (fluid) and
// rho = rho_pre (2 - eps)/(2 + eps), eps = -(drho/dt) dt / rho_half, written for the deviation
// d = rho - rho0 as d_pre - rho_pre 2 eps / (2 + eps) (no cancellation in f32); boundaries
// clamped to rho >= rho0 (DBC; with mDBC a boundary particle keeps the density the mDBC pass
// gave it before this stage's interaction, as solver::cpu's restore_mdbc_rho). Removal and the
// paddle follow in their own passes.

@group(0) @binding(1) var<uniform> S: Step;
@group(0) @binding(2) var<storage, read_write> parts: array<Particle>;
@group(0) @binding(3) var<storage, read> rates: array<vec4<f32>>;

// The particle at t^(n+1) from its state at t^(n+1/2) (and the saved start of the step) and
// its rates r = (a_x, a_z, drho/dt).
fn corrected(p0: Particle, r: vec4<f32>) -> Particle {
    var p = p0;
    let eps = -r.z * S.dt / (K.rho0 + p.rho);
    let rho = p.pre_rho - (K.rho0 + p.pre_rho) * (2.0 * eps / (2.0 + eps));
    if (kind_of(p.tag) == FLUID) {
        let v = p.pre_vel + S.dt * vec2<f32>(r.x, r.y - K.g);
        p = placed(p, p.pre_cell, p.pre_off + (0.5 * S.dt) * (p.pre_vel + v), v);
        p.rho = rho;
    } else if (K.boundary == BC_DBC) {
        p.rho = max(rho, 0.0);
    }
    return p;
}

@compute @workgroup_size(256)
fn main(inv: Invocation) {
    let i = invocation_index(inv);
    if (i < S.n_alive) {
        parts[i] = corrected(parts[i], rates[i]);
    }
}
