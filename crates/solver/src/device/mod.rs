//! Device setup (adapter, device, limits) and the small helpers every pass uses: buffers, bind
//! group layouts, pipelines, 2-D dispatch and read-back; the host mirrors of the WGSL structs
//! ([`layout`]) and the GPU backend's errors ([`error`]).
//!
//! The equations' GPU bindings (`crate::equations::*::gpu`) and the GPU backend
//! (`crate::gpu`) both build on this module; it imports neither.

pub mod error;
pub mod layout;

pub use error::GpuError;
use std::sync::mpsc;

/// Invocations per workgroup of the 1-D passes (WGSL `WG`).
pub const WG: u32 = 256;

/// The backends tried, in words, for messages.
pub const TRIED: &str = "Vulkan, GL, Metal, DX12";

/// What the adapter is, for messages and for `--device auto`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AdapterSummary {
    /// Adapter name (e.g. "NVIDIA H100 80GB HBM3", "llvmpipe (LLVM 15.0.7, 256 bits)").
    pub name: String,
    /// Graphics API backend (Vulkan, Metal, Dx12, Gl).
    pub backend: String,
    /// Device type (DiscreteGpu, IntegratedGpu, VirtualGpu, Cpu, Other).
    pub device_type: String,
    /// Driver name and version.
    pub driver: String,
    /// Whether this is a CPU implementation (lavapipe/llvmpipe, WARP): not a GPU for `auto`.
    pub is_cpu: bool,
}

impl std::fmt::Display for AdapterSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({}, {}", self.name, self.backend, self.device_type)?;
        if !self.driver.is_empty() {
            write!(f, ", driver {}", self.driver)?;
        }
        if self.is_cpu {
            write!(f, ", a CPU implementation, not a GPU")?;
        }
        write!(f, ")")
    }
}

impl AdapterSummary {
    fn of(info: &wgpu::AdapterInfo) -> Self {
        let driver = [info.driver.as_str(), info.driver_info.as_str()]
            .iter()
            .filter(|s| !s.is_empty())
            .copied()
            .collect::<Vec<_>>()
            .join(" ");
        Self {
            name: info.name.clone(),
            backend: format!("{:?}", info.backend),
            device_type: format!("{:?}", info.device_type),
            driver,
            is_cpu: info.device_type == wgpu::DeviceType::Cpu,
        }
    }
}

/// An open device: what the backend and the passes work with.
#[derive(Debug, Clone)]
pub struct Gpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// The adapter, described.
    pub adapter: AdapterSummary,
    /// The limits the device was created with (the adapter's own).
    pub limits: wgpu::Limits,
}

fn instance(backends: wgpu::Backends) -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle().with_env();
    // Honour WGPU_BACKEND when set.
    if std::env::var_os("WGPU_BACKEND").is_none() {
        desc.backends = backends;
    }
    wgpu::Instance::new(desc)
}

/// The high-performance adapter: Vulkan, Metal or DX12 first, GL only if none of them has one
/// (GL's EGL probing is noisy on headless machines).
fn adapter() -> Result<wgpu::Adapter, GpuError> {
    let opts = wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter: false,
        compatible_surface: None,
        apply_limit_buckets: false,
    };
    let primary = wgpu::Backends::VULKAN | wgpu::Backends::METAL | wgpu::Backends::DX12;
    match pollster::block_on(instance(primary).request_adapter(&opts)) {
        Ok(a) => Ok(a),
        Err(_) => {
            pollster::block_on(instance(wgpu::Backends::GL).request_adapter(&opts)).map_err(|e| {
                GpuError::NoAdapter {
                    tried: TRIED,
                    detail: e.to_string(),
                }
            })
        }
    }
}

/// Describes the adapter `--device gpu` would use, without opening a device.
pub fn probe_adapter() -> Result<AdapterSummary, GpuError> {
    Ok(AdapterSummary::of(&adapter()?.get_info()))
}

