//! `solver [CASE_DIR]`: runs a case directory written by gencase. A thin layer over
//! [`solver::run`].

use clap::Parser;
use std::process::ExitCode;

/// Weakly compressible SPH solver for numerical wave flumes.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Cli {
    #[command(flatten)]
    options: solver::Options,
}

/// On a headless Linux machine (no `XDG_RUNTIME_DIR`, as over ssh or in CI), Mesa's Vulkan
/// drivers probe for a Wayland display while wgpu enumerates adapters and libwayland prints
/// "error: XDG_RUNTIME_DIR is invalid or not set" twice, which reads as if the solver had
/// failed. Point the variable at a private empty directory first: the probe then finds no
/// display quietly. Runs before any thread exists; does nothing where the variable is valid.
fn quiet_wayland_probe() {
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::{MetadataExt, PermissionsExt};
        let valid = std::env::var_os("XDG_RUNTIME_DIR")
            .map(|d| std::path::Path::new(&d).is_dir())
            .unwrap_or(false);
        if valid {
            return;
        }
        // One per user: another user's directory of this name fails the chmod and is left alone.
        let Ok(uid) = std::fs::metadata("/proc/self").map(|m| m.uid()) else {
            return;
        };
        let dir = std::env::temp_dir().join(format!("openflume-runtime-{uid}"));
        if std::fs::create_dir_all(&dir).is_ok()
            && std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).is_ok()
        {
            std::env::set_var("XDG_RUNTIME_DIR", &dir);
        }
    }
}

fn main() -> ExitCode {
    quiet_wayland_probe();
    let opts = Cli::parse().options;
    let cwd = match std::env::current_dir() {
        Ok(d) => d,
        Err(e) => {
            eprintln!("solver: error: cannot read the current directory: {e}");
            return ExitCode::FAILURE;
        }
    };
    match solver::run(&opts, &cwd) {
        Ok(_) => ExitCode::SUCCESS,
        // stopped by SIGINT or SIGTERM after a checkpoint: the shell's 128 + SIGINT
        Err(e @ solver::SolverError::Interrupted { .. }) => {
            eprintln!("solver: {}", flume_core::message::error_report(&e));
            ExitCode::from(130)
        }
        Err(e) => flume_core::message::failure("solver", &e),
    }
}
