// mDBC pass (modified dynamic boundary conditions; mirrors solver::equations::mdbc::cpu_pass), run before
// each interaction pass on the freshly sorted particles: one invocation per boundary particle.
// Its ghost node g = r_a + 2 n (n: the interface vector, gencase's Normal, indexed by id; a
// piston paddle translates its particles, so their normals stay as they are, a flap's are
// rotated with it, paddle_wall) gets the density
// and its gradient by first-order corrected SPH interpolation over the fluid neighbours within
// 2h of g, found in the 3 x 3 cells around g's own cell (g lies up to 7 dp from the particle,
// beyond the particle's stencil). In 2-D the 3 x 3 system, with d = r_b - r_g,
// dW = grad_g W_gb = -F(r) d, V = m / rho_b and row = (W, dWx, dWz), is
//   sum V row (1, dx, dz)^T . (rho_g, drho/dx, drho/dz) = sum m row,
// and rho_a = rho_g + grad rho_g . (r_a - r_g) (solver::equations::mdbc::extrapolate). Fallbacks as on
// the CPU: |det| < MDBC_DET_MIN or a non-finite result: the Shepard value sum m W / sum V W; no
// fluid neighbour: rho0 (also, without a search, for particles at least 2h behind their
// interface: solver::equations::mdbc::beyond_support). Then rho_a is clamped to rho0 from below, and the
// velocity set by the slip mode (solver::equations::mdbc::slip_velocity; the wall's velocity is 0 for
// fixed particles, the paddle's at t before the predictor and at t + dt/2 before the corrector
// for moving ones, a flap's rigid velocity at the particle).
//
// f32 arithmetic on the deviation from rho0 (as the GPU stores densities): since the system's
// first column is sum V row, its solution for the right-hand side sum m row is
// (rho0, 0, 0) + the solution for sum V (rho_b - rho0) row; the same value in exact
// arithmetic, without f32's 6e-5 kg/m^3 steps near 1000. The 3 x 3 system is solved by
// Cramer's rule (the CPU: LU with partial pivoting in f64; both only where |det| >= 1e-3).
//
// Writes the boundary particle's density deviation and velocity into its record and its
// interaction inputs (hot0's velocity, hot1's density and pressure); reads only fluid entries
// of hot0/hot1, writes only boundary ones: no ordering between invocations.

@group(0) @binding(1) var<uniform> S: Step;
@group(0) @binding(2) var<uniform> G: Stage;
@group(0) @binding(3) var<storage, read> skey: array<u32>;
@group(0) @binding(4) var<storage, read> starts: array<u32>;
@group(0) @binding(5) var<storage, read> normals: array<vec2<f32>>;
@group(0) @binding(6) var<storage, read_write> parts: array<Particle>;
@group(0) @binding(7) var<storage, read_write> hot0: array<vec4<f32>>;
@group(0) @binding(8) var<storage, read_write> hot1: array<vec2<f32>>;

// The ghost node of a particle at `pos` with interface vector `n` (mirrors
// solver::equations::mdbc::ghost_node).
fn ghost_node(pos: vec2<f32>, n: vec2<f32>) -> vec2<f32> {
    return pos + 2.0 * n;
}

// The boundary particle's velocity for the run's slip mode from the wall's velocity, the
// ghost's Shepard fluid velocity (has_ghost false: no fluid, the wall's velocity) and the
// interface vector n (mirrors solver::equations::mdbc::slip_velocity).
fn slip_velocity(wall: vec2<f32>, has_ghost: bool, vg: vec2<f32>, n: vec2<f32>) -> vec2<f32> {
    if (!has_ghost || K.slip == SLIP_WALL) {
        return wall;
    }
    if (K.slip == SLIP_NO_SLIP) {
        return 2.0 * wall - vg;
    }
    let len = sqrt(n.x * n.x + n.y * n.y);
    if (len == 0.0) {
        return wall;
    }
    let nh = n / len;
    let vn_g = vg.x * nh.x + vg.y * nh.y;
    let vn_w = wall.x * nh.x + wall.y * nh.y;
    // keep the tangential part, mirror the normal part about the wall's
    let vn = 2.0 * vn_w - vn_g;
    return vg + (vn - vn_g) * nh;
}

// A moving particle's interface vector and wall motion (mirrors
// solver::equations::mdbc::paddle_wall): the paddle's velocity and acceleration at the stage's
// time (t before the predictor, t + dt/2 before the corrector); a flap's rest normal rotated
// by its angle, n' = R(theta) n, and its rigid velocity theta' (r'_z, -r'_x) and acceleration
// theta'' (r'_z, -r'_x) - theta'^2 r' at r' = R(theta) (rest - hinge) (r from the cell
// difference and the f32 offsets, as paddle.wgsl).
struct Wall {
    normal: vec2<f32>,
    vel: vec2<f32>,
    acc: vec2<f32>,
}

