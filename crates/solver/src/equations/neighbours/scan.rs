//! The exclusive prefix sum (`shaders/scan.wgsl`), multi-pass reduce-then-scan: level 0 is
//! reduced into block sums, those are scanned recursively (one workgroup at the top), then each
//! block is scanned with its block's offset. Bind groups and level buffers are built once.

use crate::device::{slots, Gpu, Pass, Slot, WG};

/// The pass's WGSL.
pub const SOURCE: &str = shader!("scan.wgsl");

/// Bindings: consts, params, input (read), output, block sums (read-write).
pub const SLOTS: [Slot; 5] = slots(2, 1);

#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    n: u32,
    has_offset: u32,
    _p: [u32; 2],
}

impl Params {
    /// The uniform buffer of one level: `n` items, with or without a block offset.
    fn uniform(gpu: &Gpu, n: u32, has_offset: bool) -> wgpu::Buffer {
        let p = Params {
            n,
            has_offset: has_offset as u32,
            _p: [0; 2],
        };
        gpu.uniform("scan params", &p)
    }
}

/// One dispatch of the scan.
#[derive(Debug)]
struct Op {
    reduce: bool,
    bind: wgpu::BindGroup,
    groups: u32,
}

/// A prefix sum of a fixed length between two fixed buffers.
#[derive(Debug)]
pub struct Scan {
    reduce: Pass,
    scan: Pass,
    ops: Vec<Op>,
    _buffers: Vec<wgpu::Buffer>,
}

impl Scan {
    /// A scan of `n` u32 from `input` into `output` (exclusive: `output[i] = sum input[..i]`).
    pub fn new(
        gpu: &Gpu,
        consts: &wgpu::Buffer,
        input: &wgpu::Buffer,
        output: &wgpu::Buffer,
        n: u32,
    ) -> Self {
        let reduce = Pass::new(gpu, "scan reduce", SOURCE, "reduce", &SLOTS);
        let scan = Pass::new(gpu, "scan", SOURCE, "scan", &SLOTS);
        let mut this = Self {
            reduce,
            scan,
            ops: Vec::new(),
            _buffers: Vec::new(),
        };
        let dummy = gpu.storage("scan dummy", 16);
        this.build(gpu, consts, input, output, n, &dummy);
        this._buffers.push(dummy);
        this
    }

    fn build(
        &mut self,
        gpu: &Gpu,
        consts: &wgpu::Buffer,
        input: &wgpu::Buffer,
        output: &wgpu::Buffer,
        n: u32,
        dummy: &wgpu::Buffer,
    ) {
        let groups = n.div_ceil(WG).max(1);
        if groups == 1 {
            let p = Params::uniform(gpu, n, false);
            self.push(
                gpu,
                false,
                "scan top",
                &[consts, &p, input, output, dummy],
                groups,
            );
            self._buffers.push(p);
            return;
        }
        let sums = gpu.storage("scan sums", groups as u64 * 4);
        let scanned = gpu.storage("scan sums scanned", groups as u64 * 4);
        let p = Params::uniform(gpu, n, true);
        self.push(
            gpu,
            true,
            "scan reduce",
            &[consts, &p, input, dummy, &sums],
            groups,
        );
        self.build(gpu, consts, &sums, &scanned, groups, dummy);
        self.push(
            gpu,
            false,
            "scan block",
            &[consts, &p, input, output, &scanned],
            groups,
        );
        self._buffers.extend([sums, scanned, p]);
    }

    /// Appends one dispatch of the reduce (`reduce`) or the scan entry point over `groups`
    /// workgroups with these bindings.
    fn push(
        &mut self,
        gpu: &Gpu,
        reduce: bool,
        label: &str,
        buffers: &[&wgpu::Buffer],
        groups: u32,
    ) {
        let pass = if reduce { &self.reduce } else { &self.scan };
        let bind = pass.bind(gpu, label, buffers);
        self.ops.push(Op {
            reduce,
            bind,
            groups,
        });
    }

    /// Records the scan's dispatches.
    pub fn encode(&self, gpu: &Gpu, pass: &mut wgpu::ComputePass<'_>) {
        for op in &self.ops {
            let (x, y) = gpu.grid(op.groups);
            pass.set_pipeline(if op.reduce {
                &self.reduce.pipeline
            } else {
                &self.scan.pipeline
            });
            pass.set_bind_group(0, &op.bind, &[]);
            pass.dispatch_workgroups(x, y, 1);
        }
    }
}
