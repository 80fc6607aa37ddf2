// Predictor pass (docs/physics.md §5.1; mirrors solver::equations::integration::predictor): saves the
// state at t^n into the pre_ fields and steps to t^(n+1/2): v = v + dt/2 (a - g e_z),
// r = r + dt/2 v (fluid), rho = rho + dt/2 drho/dt (all; boundaries clamped to rho >= rho0).
// Moving particles are placed by the paddle pass that follows.

@group(0) @binding(1) var<uniform> S: Step;
@group(0) @binding(2) var<storage, read_write> parts: array<Particle>;
@group(0) @binding(3) var<storage, read> rates: array<vec4<f32>>;

// The particle at t^(n+1/2), its state at t^n saved in the pre_ fields, from its rates
// r = (a_x, a_z, drho/dt).
fn predicted(p0: Particle, r: vec4<f32>) -> Particle {
    var p = p0;
    p.pre_cell = p.cell;
    p.pre_off = p.off;
    p.pre_vel = p.vel;
    p.pre_rho = p.rho;
    p.rho = p.pre_rho + S.half_dt * r.z;
    if (kind_of(p.tag) == FLUID) {
        let v = p.pre_vel + S.half_dt * vec2<f32>(r.x, r.y - K.g);
        p = placed(p, p.pre_cell, p.pre_off + S.half_dt * p.pre_vel, v);
    } else {
        p.rho = max(p.rho, 0.0);
    }
    return p;
}

@compute @workgroup_size(256)
fn main(inv: Invocation) {
    let i = invocation_index(inv);
    if (i < S.n_alive) {
        parts[i] = predicted(parts[i], rates[i]);
    }
}
