// Shifting pass (docs/physics.md §5.3; mirrors solver::equations::shifting::shift), after the
// corrector on buffer A: a fluid particle moves by dr = -A h |v| dt grad C, grad C and the
// position divergence div r being the sums the corrector's interaction pass wrote
// (sums[i] = (grad C, div r, 0)); where div r < K.shift_surface (the free surface) only the part
// of dr perpendicular to grad C is kept; a shift that would leave the domain is not applied.

@group(0) @binding(1) var<uniform> S: Step;
@group(0) @binding(2) var<storage, read_write> parts: array<Particle>;
@group(0) @binding(3) var<storage, read> sums: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(inv: Invocation) {
    let i = invocation_index(inv);
    if (i >= S.n_alive) {
        return;
    }
    var p = parts[i];
    if (kind_of(p.tag) != FLUID) {
        return;
    }
    let s = sums[i];
    let gx = s.x;
    let gz = s.y;
    let speed = sqrt(p.vel.x * p.vel.x + p.vel.y * p.vel.y);
    let d = K.shift_a * speed * S.dt;
    var sx = -d * gx;
    var sz = -d * gz;
    if (s.z < K.shift_surface) {
        let g2 = gx * gx + gz * gz;
        if (g2 > 0.0) {
            let along = (sx * gx + sz * gz) / g2;
            sx -= along * gx;
            sz -= along * gz;
        }
    }
    let q = renormalize(p.cell, p.off + vec2<f32>(sx, sz));
    if (inside_domain(q.cell, q.off)) {
        p.cell = q.cell;
        p.off = q.off;
        parts[i] = p;
    }
}