/// What `--device auto` should do: `Ok(adapter)` when the adapter is a real GPU, else
/// `Err(why)` (no adapter, or a CPU implementation such as lavapipe/llvmpipe), a message for
/// "using the CPU backend (...)".
pub fn auto_choice() -> Result<AdapterSummary, GpuError> {
    match probe_adapter()? {
        a if !a.is_cpu => Ok(a),
        a => Err(GpuError::OnlyCpuAdapter(a.to_string())),
    }
}

/// Whether a benchmark may report a GPU figure on `adapter`: not on a CPU implementation
/// unless `allow_cpu` (and then the figure must be labelled as not a GPU figure).
pub fn bench_guard(adapter: &AdapterSummary, allow_cpu: bool) -> Result<(), GpuError> {
    if adapter.is_cpu && !allow_cpu {
        Err(GpuError::CpuBenchmark(adapter.to_string()))
    } else {
        Ok(())
    }
}

impl Gpu {
    /// Opens the high-performance adapter with its own limits (the defaults allow too little:
    /// 128 MiB per storage binding, 8 storage buffers per stage).
    pub fn new() -> Result<Self, GpuError> {
        let adapter = adapter()?;
        let info = AdapterSummary::of(&adapter.get_info());
        let limits = adapter.limits();
        let desc = wgpu::DeviceDescriptor {
            label: Some("openflume"),
            required_features: wgpu::Features::empty(),
            required_limits: limits.clone(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        };
        let (device, queue) =
            pollster::block_on(adapter.request_device(&desc)).map_err(|e| GpuError::Device {
                adapter: info.to_string(),
                detail: e.to_string(),
            })?;
        Ok(Self {
            device,
            queue,
            adapter: info,
            limits,
        })
    }

    /// A storage buffer of `size` bytes (at least 16), also a copy source and destination.
    pub fn storage(&self, label: &str, size: u64) -> wgpu::Buffer {
        self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: size.max(16).next_multiple_of(4),
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_SRC
                | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// A storage buffer holding `data`.
    pub fn storage_init<T: bytemuck::Pod>(&self, label: &str, data: &[T]) -> wgpu::Buffer {
        let bytes: &[u8] = bytemuck::cast_slice(data);
        let b = self.storage(label, bytes.len() as u64);
        self.queue.write_buffer(&b, 0, bytes);
        b
    }

    /// A uniform buffer holding `value` (writable later with `queue.write_buffer`).
    pub fn uniform<T: bytemuck::Pod>(&self, label: &str, value: &T) -> wgpu::Buffer {
        let b = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: std::mem::size_of::<T>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        self.queue.write_buffer(&b, 0, bytemuck::bytes_of(value));
        b
    }

    /// A bind group layout with bindings 0, 1, ... of the given kinds (compute stage).
    pub fn layout(&self, label: &str, slots: &[Slot]) -> wgpu::BindGroupLayout {
        let entries: Vec<wgpu::BindGroupLayoutEntry> = slots
            .iter()
            .enumerate()
            .map(|(i, s)| wgpu::BindGroupLayoutEntry {
                binding: i as u32,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: match s {
                        Slot::Uniform => wgpu::BufferBindingType::Uniform,
                        Slot::Read => wgpu::BufferBindingType::Storage { read_only: true },
                        Slot::ReadWrite => wgpu::BufferBindingType::Storage { read_only: false },
                    },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            })
            .collect();
        self.device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries: &entries,
            })
    }

