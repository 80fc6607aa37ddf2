// The kernel gradient correction's matrices (docs/physics.md §4.1.1; mirrors
// solver::equations::interaction::kgc), before each interaction pass when the case asks for
// `gradient_correction: kgc`: for fluid particle a,
//   M_a = sum_b V_b (r_b - r_a) x grad_a W_ab   over fluid and boundary neighbours, V_b = m / rho_b
//   L_a = w M_a^-1 + (1 - w) I,
// w rising linearly from 0 to 1 as M_a's least eigenvalue goes from K.kgc_lo to K.kgc_hi (a
// truncated support keeps the plain gradient); boundary particles keep L = I. Written as
// (xx, xz, zz, 0) per sorted particle for the interaction pass that follows.

// the matrices written here; then the sort's output, as the interaction pass reads it
@group(0) @binding(7) var<storage, read_write> kgc: array<vec4<f32>>;
@group(0) @binding(1) var<uniform> S: Step;
@group(0) @binding(3) var<storage, read> hot0: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> hot1: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read> skey: array<u32>;
@group(0) @binding(6) var<storage, read> starts: array<u32>;

// L from M = (xx, xz, zz) and the blend on M's least eigenvalue (kgc::correction).
fn correction(m: vec3<f32>) -> vec3<f32> {
    let half = 0.5 * (m.x - m.z);
    let least = 0.5 * (m.x + m.z) - sqrt(half * half + m.y * m.y);
    let w = clamp((least - K.kgc_lo) / (K.kgc_hi - K.kgc_lo), 0.0, 1.0);
    let det = m.x * m.z - m.y * m.y;
    // w > 0 means least > lo >= 0, so det > 0; `!(det > 0)` also catches NaN
    if (w == 0.0 || !(det > 0.0)) {
        return vec3<f32>(1.0, 0.0, 1.0);
    }
    let inv = vec3<f32>(m.z / det, -m.y / det, m.x / det);
    return vec3<f32>(w * inv.x + (1.0 - w), w * inv.y, w * inv.z + (1.0 - w));
}

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = flat_index(wid, nwg, lid);
    if (i >= S.n_alive) {
        return;
    }
    let key = skey[i];
    var l = vec3<f32>(1.0, 0.0, 1.0);
    if ((key & 1u) == 1u) {
        let c = key_cell(key);
        let oa = hot0[i].xy;
        let block = cell_block(c);
        var m = vec3<f32>(0.0);
        for (var z = block.y; z <= block.w; z++) {
            for (var x = block.x; x <= block.z; x++) {
                let cc = u32(z * K.nx + x);
                let s = cell_shift(oa, c, x, z);
                // the cell's boundary particles, then its fluid ones
                let b1 = starts[2u * cc + 2u];
                for (var b = starts[2u * cc]; b < b1; b++) {
                    let d = pair_offset(hot0[b], s);
                    if (d.z >= K.support2) {
                        continue;
                    }
                    // (r_b - r_a) x grad_a W = -r_ab x (F r_ab)
                    let f = grad_factor(sqrt(d.z)) / hot1[b].x;
                    m -= f * vec3<f32>(d.x * d.x, d.x * d.y, d.y * d.y);
                }
            }
        }
        l = correction(K.mass * m);
    }
    kgc[i] = vec4<f32>(l, 0.0);
}
