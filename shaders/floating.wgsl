// Floating bodies' particles moved rigidly (docs/physics.md §6.7; mirrors
// solver::equations::floating::place): after the predictor (buffer B, the body at t + dt/2)
// and after the corrector (buffer A, at t + dt), each moving particle of a floating body at
// rest position r0 goes to X + R(theta) (r0 - X0) with velocity V + omega (-r_z, r_x). The
// host integrates the bodies in f64 and hands over X and X0 as a cell plus an f32 offset, so
// r0 - X0 comes from a cell difference and two small offsets, as the flap's arm does.

struct FloatBody {
    first: u32,          // the first particle id
    count: u32,          // particles
    _p0: u32,
    _p1: u32,
    c0_cell: vec2<i32>,  // the centre at t = 0
    c0_off: vec2<f32>,
    cell: vec2<i32>,     // the centre now
    off: vec2<f32>,
    vel: vec2<f32>,      // the centre's velocity [m/s]
    cs: vec2<f32>,       // cos and sin of the angle
    omega: f32,          // angular velocity [rad/s], counter-clockwise
    _q0: f32,
    _q1: f32,
    _q2: f32,
}

@group(0) @binding(1) var<uniform> S: Step;
@group(0) @binding(2) var<storage, read> bodies: array<FloatBody>;
@group(0) @binding(3) var<storage, read_write> parts: array<Particle>;

@compute @workgroup_size(256)
fn main(inv: Invocation) {
    let i = invocation_index(inv);
    // only the live moving particles (`||` short-circuits: no read beyond n_alive)
    if (i >= S.n_alive || kind_of(parts[i].tag) != MOVING) {
        return;
    }
    let id = parts[i].tag & ID_MASK;
    for (var k = 0u; k < arrayLength(&bodies); k++) {
        let b = bodies[k];
        if (id >= b.first && id - b.first < b.count) {
            let r0 = vec2<f32>(parts[i].rest_cell - b.c0_cell) * K.cell + (parts[i].rest_off - b.c0_off);
            let r = vec2<f32>(b.cs.x * r0.x - b.cs.y * r0.y, b.cs.y * r0.x + b.cs.x * r0.y);
            let v = b.vel + b.omega * vec2<f32>(-r.y, r.x);
            parts[i] = placed(parts[i], b.cell, b.off + r, v);
            return;
        }
    }
}
