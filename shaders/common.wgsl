// Shared WGSL of every pass: the run's constants, the particle record, the Wendland kernel and
// the Tait equation of state (mirrors of flume_core::kernel and flume_core::eos), positions as
// an integer cell plus an f32 offset, the 2-D dispatch index and the bit-pattern maxima.
// Each pass's source is this file followed by the pass's own file.

// Invocations per workgroup of every 1-D pass (the Rust side's `WG`).
const WG: u32 = 256u;

// Particle kinds in the top two bits of `tag` (the low 30 bits are the id).
const FLUID: u32 = 0u;
const FIXED: u32 = 1u;
const MOVING: u32 = 2u;
// A fluid particle removed in this step; it sorts to the end and is dropped.
const REMOVED: u32 = 3u;
const ID_MASK: u32 = 0x3fffffffu;

// Density diffusion terms (Consts.diffusion).
const DIFF_NONE: u32 = 0u;
const DIFF_MOLTENI: u32 = 1u;
const DIFF_FOURTAKAS: u32 = 2u;
const DIFF_FOURTAKAS_FULL: u32 = 3u;

// Forms of the laminar viscosity (Consts.lam_form; Rust: step::LamForm).
const LAM_MCG: u32 = 0u;
const LAM_LO_SHAO: u32 = 1u;

// Boundary conditions (Consts.boundary; Rust: device::layout::BC_*).
const BC_DBC: u32 = 0u;
const BC_MDBC: u32 = 1u;

// mDBC slip modes (Consts.slip; Rust: device::layout::SLIP_*, mirrors flume_core::case::Slip).
const SLIP_WALL: u32 = 0u;
const SLIP_NO_SLIP: u32 = 1u;
const SLIP_FREE_SLIP: u32 = 2u;

// mDBC: |det| of the corrected system below which the Shepard value is used (mirrors
// solver::equations::mdbc::DET_MIN; checked by a test).
const MDBC_DET_MIN: f32 = 1e-3;
// mirror solver::equations::mdbc::CLONE_SUM_MIN and CLONE_COND_MAX (the `clone` form)
const MDBC_CLONE_SUM_MIN: f32 = 0.1;
const MDBC_CLONE_COND_MAX: f32 = 50.0;

// The run's constants (f32 conversions of SimParams; Rust: device::layout::ConstsUniform).
struct Consts {
    alpha_d: f32,      // Wendland 7 / (4 pi h^2)
    grad_coef: f32,    // -5 alpha_d / h^2
    inv_h: f32,        // 1 / h
    support2: f32,     // (2h)^2
    eta2: f32,         // 0.01 h^2
    mass: f32,         // rho0 dp^2
    visc: f32,         // 2 alpha c0 h
    cell: f32,         // cell side 2h
    ddt: f32,          // 2 h delta c0
    rho0: f32,
    kg: f32,           // rho0 g / B
    inv_gamma: f32,
    b: f32,            // Tait B
    gamma7: u32,       // 1: gamma = 7 (explicit multiplications), 0: pow
    gamma: f32,
    diffusion: u32,
    nx: i32,           // cells along x
    nz: i32,           // cells along z
    max_cell_x: i32,   // the domain's upper corner as cell + offset
    max_cell_z: i32,
    max_off_x: f32,
    max_off_z: f32,
    drho_min: f32,     // rho_min - rho0
    drho_max: f32,     // rho_max - rho0
    g: f32,            // gravity magnitude, acting in -z
    removed_key: u32,  // 2 ncell: the bucket of removed particles
    boundary: u32,     // BC_DBC or BC_MDBC
    slip: u32,         // mDBC: SLIP_WALL, SLIP_NO_SLIP or SLIP_FREE_SLIP
    mdbc_clone: u32,   // mDBC: 1: the `clone` form (solver::equations::mdbc::clone_pressure)
    dp: f32,           // particle spacing (scales the clone form's condition number)
    lam: f32,          // the laminar viscosity term: 16 nu (LAM_MCG) or 4 nu (LAM_LO_SHAO); 0: none
    shift_a: f32,      // shifting: A h (0: no shifting)
    shift_surface: f32, // shifting: the free surface's threshold on div r
    lam_form: u32,     // LAM_MCG or LAM_LO_SHAO
    damp_start: f32,   // damping zone: its start, from the grid's origin [m]
    damp_inv_len: f32, // damping zone: 1 / (end - start) [1/m]
    damp_rate: f32,    // damping zone: sigma_max [1/s] (0: no zone)
    kgc_lo: f32,       // kernel gradient correction: the blend's ends on M's least eigenvalue
    kgc_hi: f32,       // (0: no correction)
    _c6: u32,
}