    /// A compute pipeline for `entry` of the WGSL `source` with one bind group of `layout`.
    pub fn pipeline(
        &self,
        label: &str,
        source: &str,
        entry: &str,
        layout: &wgpu::BindGroupLayout,
    ) -> wgpu::ComputePipeline {
        let module = self
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            });
        let pl = self
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: &[Some(layout)],
                immediate_size: 0,
            });
        self.device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(label),
                layout: Some(&pl),
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
    }

    /// A bind group binding `buffers` to bindings 0, 1, ... of `layout`.
    pub fn bind(
        &self,
        label: &str,
        layout: &wgpu::BindGroupLayout,
        buffers: &[&wgpu::Buffer],
    ) -> wgpu::BindGroup {
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .enumerate()
            .map(|(i, b)| wgpu::BindGroupEntry {
                binding: i as u32,
                resource: b.as_entire_binding(),
            })
            .collect();
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout,
            entries: &entries,
        })
    }

    /// The workgroup grid for `groups` workgroups: 1-D up to the per-dimension limit, 2-D
    /// beyond it (the shaders flatten `wid.y * nwg.x + wid.x`).
    pub fn grid(&self, groups: u32) -> (u32, u32) {
        let max = self.limits.max_compute_workgroups_per_dimension.max(1);
        if groups <= max {
            (groups, 1)
        } else {
            let y = groups.div_ceil(max);
            (groups.div_ceil(y), y)
        }
    }

    /// Dispatches `pipeline` with `bind` over `n` items, `WG` per workgroup.
    pub fn dispatch(
        &self,
        pass: &mut wgpu::ComputePass<'_>,
        pipeline: &wgpu::ComputePipeline,
        bind: &wgpu::BindGroup,
        n: u32,
    ) {
        if n == 0 {
            return;
        }
        let (x, y) = self.grid(n.div_ceil(WG));
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, bind, &[]);
        pass.dispatch_workgroups(x, y, 1);
    }

    /// Waits for `staging` (MAP_READ) to map and copies `len` bytes out.
    pub fn read_mapped(
        &self,
        staging: &wgpu::Buffer,
        len: u64,
        out: &mut Vec<u8>,
    ) -> Result<(), GpuError> {
        out.clear();
        if len == 0 {
            return Ok(());
        }
        let (tx, rx) = mpsc::channel();
        staging
            .slice(0..len)
            .map_async(wgpu::MapMode::Read, move |r| {
                let _ = tx.send(r);
            });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Lost(e.to_string()))?;
        match rx.recv() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => return Err(GpuError::Lost(e.to_string())),
            Err(e) => return Err(GpuError::Lost(e.to_string())),
        }
        {
            let view = staging
                .slice(0..len)
                .get_mapped_range()
                .map_err(|e| GpuError::Lost(e.to_string()))?;
            out.extend_from_slice(&view);
        }
        staging.unmap();
        Ok(())
    }

    /// A MAP_READ staging buffer of `size` bytes.
    pub fn staging(&self, label: &str, size: u64) -> wgpu::Buffer {
        self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: size.max(16).next_multiple_of(4),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// Copies `len` bytes of `buf` from `offset` back to the host (a one-off staging buffer;
    /// for tests and output, not the step loop).
    pub fn read_buffer(
        &self,
        buf: &wgpu::Buffer,
        offset: u64,
        len: u64,
    ) -> Result<Vec<u8>, GpuError> {
        let staging = self.staging("read back", len);
        let mut enc = self.device.create_command_encoder(&Default::default());
        enc.copy_buffer_to_buffer(buf, offset, &staging, 0, len.next_multiple_of(4));
        self.queue.submit([enc.finish()]);
        let mut out = Vec::new();
        self.read_mapped(&staging, len.next_multiple_of(4), &mut out)?;
        out.truncate(len as usize);
        Ok(out)
    }
}

/// A binding's kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    /// A uniform buffer.
    Uniform,
    /// A read-only storage buffer.
    Read,
    /// A read-write storage buffer.
    ReadWrite,
}

/// The bindings of a pass whose first `uniforms` bindings are uniforms, the next `read` read-only
/// storage and the rest (to `N`) read-write storage: most passes' layout.
pub const fn slots<const N: usize>(uniforms: usize, read: usize) -> [Slot; N] {
    let mut out = [Slot::ReadWrite; N];
    let mut i = 0;
    while i < N && i < uniforms + read {
        out[i] = if i < uniforms {
            Slot::Uniform
        } else {
            Slot::Read
        };
        i += 1;
    }
    out
}

