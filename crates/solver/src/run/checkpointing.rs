//! Checkpoints during a run and the full-disk message that names the last one kept.

use super::LoopState;
use crate::checkpoint::{self, CaseStamp, Checkpoint};
use crate::console::RunLog;
use crate::gauges::Gauges;
use crate::output::Outputs;
use crate::step::backend::{Backend, Removed};
use crate::timestep::TimeStep;
use crate::SolverError;
use std::time::Instant;

/// Where checkpoints go and what they are stamped with.
pub(super) struct Checkpointing {
    pub(super) dir: std::path::PathBuf,
    pub(super) stamp: CaseStamp,
    /// False once the backend said it cannot export its state.
    pub(super) supported: bool,
    pub(super) last: Option<std::path::PathBuf>,
    pub(super) last_steps: Option<u64>,
    pub(super) last_wall: Instant,
}

#[allow(clippy::too_many_arguments)]
pub(super) fn write_checkpoint(
    ck: &mut Checkpointing,
    backend: &mut dyn Backend,
    st: &LoopState,
    ts: &TimeStep,
    tout: f64,
    outputs: &Outputs,
    gauges: &mut Gauges,
    pending: &[(f64, Removed)],
    wall: f64,
    log: &RunLog,
) -> Result<(), SolverError> {
    ck.last_wall = Instant::now();
    if !ck.supported || ck.last_steps == Some(st.steps) {
        return Ok(());
    }
    let state = match backend.export_state() {
        Ok(s) => s,
        Err(why) => {
            ck.supported = false;
            log.warn(&format!("{why}; this run writes no checkpoints"));
            return Ok(());
        }
    };
    let gauge_len = gauges.lengths()?;
    let mut structures = gauges.structure_state()?;
    structures.bodies = backend
        .floating()
        .iter()
        .map(|b| (b.state, b.clock))
        .collect();
    let (series, run_log, removed_log) = outputs.snapshot();
    let c = Checkpoint {
        stamp: ck.stamp,
        time: st.t,
        steps: st.steps,
        dt: ts.dt,
        dt_floored: ts.floored,
        dt_floor_run: st.floor_run,
        particle_steps: st.particle_steps,
        removed: st.removed as u64,
        fluid_initial: st.fluid_initial as u64,
        tout,
        next_out: st.next_out,
        last_frame_t: st.last_frame_t,
        next_checkpoint_t: st.next_ckpt_t,
        gauge_next: gauges.next_sample(),
        gauge_len,
        wall,
        series,
        run_log,
        removed_log,
        pending: pending.to_vec(),
        structures,
        state,
    };
    let path = checkpoint::write(&ck.dir, &c).map_err(|e| {
        let target = ck.dir.join(checkpoint::file_name(st.steps));
        disk_error(SolverError::io(&target, e), ck.last.as_deref())
    })?;
    ck.last = Some(path);
    ck.last_steps = Some(st.steps);
    Ok(())
}

/// Whether `e` is a full disk (or quota).
pub fn is_disk_full(e: &SolverError) -> bool {
    let io = match e {
        SolverError::Io { source, .. } => Some(source),
        SolverError::Frame(flume_core::vtk::VtkError::Io { source, .. }) => Some(source),
        _ => None,
    };
    io.is_some_and(|s| {
        matches!(
            s.kind(),
            std::io::ErrorKind::StorageFull | std::io::ErrorKind::QuotaExceeded
        ) || s.raw_os_error() == Some(28)
    })
}

/// Turns a full-disk error into [`SolverError::DiskFull`] naming the checkpoint kept.
pub(super) fn disk_error(e: SolverError, kept: Option<&std::path::Path>) -> SolverError {
    if is_disk_full(&e) {
        SolverError::DiskFull {
            what: e.to_string(),
            kept: match kept {
                Some(p) => format!(
                    "the last checkpoint, {}, is intact: free some space and run `solver {} --restart`",
                    p.display(),
                    p.parent()
                        .and_then(|d| d.parent())
                        .map(|d| d.display().to_string())
                        .unwrap_or_default()
                ),
                None => "no checkpoint was written yet: free some space and run again".into(),
            },
        }
    } else {
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A full disk (ENOSPC) on a frame or a checkpoint becomes one message that names the
    /// failed file and the intact checkpoint and says how to continue; other errors pass through.
    #[test]
    fn full_disk_names_the_checkpoint_kept() {
        let full = || {
            SolverError::io(
                std::path::Path::new("/c/frames/part_0007.vtk"),
                std::io::Error::from_raw_os_error(28),
            )
        };
        let kept = std::path::Path::new("/c/checkpoints/ckpt_000000001000.bin");
        let e = disk_error(full(), Some(kept)).to_string();
        assert!(
            e.starts_with("the disk is full: /c/frames/part_0007.vtk"),
            "{e}"
        );
        assert!(
            e.contains("ckpt_000000001000.bin, is intact") && e.contains("solver /c --restart"),
            "{e}"
        );
        let e = disk_error(full(), None).to_string();
        assert!(e.contains("no checkpoint was written yet"), "{e}");
        let other = SolverError::io(
            std::path::Path::new("/x"),
            std::io::Error::from(std::io::ErrorKind::PermissionDenied),
        );
        assert!(!is_disk_full(&other));
        assert!(matches!(
            disk_error(other, Some(kept)),
            SolverError::Io { .. }
        ));
    }
}
