// Cell index pass: the bucket key of each particle (2 cell + fluid, cells row-major with x
// fastest, particles outside the grid clamped into the edge cells, removed ones in the last
// bucket) and its rank within the bucket from an atomic counter (the counting sort's
// histogram). Mirrors solver::equations::neighbours::CellList::sort's keys.

@group(0) @binding(1) var<uniform> S: Step;
@group(0) @binding(2) var<uniform> G: Stage;
@group(0) @binding(3) var<storage, read> parts: array<Particle>;
@group(0) @binding(4) var<storage, read_write> keys: array<u32>;
@group(0) @binding(5) var<storage, read_write> ranks: array<u32>;
@group(0) @binding(6) var<storage, read_write> counts: array<atomic<u32>>;

fn bucket_key(p: Particle) -> u32 {
    let kind = kind_of(p.tag);
    if (kind == REMOVED) {
        return K.removed_key;
    }
    let cx = clamp(p.cell.x, 0, K.nx - 1);
    let cz = clamp(p.cell.y, 0, K.nz - 1);
    return 2u * u32(cz * K.nx + cx) + select(0u, 1u, kind == FLUID);
}

@compute @workgroup_size(256)
fn main(inv: Invocation) {
    let i = invocation_index(inv);
    if (i >= sorted_count(S, G)) {
        return;
    }
    let k = bucket_key(parts[i]);
    keys[i] = k;
    ranks[i] = atomicAdd(&counts[k], 1u);
}
