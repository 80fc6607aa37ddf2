//! Setting up the GPU backend: the input checks, the upload into buffer A's records and the
//! device buffers with the passes over them, built once.

use super::{Buffers, Passes, STATS_WORDS};
use crate::device::layout::{self as types, ConstsUniform, Particle, StageUniform, StepUniform};
use crate::device::{Gpu, GpuError, Uniforms};
use crate::equations::{integration, interaction, mdbc, neighbours};
use crate::motion::PaddleKinematics;
use crate::step::backend::{RemovalReason, Removed};
use crate::step::input::check_particles;
use crate::step::{Grid, SimParams};
use flume_core::particles::{Kind, ParticleSet};

/// Checks the input as the CPU backend does ([`crate::step::input`]), and that every id fits
/// the GPU's 30-bit tags.
pub(super) fn validate(set: &ParticleSet) -> Result<(), GpuError> {
    check_particles(set)?;
    if let Some(&id) = set.id.iter().find(|&&id| id > types::ID_MASK) {
        return Err(GpuError::IdTooLarge { id });
    }
    Ok(())
}

/// The particles as uploaded (see [`GpuBackend::new`]): buffer A's records and the
/// bookkeeping of those removed at upload.
pub(super) struct Upload {
    pub(super) host: Vec<Particle>,
    pub(super) removed: Vec<Removed>,
    pub(super) fluid: usize,
    pub(super) alive: u32,
}

/// Converts `set` into buffer A's records: moving particles at `rest + paddle.displacement`,
/// fixed ones at rest, fluid already outside the domain or the density bounds removed.
pub(super) fn upload(
    set: &ParticleSet,
    params: &SimParams,
    grid: &Grid,
    paddle: &PaddleKinematics,
) -> Upload {
    let n = set.len();
    let d = params.domain;
    let mut removed = Vec::new();
    let mut host = Vec::with_capacity(n);
    let mut fluid = 0usize;
    let mut alive = 0u32;
    for i in 0..n {
        let (pos, kind, id) = (set.pos[i], set.kind[i], set.id[i]);
        let (rc, ro) = grid.to_cell(pos);
        let (cell, off, vel) = match kind {
            Kind::Fluid => (rc, ro, set.vel[i]),
            Kind::Fixed => (rc, ro, [0.0; 2]),
            Kind::Moving => {
                let (p, v) =
                    crate::equations::integration::paddle_place(pos, paddle, params.flap_hinge);
                let (c, o) = grid.to_cell(p);
                (c, o, v)
            }
        };
        let rho = set.rho[i] as f64;
        let mut tag = types::tag(id, kind);
        if kind == Kind::Fluid {
            let inside = pos[0] >= d.min[0]
                && pos[0] <= d.max[0]
                && pos[1] >= d.min[1]
                && pos[1] <= d.max[1];
            let reason = if !inside {
                Some(RemovalReason::OutOfDomain)
            } else if !(rho >= params.rho_min && rho <= params.rho_max) {
                Some(RemovalReason::Density)
            } else {
                None
            };
            match reason {
                Some(reason) => {
                    removed.push(Removed {
                        id,
                        pos,
                        rho,
                        reason,
                    });
                    tag = (id & types::ID_MASK) | (types::REMOVED << 30);
                }
                None => fluid += 1,
            }
        }
        if types::tag_kind(tag) != types::REMOVED {
            alive += 1;
        }
        let drho = (rho - params.rho0) as f32;
        host.push(Particle {
            cell,
            off,
            vel,
            rho: drho,
            tag,
            pre_cell: cell,
            pre_off: off,
            pre_vel: vel,
            pre_rho: drho,
            _pad: 0,
            rest_cell: rc,
            rest_off: ro,
        });
    }
    Upload {
        host,
        removed,
        fluid,
        alive,
    }
}

/// Fails where a buffer of `n` particles or `nb` buckets exceeds the adapter's binding limit.
pub(super) fn check_sizes(gpu: &Gpu, n: usize, nb: usize) -> Result<(), GpuError> {
    let limit = gpu
        .limits
        .max_storage_buffer_binding_size
        .min(gpu.limits.max_buffer_size);
    for (what, bytes) in [
        (
            "the particle buffer",
            (n * std::mem::size_of::<Particle>()) as u64,
        ),
        ("the cell table", (nb * 4) as u64),
    ] {
        if bytes > limit {
            return Err(GpuError::TooLarge { what, bytes, limit });
        }
    }
    if nb > u32::MAX as usize / 2 {
        return Err(GpuError::TooLarge {
            what: "the cell table",
            bytes: (nb * 4) as u64,
            limit,
        });
    }
    Ok(())
}

