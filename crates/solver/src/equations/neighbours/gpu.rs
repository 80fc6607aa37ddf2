//! The neighbour search on the GPU, mirroring the CPU cell list in this folder
//! ([`super::CellList::sort`]): the cell index pass (`shaders/cell_index.wgsl`: each particle's
//! bucket key `2 cell + fluid`, removed ones in the last bucket, and its rank in the bucket from
//! an atomic counter), the prefix scan of the bucket counts ([`super::scan`]) and the sort pass
//! (`shaders/sort.wgsl`: the counting sort's scatter to `starts[key] + rank`, moving whole
//! particle records, and the interaction's packed inputs in sorted order). Within a bucket the
//! order is whatever the atomics gave: tests compare by particle id.

use super::scan::Scan;
use crate::device::{compute_pass, slots, Gpu, Slot, StagedPass, Uniforms};

/// The cell index pass's WGSL.
pub const CELL_INDEX_SOURCE: &str = shader!("cell_index.wgsl");
/// The sort pass's WGSL.
pub const SORT_SOURCE: &str = shader!("sort.wgsl");

/// Cell index bindings: consts, step, stage, particles (read), keys, ranks, counts (atomic).
pub const CELL_INDEX_SLOTS: [Slot; 7] = slots(3, 1);

/// Sort bindings: consts, step, stage, src particles, keys, ranks, starts (read); dst
/// particles, hot0 (offset, velocity), hot1 (density, pressure), sorted keys (write).
pub const SORT_SLOTS: [Slot; 11] = slots(3, 4);

/// The buffers the search reads and writes (beside the uniforms).
#[derive(Debug, Clone, Copy)]
pub struct Buffers<'a> {
    /// Particles: [0] buffer A, [1] buffer B (the first sort goes from A to B, the second back).
    pub parts: [&'a wgpu::Buffer; 2],
    /// Bucket key per particle.
    pub keys: &'a wgpu::Buffer,
    /// Rank within the bucket per particle.
    pub ranks: &'a wgpu::Buffer,
    /// Bucket counts (cleared before each sort).
    pub counts: &'a wgpu::Buffer,
    /// What the sort writes.
    pub sorted: Sorted<'a>,
}

/// What the sort leaves for the passes after it: the buckets' starts, and in sorted order the
/// particles' packed inputs and bucket keys.
#[derive(Debug, Clone, Copy)]
pub struct Sorted<'a> {
    /// Bucket starts (the scan of the counts).
    pub starts: &'a wgpu::Buffer,
    /// Offsets and velocities in sorted order.
    pub hot0: &'a wgpu::Buffer,
    /// Densities and pressures in sorted order.
    pub hot1: &'a wgpu::Buffer,
    /// Sorted bucket keys.
    pub skey: &'a wgpu::Buffer,
}

/// Cell index, scan and sort with their bind groups, built once ([0] first half step, [1]
/// second).
#[derive(Debug)]
pub struct Sort {
    cell_index: StagedPass,
    sort: StagedPass,
    scan: Scan,
    counts: wgpu::Buffer,
}

impl Sort {
    /// Builds the pipelines and bind groups for `buckets` buckets (2 per cell and 2 more).
    pub fn new(gpu: &Gpu, u: &Uniforms<'_>, b: &Buffers<'_>, buckets: u32) -> Self {
        // half step 0 sorts A into B, half step 1 B into A
        let (src, dst) = ([b.parts[0], b.parts[1]], [b.parts[1], b.parts[0]]);
        let cell_index = StagedPass::new(
            gpu,
            "cell_index",
            CELL_INDEX_SOURCE,
            &CELL_INDEX_SLOTS,
            |s| {
                vec![
                    u.consts, u.step, u.stage[s], src[s], b.keys, b.ranks, b.counts,
                ]
            },
        );
        let sort = StagedPass::new(gpu, "sort", SORT_SOURCE, &SORT_SLOTS, |s| {
            vec![
                u.consts,
                u.step,
                u.stage[s],
                src[s],
                b.keys,
                b.ranks,
                b.sorted.starts,
                dst[s],
                b.sorted.hot0,
                b.sorted.hot1,
                b.sorted.skey,
            ]
        });
        Self {
            cell_index,
            sort,
            scan: Scan::new(gpu, u.consts, b.counts, b.sorted.starts, buckets),
            counts: b.counts.clone(),
        }
    }

    /// Sort for half step `s` (0: from A to B, 1: from B to A) over `n` particles.
    pub fn encode(&self, gpu: &Gpu, enc: &mut wgpu::CommandEncoder, s: usize, n: u32) {
        enc.clear_buffer(&self.counts, 0, None);
        let mut p = compute_pass(enc, "sort");
        self.cell_index.dispatch(gpu, &mut p, s, n);
        self.scan.encode(gpu, &mut p);
        self.sort.dispatch(gpu, &mut p, s, n);
    }
}
