// Paddle pass: moving boundary particles are placed rigidly at rest + x_paddle(t) with velocity
// x_paddle'(t), both from the host's exact law in f64 (docs/physics.md §8.2), handed over as a
// cell count plus an f32 offset: at t + dt/2 after the predictor (stage 0), t + dt after the
// corrector. A flap (S.flap = 1, docs/physics.md §8.6.2) rotates them rigidly about its hinge by
// the angle theta (in the *_off fields, its rate in *_vel): r = rest - hinge from the cell
// difference and the f32 offsets (both small), r' = R(theta) r, position hinge + r' renormalized,
// velocity theta' (r'_z, -r'_x).

@group(0) @binding(1) var<uniform> S: Step;
@group(0) @binding(2) var<uniform> G: Stage;
@group(0) @binding(3) var<storage, read_write> parts: array<Particle>;

@compute @workgroup_size(256)
fn main(inv: Invocation) {
    let i = invocation_index(inv);
    if (i >= S.n_alive) {
        return;
    }
    let tag = parts[i].tag;
    if (kind_of(tag) != MOVING) {
        return;
    }
    var dcell = S.full_cell;
    var doff = S.full_off;
    var vel = S.full_vel;
    if (G.stage == 0u) {
        dcell = S.half_cell;
        doff = S.half_off;
        vel = S.half_vel;
    }
    let rc = parts[i].rest_cell;
    let ro = parts[i].rest_off;
    if (S.flap != 0u) {
        let hc = vec2<i32>(S.hinge_cx, S.hinge_cz);
        let ho = vec2<f32>(S.hinge_ox, S.hinge_oz);
        let r = vec2<f32>(rc - hc) * K.cell + (ro - ho);
        let c = cos(doff);
        let s = sin(doff);
        let rp = vec2<f32>(r.x * c + r.y * s, -r.x * s + r.y * c);
        parts[i] = placed(parts[i], hc, ho + rp, vel * vec2<f32>(rp.y, -rp.x));
        return;
    }
    let moved = vec2<f32>(ro.x + doff, ro.y);
    parts[i] = placed(parts[i], vec2<i32>(rc.x + dcell, rc.y), moved, vec2<f32>(vel, 0.0));
}