// What changes per step (Rust: device::layout::StepUniform).
struct Step {
    dt: f32,
    half_dt: f32,
    n_slots: u32,      // particles in the buffers before the first sort (removed included)
    n_alive: u32,      // particles kept by the first sort
    half_cell: i32,    // paddle displacement at t + dt/2 as cell + offset
    half_off: f32,
    half_vel: f32,
    start_vel: f32,    // paddle velocity at t (mDBC's wall velocity before the predictor)
    full_cell: i32,    // paddle displacement at t + dt
    full_off: f32,
    full_vel: f32,
    start_acc: f32,    // paddle acceleration at t (mDBC clone form, before the predictor)
    half_acc: f32,     // at t + dt/2 (before the corrector)
    flap: u32,         // 1: a flap (docs/physics.md §8.6.2): half_off/full_off hold its angle
                       // [rad], half_vel/full_vel its angular velocity, the cells 0
    hinge_cx: i32,     // the flap's hinge as cell + offset
    hinge_cz: i32,
    hinge_ox: f32,
    hinge_oz: f32,
    start_off: f32,    // a flap's angle at t (mDBC's normals before the predictor), 0 for a piston
    settle_rate: f32,  // the settling's relaxation rate before t = 0 [1/s] (0: none)
    _p7: u32,
    _p8: u32,
    _p9: u32,
    _p10: u32,
}

// Which half step (0: predictor, 1: corrector) a pass serves.
struct Stage {
    stage: u32,
    _p0: u32,
    _p1: u32,
    _p2: u32,
}

// One particle (80 bytes; Rust: device::layout::Particle). Position = origin + cell * side + off,
// off in [0, side): f32 offsets keep ~1e-8 m resolution anywhere in the flume.
struct Particle {
    cell: vec2<i32>,
    off: vec2<f32>,
    vel: vec2<f32>,
    rho: f32,          // rho - rho0 [kg/m^3]
    tag: u32,          // id | kind << 30
    pre_cell: vec2<i32>,
    pre_off: vec2<f32>,
    pre_vel: vec2<f32>,
    pre_rho: f32,
    _pad: u32,
    rest_cell: vec2<i32>,
    rest_off: vec2<f32>,
}

// Every pass binds the constants at group 0, binding 0.
@group(0) @binding(0) var<uniform> K: Consts;

// The cell (x, z) of a sorted key (2 * cell index, + 1 for a fluid particle).
fn key_cell(key: u32) -> vec2<i32> {
    let c = i32(key >> 1u);
    return vec2<i32>(c % K.nx, c / K.nx);
}

// The 3 x 3 block of cells around cell `c`, clipped to the grid: (x0, z0, x1, z1).
fn cell_block(c: vec2<i32>) -> vec4<i32> {
    return vec4<i32>(max(c - 1, vec2<i32>(0)), min(c + 1, vec2<i32>(K.nx - 1, K.nz - 1)));
}

// Offset `o` in cell `c` seen in the frame of cell (x, z).
fn cell_shift(o: vec2<f32>, c: vec2<i32>, x: i32, z: i32) -> vec2<f32> {
    return vec2<f32>(o.x - f32(x - c.x) * K.cell, o.y - f32(z - c.y) * K.cell);
}

// The offset of a, at `s` in the frame of neighbour b's cell, from b (`h0`: b's hot0 entry):
// (dx, dz, dx^2 + dz^2).
fn pair_offset(h0: vec4<f32>, s: vec2<f32>) -> vec3<f32> {
    let dx = s.x - h0.x;
    let dz = s.y - h0.y;
    return vec3<f32>(dx, dz, dx * dx + dz * dz);
}

fn kind_of(tag: u32) -> u32 {
    return tag >> 30u;
}

// The flat invocation index of a 1-D pass dispatched as a 2-D grid of workgroups.
fn flat_index(wid: vec3<u32>, nwg: vec3<u32>, lid: u32) -> u32 {
    return (wid.y * nwg.x + wid.x) * WG + lid;
}

// Wendland kernel value at distance r (mirrors flume_core::kernel::Wendland::w).
fn wendland_w(r: f32) -> f32 {
    let q = r * K.inv_h;
    if (q >= 2.0) {
        return 0.0;
    }
    let a = 1.0 - q / 2.0;
    let a2 = a * a;
    return K.alpha_d * a2 * a2 * (2.0 * q + 1.0);
}

// Gradient factor F(r), grad_a W_ab = F r_ab (mirrors Wendland::grad_factor).
fn grad_factor(r: f32) -> f32 {
    let q = r * K.inv_h;
    if (q >= 2.0) {
        return 0.0;
    }
    let a = 1.0 - q / 2.0;
    return K.grad_coef * a * a * a;
}

// Tait pressure B ((rho/rho0)^gamma - 1) from the density deviation d = rho - rho0 (mirrors
// flume_core::eos::tait_pressure). For gamma = 7, (1 + e)^7 - 1 with e = d / rho0 is expanded
// as e (7 + 21 e + 35 e^2 + 35 e^3 + 21 e^4 + 7 e^5 + e^6) by explicit multiplications: no pow
// (about 0.5 Pa of error here) and no cancellation in the "- 1".
fn tait_pressure_delta(d: f32) -> f32 {
    let e = d / K.rho0;
    if (K.gamma7 == 1u) {
        let poly = 7.0 + e * (21.0 + e * (35.0 + e * (35.0 + e * (21.0 + e * (7.0 + e)))));
        return K.b * e * poly;
    }
    return K.b * (pow(1.0 + e, K.gamma) - 1.0);
}

