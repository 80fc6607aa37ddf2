// Loads on named bodies (docs/physics.md §6.6; mirrors solver::equations::loads), at gauge
// times only, on the inputs of the last interaction pass (hot0, hot1, sorted keys, starts) and
// the particles of buffer A in the same sorted order.
// - `forces`: each boundary particle b of a body gets the force of its fluid neighbours a,
//   m^2 sum_a (T_ab F_ab r_ab - L_ab v_ab), T_ab = (p_a + p_b)/(rho_a rho_b) + Pi_ab, and its
//   moment about the body's point, into per[slot + id - first];
// - `reduce`: one workgroup per body sums its particles' (Fx, Fz, M) into out[body].

struct Body {
    first: u32,        // the first particle id
    count: u32,        // particles
    slot: u32,         // its first entry in `per`
    _p: u32,
    about: vec2<f32>,  // the moment point, from the grid's origin [m]
    _q: vec2<f32>,
}

@group(0) @binding(1) var<uniform> S: Step;
@group(0) @binding(2) var<storage, read> hot0: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> hot1: array<vec2<f32>>;
@group(0) @binding(4) var<storage, read> skey: array<u32>;
@group(0) @binding(5) var<storage, read> starts: array<u32>;
@group(0) @binding(6) var<storage, read> parts: array<Particle>;
@group(0) @binding(7) var<storage, read> bodies: array<Body>;
@group(0) @binding(8) var<storage, read_write> per: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read_write> out: array<vec4<f32>>;
// the kernel gradient correction's L (xx, xz, zz, 0) of the last pass (kgc.wgsl), read where
// K.kgc_hi > 0
@group(0) @binding(10) var<storage, read> kgc: array<vec4<f32>>;

@compute @workgroup_size(256)
fn forces(inv: Invocation) {
    let i = invocation_index(inv);
    if (i >= S.n_alive) {
        return;
    }
    let key = skey[i];
    if ((key & 1u) == 1u) {
        return;
    }
    let id = parts[i].tag & ID_MASK;
    var body = -1;
    for (var k = 0u; k < arrayLength(&bodies); k++) {
        if (id >= bodies[k].first && id - bodies[k].first < bodies[k].count) {
            body = i32(k);
        }
    }
    if (body < 0) {
        return;
    }
    let bd = bodies[u32(body)];
    let c = key_cell(key);
    let hb = hot0[i];
    let ob = hb.xy;
    let vb = hb.zw;
    let rb = hot1[i].x;
    let irb = 1.0 / rb;
    let pb = hot1[i].y;
    var f = vec2<f32>(0.0);
    let block = cell_block(c);
    for (var z = block.y; z <= block.w; z++) {
        for (var x = block.x; x <= block.z; x++) {
            let cc = u32(z * K.nx + x);
            let s = cell_shift(ob, c, x, z);
            let a1 = starts[2u * cc + 2u];
            for (var a = starts[2u * cc + 1u]; a < a1; a++) {
                let h0 = hot0[a];
                let d = pair_offset(h0, s);
                if (d.z >= K.support2) {
                    continue;
                }
                let r2 = d.z;
                let fac = grad_factor(sqrt(r2));
                let r = vec2<f32>(-d.x, -d.y);
                let ra = hot1[a].x;
                let dv = vec2<f32>(h0.z - vb.x, h0.w - vb.y);
                let inv_r2e = 1.0 / (r2 + K.eta2);
                let dot_rr2 = (dv.x * r.x + dv.y * r.y) * inv_r2e;
                var pressure = (hot1[a].y + pb) * (1.0 / ra) * irb;
                if (K.kgc_hi > 0.0) {
                    // the pressure part along (L_a + L_b)/2 grad W, L_b = I (interact.wgsl)
                    let sm = 0.5 * (kgc[a].xyz + vec3<f32>(1.0, 0.0, 1.0));
                    f += pressure * fac * vec2<f32>(sm.x * r.x + sm.y * r.y, sm.y * r.x + sm.z * r.y);
                    pressure = 0.0;
                }
                let term = momentum_term(pressure, dot_rr2, ra, rb);
                f += term * fac * r;
                let lam = lo_shao_factor(fac * r2, inv_r2e, ra, rb);
                if (lam != 0.0) {
                    f -= lam * dv;
                }
            }
        }
    }
    f *= K.mass * K.mass;
    let p = parts[i];
    let pos = vec2<f32>(f32(p.cell.x) * K.cell + p.off.x, f32(p.cell.y) * K.cell + p.off.y);
    let arm = pos - bd.about;
    per[bd.slot + id - bd.first] = vec4<f32>(f, arm.x * f.y - arm.y * f.x, 0.0);
}

var<workgroup> red: array<vec4<f32>, 256>;

@compute @workgroup_size(256)
fn reduce(inv: Invocation) {
    let k = workgroup_index(inv);
    let lid = inv.lid;
    var s = vec4<f32>(0.0);
    if (k < arrayLength(&bodies)) {
        let bd = bodies[k];
        for (var j = lid; j < bd.count; j += WG) {
            s += per[bd.slot + j];
        }
    }
    red[lid] = s;
    workgroupBarrier();
    for (var w = WG / 2u; w > 0u; w = w >> 1u) {
        if (lid < w) {
            red[lid] += red[lid + w];
        }
        workgroupBarrier();
    }
    if (lid == 0u && k < arrayLength(&bodies)) {
        out[k] = red[0];
    }
}