fn paddle_wall(rc: vec2<i32>, ro: vec2<f32>, n: vec2<f32>) -> Wall {
    let first = G.stage == 0u;
    let om = select(S.half_vel, S.start_vel, first);
    let al = select(S.half_acc, S.start_acc, first);
    if (S.flap == 0u) {
        return Wall(n, vec2<f32>(om, 0.0), vec2<f32>(al, 0.0));
    }
    let th = select(S.half_off, S.start_off, first);
    let c = cos(th);
    let s = sin(th);
    let hc = vec2<i32>(S.hinge_cx, S.hinge_cz);
    let r = vec2<f32>(rc - hc) * K.cell + (ro - vec2<f32>(S.hinge_ox, S.hinge_oz));
    let rp = vec2<f32>(r.x * c + r.y * s, -r.x * s + r.y * c);
    let np = vec2<f32>(n.x * c + n.y * s, -n.x * s + n.y * c);
    let w = vec2<f32>(rp.y, -rp.x);
    return Wall(np, om * w, al * w - om * om * rp);
}

// det of the matrix with columns a, b, c.
fn det3(a: vec3<f32>, b: vec3<f32>, c: vec3<f32>) -> f32 {
    return dot(a, cross(b, c));
}

// The infinity norm (largest absolute row sum) of the matrix with rows a, b, c.
fn inf_norm_rows(a: vec3<f32>, b: vec3<f32>, c: vec3<f32>) -> f32 {
    let s = vec3<f32>(dot(abs(a), vec3<f32>(1.0)), dot(abs(b), vec3<f32>(1.0)), dot(abs(c), vec3<f32>(1.0)));
    return max(s.x, max(s.y, s.z));
}

// The `clone` form (mirrors solver::equations::mdbc::clone_pressure): the ghost's density
// deviation from the corrected system (columns c0, c1, c2, deviation right-hand side rhs)
// where its kernel sum is at least MDBC_CLONE_SUM_MIN, |det| >= MDBC_DET_MIN and
// dp^2 |A|_inf |A^-1|_inf <= MDBC_CLONE_COND_MAX, else Shepard's (at least 0 where the kernel
// sum is small); its pressure carried along rho0 (g - a_wall) . n_hat over
// (r_a - r_g) . n_hat = -2 |n|; the particle's density deviation from the Tait law (its
// inverse by the series of hydrostatic_ratio_minus_one).
fn clone_deviation(c0: vec3<f32>, c1: vec3<f32>, c2: vec3<f32>, rhs: vec3<f32>,
                   n: vec2<f32>, wall_acc: vec2<f32>) -> f32 {
    let shepard = c0.x;
    var dev_g = rhs.x / shepard;
    let det = det3(c0, c1, c2);
    var corrected = false;
    if (shepard >= MDBC_CLONE_SUM_MIN && abs(det) >= MDBC_DET_MIN) {
        // rows of the matrix and of its inverse (the inverse's rows: cross products of columns)
        let r0 = vec3<f32>(c0.x, c1.x, c2.x);
        let r1 = vec3<f32>(c0.y, c1.y, c2.y);
        let r2 = vec3<f32>(c0.z, c1.z, c2.z);
        let i0 = cross(c1, c2) / det;
        let i1 = cross(c2, c0) / det;
        let i2 = cross(c0, c1) / det;
        let cond = K.dp * K.dp * inf_norm_rows(r0, r1, r2) * inf_norm_rows(i0, i1, i2);
        let x = det3(rhs, c1, c2) / det;
        if (cond <= MDBC_CLONE_COND_MAX && finite_bits(x)) {
            dev_g = x;
            corrected = true;
        }
    }
    if (!corrected && shepard < MDBC_CLONE_SUM_MIN) {
        dev_g = max(dev_g, 0.0);
    }
    let len = sqrt(n.x * n.x + n.y * n.y);
    var carried = 0.0;
    if (len > 0.0) {
        let nh = n / len;
        carried = K.rho0 * (-wall_acc.x * nh.x - (K.g + wall_acc.y) * nh.y) * (-2.0 * len);
    }
    let p = tait_pressure_delta(dev_g) + carried;
    if (p <= -K.b) {
        return 0.0;
    }
    return K.rho0 * hydrostatic_ratio_minus_one(p / K.b, K.inv_gamma);
}