/// A compute pass: one pipeline and the bind group layout it owns.
#[derive(Debug)]
pub struct Pass {
    /// The layout (bindings 0.. of the pass's `SLOTS`).
    pub layout: wgpu::BindGroupLayout,
    /// The pipeline.
    pub pipeline: wgpu::ComputePipeline,
}

impl Pass {
    /// Builds entry point `entry` of `source` with bindings of kinds `slots`.
    pub fn new(gpu: &Gpu, label: &str, source: &str, entry: &str, slots: &[Slot]) -> Self {
        let layout = gpu.layout(label, slots);
        let pipeline = gpu.pipeline(label, source, entry, &layout);
        Self { layout, pipeline }
    }

    /// A bind group of this pass's layout.
    pub fn bind(&self, gpu: &Gpu, label: &str, buffers: &[&wgpu::Buffer]) -> wgpu::BindGroup {
        gpu.bind(label, &self.layout, buffers)
    }

    /// Dispatches over `n` items.
    pub fn dispatch(
        &self,
        gpu: &Gpu,
        pass: &mut wgpu::ComputePass<'_>,
        bind: &wgpu::BindGroup,
        n: u32,
    ) {
        gpu.dispatch(pass, &self.pipeline, bind, n);
    }
}

/// A pass with one bind group per half step ([0] the first, [1] the second), built once.
#[derive(Debug)]
pub struct StagedPass {
    pass: Pass,
    binds: [wgpu::BindGroup; 2],
}

impl StagedPass {
    /// Builds entry point `main` of `source` with bindings of kinds `slots`, and the bind group
    /// of `buffers(s)` for each half step `s`.
    pub fn new<'b>(
        gpu: &Gpu,
        label: &str,
        source: &str,
        slots: &[Slot],
        buffers: impl Fn(usize) -> Vec<&'b wgpu::Buffer>,
    ) -> Self {
        let pass = Pass::new(gpu, label, source, "main", slots);
        let binds = [0, 1].map(|s| pass.bind(gpu, label, &buffers(s)));
        Self { pass, binds }
    }

    /// Dispatches half step `s` over `n` items.
    pub fn dispatch(&self, gpu: &Gpu, p: &mut wgpu::ComputePass<'_>, s: usize, n: u32) {
        self.pass.dispatch(gpu, p, &self.binds[s], n);
    }
}

/// The uniforms every pass binds first: the run's constants (WGSL `Consts`), the step's values
/// (`Step`) and, per half step, the stage number (`Stage`; [0] predictor, [1] corrector).
#[derive(Debug, Clone, Copy)]
pub struct Uniforms<'a> {
    /// `Consts`.
    pub consts: &'a wgpu::Buffer,
    /// `Step`.
    pub step: &'a wgpu::Buffer,
    /// `Stage` of each half step.
    pub stage: [&'a wgpu::Buffer; 2],
}

/// Begins a compute pass labelled `label`.
pub fn compute_pass<'e>(enc: &'e mut wgpu::CommandEncoder, label: &str) -> wgpu::ComputePass<'e> {
    enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
        label: Some(label),
        timestamp_writes: None,
    })
}

#[cfg(test)]
mod tests {
    use super::{slots, Slot};

    #[test]
    fn slots_are_uniforms_then_read_then_read_write() {
        use Slot::{Read, ReadWrite, Uniform};
        assert_eq!(
            slots::<6>(2, 3),
            [Uniform, Uniform, Read, Read, Read, ReadWrite]
        );
        assert_eq!(slots::<3>(3, 0), [Uniform; 3]);
        assert_eq!(slots::<2>(0, 0), [ReadWrite; 2]);
    }
}