/// Creates the device buffers (buffer A holding `host`) and the passes over them.
pub(super) fn build(
    gpu: &Gpu,
    params: &SimParams,
    grid: &Grid,
    host: &[Particle],
    normals: Option<&[[f32; 2]]>,
    nb: usize,
) -> (Buffers, Passes) {
    let n64 = host.len() as u64;
    let consts = gpu.uniform("consts", &ConstsUniform::new(params, grid));
    let step = gpu.uniform("step", &StepUniform::default());
    let stage = [0, 1].map(|s| {
        gpu.uniform(
            &format!("stage {s}"),
            &StageUniform {
                stage: s,
                _p: [0; 3],
            },
        )
    });
    let parts = [
        gpu.storage_init("particles A", host),
        gpu.storage("particles B", n64 * 80),
    ];
    let keys = gpu.storage("keys", n64 * 4);
    let ranks = gpu.storage("ranks", n64 * 4);
    let counts = gpu.storage("counts", nb as u64 * 4);
    let starts = gpu.storage("starts", nb as u64 * 4);
    let hot0 = gpu.storage("hot0", n64 * 16);
    let hot1 = gpu.storage("hot1", n64 * 8);
    let skey = gpu.storage("sorted keys", n64 * 4);
    let rates = gpu.storage("rates", n64 * 16);
    let shifting = params.shifting != flume_core::case::Shifting::None;
    let shift = gpu.storage("shifting sums", if shifting { n64 * 16 } else { 16 });
    let kgc = gpu.storage(
        "gradient correction",
        if params.kgc.is_some() { n64 * 16 } else { 16 },
    );
    let stats = gpu.storage("stats", STATS_WORDS as u64 * 4);
    let records = gpu.storage("removal records", n64 * 32);
    let stats_staging = gpu.staging("stats read-back", STATS_WORDS as u64 * 4);
    let normals = normals.map(|nv| gpu.storage_init("normals", nv));
    let u = Uniforms {
        consts: &consts,
        step: &step,
        stage: [&stage[0], &stage[1]],
    };
    let [a, b] = &parts;
    let sorted = neighbours::gpu::Sorted {
        starts: &starts,
        hot0: &hot0,
        hot1: &hot1,
        skey: &skey,
    };
    let inter = interaction::gpu::Buffers {
        sorted,
        rates: &rates,
        stats: &stats,
        shift: &shift,
        kgc: &kgc,
    };
    let passes = Passes {
        sort: neighbours::gpu::Sort::new(
            gpu,
            &u,
            &neighbours::gpu::Buffers {
                parts: [a, b],
                keys: &keys,
                ranks: &ranks,
                counts: &counts,
                sorted,
            },
            nb as u32,
        ),
        mdbc: normals.as_ref().map(|nv| {
            mdbc::gpu::build(
                gpu,
                &u,
                &mdbc::gpu::Buffers {
                    sorted,
                    normals: nv,
                    parts: [b, a],
                },
            )
        }),
        interaction: interaction::gpu::build(gpu, &u, &inter),
        kgc: params
            .kgc
            .is_some()
            .then(|| interaction::gpu::build_kgc(gpu, &u, &inter)),
        integration: integration::gpu::Integration::new(
            gpu,
            &u,
            &integration::gpu::Buffers {
                parts: [a, b],
                rates: &rates,
                stats: &stats,
                records: &records,
            },
            integration::gpu::AfterCorrector {
                shift: shifting
                    .then(|| crate::equations::shifting::gpu::Shift::new(gpu, &u, a, &shift)),
                damping: (params.damping.is_some() || params.settle > 0.0)
                    .then(|| crate::equations::damping::gpu::Damping::new(gpu, &u, a)),
            },
        ),
    };
    let [s0, s1] = stage;
    let mut other = vec![keys, ranks, s0, s1, shift];
    other.extend(normals);
    let bufs = Buffers {
        consts,
        step,
        parts,
        starts,
        hot0,
        hot1,
        skey,
        rates,
        stats,
        records,
        stats_staging,
        kgc,
        _other: other,
    };
    (bufs, passes)
}
