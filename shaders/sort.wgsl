// Sort pass (the counting sort's scatter): particle i goes to starts[key] + rank, with every
// field (current, start-of-step and rest state), and the interaction's packed inputs are
// written in sorted order: offset from the particle's (clamped) grid cell corner and velocity,
// density and pressure (Tait law), and the key. Removed particles land in the last bucket.

@group(0) @binding(1) var<uniform> S: Step;
@group(0) @binding(2) var<uniform> G: Stage;
@group(0) @binding(3) var<storage, read> src: array<Particle>;
@group(0) @binding(4) var<storage, read> keys: array<u32>;
@group(0) @binding(5) var<storage, read> ranks: array<u32>;
@group(0) @binding(6) var<storage, read> starts: array<u32>;
@group(0) @binding(7) var<storage, read_write> dst: array<Particle>;
@group(0) @binding(8) var<storage, read_write> hot0: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read_write> hot1: array<vec2<f32>>;
@group(0) @binding(10) var<storage, read_write> skey: array<u32>;

@compute @workgroup_size(256)
fn main(inv: Invocation) {
    let i = invocation_index(inv);
    if (i >= sorted_count(S, G)) {
        return;
    }
    let k = keys[i];
    let j = starts[k] + ranks[i];
    let p = src[i];
    dst[j] = p;
    skey[j] = k;
    if (k == K.removed_key) {
        return;
    }
    let cg = key_cell(k);
    let off = p.off + vec2<f32>(p.cell - cg) * K.cell;
    hot0[j] = vec4<f32>(off, p.vel);
    hot1[j] = vec2<f32>(K.rho0 + p.rho, tait_pressure_delta(p.rho));
}
