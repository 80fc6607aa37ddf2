// Interaction pass (docs/physics.md §4), the fused per-particle walk over the 3 x 3 cells
// around each particle, mirroring solver::equations::interaction line for line:
// - fluid particle a: acceleration (gravity excluded) from pressure (p_a + p_b)/(rho_a rho_b)
//   (along (L_a + L_b)/2 grad W with the kernel gradient correction, kgc.wgsl)
//   and Monaghan viscosity (plus a laminar term where K.lam is not 0: Monaghan-Cleary-Gingold's
//   or Lo & Shao's, K.lam_form), over
//   fluid and boundary neighbours; density rate
//   sum_b m_b (rho_a / rho_b) v_ab . grad_a W_ab, plus the selected density diffusion over fluid
//   neighbours (none for molteni / fourtakas when a boundary particle is within 2h);
// - boundary particle: continuity over fluid neighbours only, no acceleration.
// The time-step maxima (|a|^2, |v|^2 over fluid, (v_ab . r_ab)/(r^2 + eta^2) at least 0) and a
// non-finite flag are reduced in workgroup memory and then with atomicMax on their u32 bit
// patterns into stats[4 stage ..]: the reductions for the time step.

@group(0) @binding(1) var<uniform> S: Step;
@group(0) @binding(2) var<uniform> G: Stage;
@group(0) @binding(3) var<storage, read> hot0: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> hot1: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read> skey: array<u32>;
@group(0) @binding(6) var<storage, read> starts: array<u32>;
@group(0) @binding(7) var<storage, read_write> rates: array<vec4<f32>>;
@group(0) @binding(8) var<storage, read_write> stats: array<atomic<u32>>;
// shifting sums (grad C, div r, 0) of the corrector's pass, where K.shift_a != 0
@group(0) @binding(9) var<storage, read_write> shift: array<vec4<f32>>;
// the kernel gradient correction's L (xx, xz, zz, 0) per sorted particle (kgc.wgsl), read
// where K.kgc_hi > 0
@group(0) @binding(10) var<storage, read> kgc: array<vec4<f32>>;

struct Acc {
    ax: f32,
    az: f32,
    ar: f32,
    dd: f32,
    visc: f32,
    near_wall: bool,
    gx: f32,           // shifting: sum F r_ab / rho_b (x, z), sum F r^2 / rho_b
    gz: f32,
    div: f32,
}

// Fluid particle a against the neighbours b in [b0, b1) (fluid ones if fb), `s` being a's
// offset shifted into their cell's frame; with sums, the shifting sums too; `la` a's kernel
// gradient correction matrix (used where K.kgc_hi > 0).
fn pairs(acc: ptr<function, Acc>, b0: u32, b1: u32, fb: bool, s: vec2<f32>, va: vec2<f32>,
         ra: f32, pa: f32, ira: f32, sums: bool, la: vec3<f32>) {
    for (var b = b0; b < b1; b++) {
        let h0 = hot0[b];
        let d = pair_offset(h0, s);
        if (d.z >= K.support2) {
            continue;
        }
        let dx = d.x;
        let dz = d.y;
        let r2 = d.z;
        if (!fb) {
            (*acc).near_wall = true;
        }
        let h1 = hot1[b];
        let fac = grad_factor(sqrt(r2));
        let frx = fac * dx;
        let frz = fac * dz;
        let dvx = va.x - h0.z;
        let dvz = va.y - h0.w;
        let rb = h1.x;
        let irb = 1.0 / rb;
        let inv_r2e = 1.0 / (r2 + K.eta2);
        let dot_rr2 = (dvx * dx + dvz * dz) * inv_r2e;
        (*acc).visc = max((*acc).visc, dot_rr2);
        var pressure = (pa + h1.y) * ira * irb;
        if (K.kgc_hi > 0.0) {
            // the pressure term along (L_a + L_b)/2 grad W (docs/physics.md §4.1.1), the
            // viscous terms along grad W
            let sm = 0.5 * (la + kgc[b].xyz);
            (*acc).ax -= pressure * (sm.x * frx + sm.y * frz);
            (*acc).az -= pressure * (sm.y * frx + sm.z * frz);
            pressure = 0.0;
        }
        let term = momentum_term(pressure, dot_rr2, ra, rb);
        (*acc).ax -= term * frx;
        (*acc).az -= term * frz;
        // Lo & Shao's laminar term, per m_b
        let lam = lo_shao_factor(fac * r2, inv_r2e, ra, rb);
        if (lam != 0.0) {
            (*acc).ax += lam * dvx;
            (*acc).az += lam * dvz;
        }
        (*acc).ar += (dvx * frx + dvz * frz) * irb;
        if (sums) {
            (*acc).gx += frx * irb;
            (*acc).gz += frz * irb;
            (*acc).div += fac * r2 * irb;
        }
        if (fb) {
            if (K.diffusion == DIFF_MOLTENI) {
                (*acc).dd += (ra * irb - 1.0) * fac * r2 * inv_r2e;
            } else if (K.diffusion == DIFF_FOURTAKAS || K.diffusion == DIFF_FOURTAKAS_FULL) {
                let rho_h = K.rho0 * hydrostatic_ratio_minus_one(K.kg * dz, K.inv_gamma);
                (*acc).dd += ((rb - ra) - rho_h) * fac * r2 * irb * inv_r2e;
            }
        }
    }
}