@compute @workgroup_size(256)
fn main(inv: Invocation) {
    let i = invocation_index(inv);
    if (i >= S.n_alive) {
        return;
    }
    if ((skey[i] & 1u) == 1u) {
        return;
    }
    let tag = parts[i].tag;
    let kind = kind_of(tag);
    if (kind != FIXED && kind != MOVING) {
        return;
    }
    var nv = normals[tag & ID_MASK];
    var wall = vec2<f32>(0.0);
    var wall_acc = vec2<f32>(0.0);
    if (kind == MOVING) {
        let w = paddle_wall(parts[i].rest_cell, parts[i].rest_off, nv);
        nv = w.normal;
        wall = w.vel;
        wall_acc = w.acc;
    }
    if (dot(nv, nv) >= K.support2) {
        // deeper than the kernel's support behind its interface: no fluid within 2h; what a
        // particle without fluid gets (rho0, the wall's velocity), as on the CPU
        parts[i].rho = 0.0;
        parts[i].vel = wall;
        hot0[i] = vec4<f32>(hot0[i].xy, wall);
        hot1[i] = vec2<f32>(K.rho0, 0.0);
        return;
    }
    let cell = parts[i].cell;
    let off = parts[i].off;
    // the ghost's cell, clamped into the grid (CellList::coords), and the particle and its
    // ghost in that cell's frame
    let gcell = cell + vec2<i32>(floor(ghost_node(off, nv) / K.cell));
    let gx = clamp(gcell.x, 0, K.nx - 1);
    let gz = clamp(gcell.y, 0, K.nz - 1);
    let rel = off + vec2<f32>(cell - vec2<i32>(gx, gz)) * K.cell;
    let gr = ghost_node(rel, nv);
    let z0 = max(gz - 1, 0);
    let z1 = min(gz + 1, K.nz - 1);
    let x0 = max(gx - 1, 0);
    let x1 = min(gx + 1, K.nx - 1);
    // the system's columns and the deviation right-hand side
    var c0 = vec3<f32>(0.0);
    var c1 = vec3<f32>(0.0);
    var c2 = vec3<f32>(0.0);
    var rhs = vec3<f32>(0.0);
    var vel = vec2<f32>(0.0);
    for (var z = z0; z <= z1; z++) {
        for (var x = x0; x <= x1; x++) {
            let cc = u32(z * K.nx + x);
            let shift = vec2<f32>(f32(x - gx), f32(z - gz)) * K.cell;
            let b1 = starts[2u * cc + 2u];
            for (var b = starts[2u * cc + 1u]; b < b1; b++) {
                let h0 = hot0[b];
                let d = h0.xy + shift - gr;
                let r2 = d.x * d.x + d.y * d.y;
                if (r2 >= K.support2) {
                    continue;
                }
                let r = sqrt(r2);
                let w = wendland_w(r);
                if (w <= 0.0) {
                    continue;
                }
                // grad_g W_gb = F(r) (r_g - r_b) = -F d
                let f = grad_factor(r);
                let row = vec3<f32>(w, -f * d.x, -f * d.y);
                let rb = hot1[b].x;
                let v = K.mass / rb;
                c0 += v * row;
                c1 += (v * d.x) * row;
                c2 += (v * d.y) * row;
                rhs += (v * (rb - K.rho0)) * row;
                vel += (v * w) * h0.zw;
            }
        }
    }
    let shepard = c0.x;
    var dev = 0.0;
    var vg = vec2<f32>(0.0);
    let has_ghost = shepard > 0.0;
    if (has_ghost && K.mdbc_clone == 1u) {
        vg = vel / shepard;
        dev = clone_deviation(c0, c1, c2, rhs, nv, wall_acc);
    } else if (has_ghost) {
        vg = vel / shepard;
        dev = rhs.x / shepard;
        let det = det3(c0, c1, c2);
        if (abs(det) >= MDBC_DET_MIN) {
            let x = vec3<f32>(det3(rhs, c1, c2), det3(c0, rhs, c2), det3(c0, c1, rhs)) / det;
            let back = rel - gr;
            let e = x.x + x.y * back.x + x.z * back.y;
            if (finite_bits(e)) {
                dev = e;
            }
        }
    }
    // clamped to rho0 as DBC's (see cpu_pass)
    dev = max(dev, 0.0);
    let v = slip_velocity(wall, has_ghost, vg, nv);
    parts[i].rho = dev;
    parts[i].vel = v;
    hot0[i] = vec4<f32>(hot0[i].xy, v);
    hot1[i] = vec2<f32>(K.rho0 + dev, tait_pressure_delta(dev));
}
