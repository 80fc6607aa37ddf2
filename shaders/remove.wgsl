// Removal pass (after the corrector): a fluid particle outside the domain (or with a
// non-finite position) or with its density outside [rho_min, rho_max] (or non-finite) is
// tagged REMOVED, counted in stats[8] and recorded; the next sort drops it. The domain test is
// done on cell + offset, exact to the offset's f32 rounding.

struct Record {
    id: u32,
    reason: u32,       // 1 out of domain, 2 density (as solver::equations::integration)
    cell: vec2<i32>,
    off: vec2<f32>,
    rho: f32,          // rho - rho0
    _pad: u32,
}

@group(0) @binding(1) var<uniform> S: Step;
@group(0) @binding(2) var<storage, read_write> parts: array<Particle>;
@group(0) @binding(3) var<storage, read_write> stats: array<atomic<u32>>;
@group(0) @binding(4) var<storage, read_write> records: array<Record>;

@compute @workgroup_size(256)
fn main(inv: Invocation) {
    let i = invocation_index(inv);
    if (i >= S.n_alive) {
        return;
    }
    let p = parts[i];
    if (kind_of(p.tag) != FLUID) {
        return;
    }
    let finite = finite_bits(p.off.x) && finite_bits(p.off.y);
    let inside = finite && inside_domain(p.cell, p.off);
    let dens_ok = finite_bits(p.rho) && p.rho >= K.drho_min && p.rho <= K.drho_max;
    var reason = 0u;
    if (!inside) {
        reason = 1u;
    } else if (!dens_ok) {
        reason = 2u;
    }
    if (reason == 0u) {
        return;
    }
    parts[i].tag = (p.tag & ID_MASK) | (REMOVED << 30u);
    let k = atomicAdd(&stats[8], 1u);
    records[k] = Record(p.tag & ID_MASK, reason, p.cell, p.off, p.rho, 0u);
}