var<workgroup> red: array<vec4<u32>, 256>;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32) {
    let i = flat_index(wid, nwg, lid);
    var mine = vec4<u32>(0u);
    if (i < S.n_alive) {
        let key = skey[i];
        let c = key_cell(key);
        let ha = hot0[i];
        let oa = ha.xy;
        let va = ha.zw;
        let ra = hot1[i].x;
        let block = cell_block(c);
        let sums = K.shift_a != 0.0 && G.stage == 1u;
        if ((key & 1u) == 1u) {
            let pa = hot1[i].y;
            let ira = 1.0 / ra;
            var la = vec3<f32>(1.0, 0.0, 1.0);
            if (K.kgc_hi > 0.0) {
                la = kgc[i].xyz;
            }
            var acc = Acc(0.0, 0.0, 0.0, 0.0, 0.0, false, 0.0, 0.0, 0.0);
            for (var z = block.y; z <= block.w; z++) {
                for (var x = block.x; x <= block.z; x++) {
                    let cc = u32(z * K.nx + x);
                    let s = cell_shift(oa, c, x, z);
                    pairs(&acc, starts[2u * cc], starts[2u * cc + 1u], false, s, va, ra, pa, ira, sums,
                          la);
                    pairs(&acc, starts[2u * cc + 1u], starts[2u * cc + 2u], true, s, va, ra, pa, ira,
                          sums, la);
                }
            }
            var dr = K.mass * ra * acc.ar;
            if (K.diffusion != DIFF_NONE && (K.diffusion == DIFF_FOURTAKAS_FULL || !acc.near_wall)) {
                if (K.diffusion == DIFF_MOLTENI) {
                    dr += K.ddt * K.mass * acc.dd;
                } else {
                    dr -= K.ddt * K.mass * acc.dd;
                }
            }
            let a = vec2<f32>(K.mass * acc.ax, K.mass * acc.az);
            rates[i] = vec4<f32>(a, dr, 0.0);
            if (sums) {
                shift[i] = vec4<f32>(K.mass * acc.gx, K.mass * acc.gz, -K.mass * acc.div, 0.0);
            }
            let ok = finite_bits(a.x) && finite_bits(a.y) && finite_bits(dr);
            mine = vec4<u32>(max_key(a.x * a.x + a.y * a.y), max_key(va.x * va.x + va.y * va.y),
                             max_key(acc.visc), select(1u, 0u, ok));
        } else {
            var ar = 0.0;
            for (var z = block.y; z <= block.w; z++) {
                for (var x = block.x; x <= block.z; x++) {
                    let cc = u32(z * K.nx + x);
                    let s = cell_shift(oa, c, x, z);
                    let b1 = starts[2u * cc + 2u];
                    for (var b = starts[2u * cc + 1u]; b < b1; b++) {
                        let h0 = hot0[b];
                        let d = pair_offset(h0, s);
                        if (d.z >= K.support2) {
                            continue;
                        }
                        let fac = grad_factor(sqrt(d.z));
                        let dvx = va.x - h0.z;
                        let dvz = va.y - h0.w;
                        ar += (dvx * d.x + dvz * d.y) * fac / hot1[b].x;
                    }
                }
            }
            let dr = K.mass * ra * ar;
            rates[i] = vec4<f32>(0.0, 0.0, dr, 0.0);
            if (sums) {
                shift[i] = vec4<f32>(0.0);
            }
            mine = vec4<u32>(0u, 0u, 0u, select(1u, 0u, finite_bits(dr)));
        }
    }
    red[lid] = mine;
    workgroupBarrier();
    for (var s = WG / 2u; s > 0u; s = s >> 1u) {
        if (lid < s) {
            red[lid] = max(red[lid], red[lid + s]);
        }
        workgroupBarrier();
    }
    if (lid == 0u) {
        let r = red[0];
        let base = 4u * G.stage;
        if (r.x > 0u) { atomicMax(&stats[base], r.x); }
        if (r.y > 0u) { atomicMax(&stats[base + 1u], r.y); }
        if (r.z > 0u) { atomicMax(&stats[base + 2u], r.z); }
        if (r.w > 0u) { atomicMax(&stats[base + 3u], r.w); }
    }
}
