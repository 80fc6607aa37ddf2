// Exclusive prefix sum, multi-pass reduce-then-scan (no single-pass look-back, which can
// deadlock without forward-progress guarantees, e.g. on lavapipe and Apple GPUs):
// `reduce` sums each block of WG values into `block`; the host scans `block` recursively with
// the same two entry points; `scan` then scans each block in workgroup memory and adds its
// block's offset. Used on the bucket counts: the result is the cell start/end table
// (bucket k spans starts[k] .. starts[k + 1]).

struct ScanParams {
    n: u32,            // values in `data_in`
    has_offset: u32,   // 1: add block[workgroup] (0 for a single-block scan)
    _p0: u32,
    _p1: u32,
}

@group(0) @binding(1) var<uniform> P: ScanParams;
@group(0) @binding(2) var<storage, read> data_in: array<u32>;
@group(0) @binding(3) var<storage, read_write> data_out: array<u32>;
@group(0) @binding(4) var<storage, read_write> block: array<u32>;

var<workgroup> tmp: array<u32, 256>;

// Loads the block's value of invocation `lid` (0 past the end) into `tmp` and returns it, once
// the whole workgroup has loaded.
fn load_block(wg: u32, lid: u32) -> u32 {
    let i = wg * WG + lid;
    var v = 0u;
    if (i < P.n) {
        v = data_in[i];
    }
    tmp[lid] = v;
    workgroupBarrier();
    return v;
}

@compute @workgroup_size(256)
fn reduce(inv: Invocation) {
    let wg = workgroup_index(inv);
    let lid = inv.lid;
    load_block(wg, lid);
    for (var s = WG / 2u; s > 0u; s = s >> 1u) {
        if (lid < s) {
            tmp[lid] = tmp[lid] + tmp[lid + s];
        }
        workgroupBarrier();
    }
    if (lid == 0u && wg * WG < P.n) {
        block[wg] = tmp[0];
    }
}

@compute @workgroup_size(256)
fn scan(inv: Invocation) {
    let wg = workgroup_index(inv);
    let lid = inv.lid;
    let v = load_block(wg, lid);
    // Hillis-Steele inclusive scan.
    for (var s = 1u; s < WG; s = s << 1u) {
        var add = 0u;
        if (lid >= s) {
            add = tmp[lid - s];
        }
        workgroupBarrier();
        tmp[lid] = tmp[lid] + add;
        workgroupBarrier();
    }
    var offset = 0u;
    if (P.has_offset == 1u && wg * WG < P.n) {
        offset = block[wg];
    }
    let i = wg * WG + lid;
    if (i < P.n) {
        data_out[i] = tmp[lid] - v + offset;
    }
}