// (1 + x)^a - 1 by its Taylor series to x^4, for Fourtakas' hydrostatic density difference
// (mirrors flume_core::eos::hydrostatic_ratio_minus_one: |x| stays below 0.02 within a support).
fn hydrostatic_ratio_minus_one(x: f32, a: f32) -> f32 {
    let c2 = a * (a - 1.0) / 2.0;
    let c3 = c2 * (a - 2.0) / 3.0;
    let c4 = c3 * (a - 3.0) / 4.0;
    return x * (a + x * (c2 + x * (c3 + x * c4)));
}

// A position (cell, offset) with the offset brought back into [0, side).
struct CellPos {
    cell: vec2<i32>,
    off: vec2<f32>,
}

fn renormalize(cell: vec2<i32>, off: vec2<f32>) -> CellPos {
    let k = floor(off / K.cell);
    var c = cell + vec2<i32>(k);
    var o = off - k * K.cell;
    // rounding can leave o at -0 .. side: fix each axis once
    if (o.x >= K.cell) { o.x -= K.cell; c.x += 1; }
    if (o.y >= K.cell) { o.y -= K.cell; c.y += 1; }
    if (o.x < 0.0) { o.x += K.cell; c.x -= 1; }
    if (o.y < 0.0) { o.y += K.cell; c.y -= 1; }
    return CellPos(c, o);
}

// The momentum equation's factor of grad W for fluid a and neighbour b (docs/physics.md §4):
// `pressure` = (p_a + p_b) / (rho_a rho_b), less the artificial viscosity where the pair
// approaches and, for the MCG laminar form, the laminar term; dot_rr2 = v_ab . r_ab /
// (r^2 + eta^2). The interaction and the loads on bodies share it.
fn momentum_term(pressure: f32, dot_rr2: f32, ra: f32, rb: f32) -> f32 {
    var term = pressure;
    if (dot_rr2 < 0.0) {
        term -= K.visc * dot_rr2 / (ra + rb);
    }
    if (K.lam != 0.0 && K.lam_form == LAM_MCG) {
        // the artificial term's form on every pair, 16 nu for 2 alpha c0 h
        term -= K.lam * dot_rr2 / (ra + rb);
    }
    return term;
}

// Lo & Shao's laminar factor of v_ab (0 unless that form is chosen), for fac_r2 = F(r) r^2.
fn lo_shao_factor(fac_r2: f32, inv_r2e: f32, ra: f32, rb: f32) -> f32 {
    if (K.lam != 0.0 && K.lam_form == LAM_LO_SHAO) {
        return K.lam * fac_r2 * inv_r2e / (ra + rb);
    }
    return 0.0;
}

// Particle `p` moved to (cell, off), renormalized, with velocity `vel`.
fn placed(p0: Particle, cell: vec2<i32>, off: vec2<f32>, vel: vec2<f32>) -> Particle {
    var p = p0;
    let q = renormalize(cell, off);
    p.cell = q.cell;
    p.off = q.off;
    p.vel = vel;
    return p;
}

// Whether an f32 is finite, from its bits (WGSL may assume floats are finite; integers are
// reliable).
fn finite_bits(v: f32) -> bool {
    return (bitcast<u32>(v) & 0x7f800000u) != 0x7f800000u;
}

// The u32 key of a maximum: for non-negative floats the bit patterns order like the values;
// negatives give 0 and any NaN the quiet-NaN pattern, which beats every finite value and
// infinity, so a NaN wins the maximum (the blow-up flag).
fn max_key(v: f32) -> u32 {
    let b = bitcast<u32>(v);
    if ((b & 0x7fffffffu) > 0x7f800000u) {
        return 0x7fc00000u;
    }
    if ((b >> 31u) == 1u) {
        return 0u;
    }
    return b;
}

// The built-in inputs of a 1-D pass dispatched as a 2-D grid of workgroups: every pass's
// entry point takes them as one argument.
struct Invocation {
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
}

// The flat index of an invocation's workgroup in the 2-D grid.
fn workgroup_index(inv: Invocation) -> u32 {
    return inv.wid.y * inv.nwg.x + inv.wid.x;
}

// The flat invocation index (flat_index of the invocation's built-ins).
fn invocation_index(inv: Invocation) -> u32 {
    return flat_index(inv.wid, inv.nwg, inv.lid);
}

// How many particles the cell index and sort passes cover: every slot at stage 0 (the step's
// first sort, which drops the removed), else the alive ones.
fn sorted_count(s: Step, g: Stage) -> u32 {
    return select(s.n_alive, s.n_slots, g.stage == 0u);
}

// Whether a position (cell, offset) lies inside the domain [0, max] on both axes, exact to the
// offset's f32 rounding (the removal and shifting passes).
fn inside_domain(c: vec2<i32>, o: vec2<f32>) -> bool {
    let x = c.x >= 0 && (c.x < K.max_cell_x || (c.x == K.max_cell_x && o.x <= K.max_off_x));
    let z = c.y >= 0 && (c.y < K.max_cell_z || (c.y == K.max_cell_z && o.y <= K.max_off_z));
    return x && z;
}
