#!/usr/bin/env bash
# The whole test suite: system packages the tests need (installed when run as root and
# missing), formatting and lint checks, then every unit and end-to-end test.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
dpkg -s mesa-vulkan-drivers >/dev/null 2>&1 || need+=(mesa-vulkan-drivers)
# python3-paraview brings VTK's Python module and conflicts with python3-vtk9: ask for
# python3-vtk9 only where ParaView is already there and VTK is not.
if ! { command -v pvbatch >/dev/null && command -v pvpython >/dev/null; }; then
  need+=(paraview python3-paraview)
elif ! { [ -x /usr/bin/python3 ] && /usr/bin/python3 -c 'import vtk' 2>/dev/null; }; then
  need+=(python3-vtk9)
fi
command -v xvfb-run >/dev/null || need+=(xvfb)
command -v xauth >/dev/null || need+=(xauth)
if [ ${#need[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "installing system packages for the tests: ${need[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
  else
    echo "warning: missing ${need[*]} (run as root to install them); tests that need them fail" >&2
  fi
fi

# Mesa's Vulkan driver probes for a Wayland display when the GPU tests enumerate adapters and
# libwayland prints "error: XDG_RUNTIME_DIR is invalid" without a runtime directory (CI, ssh):
# give the tests a private one, so the log holds no error lines that are not errors.
if [ -z "${XDG_RUNTIME_DIR:-}" ] || [ ! -d "${XDG_RUNTIME_DIR}" ]; then
  XDG_RUNTIME_DIR=$(mktemp -d)
  chmod 700 "$XDG_RUNTIME_DIR"
  export XDG_RUNTIME_DIR
fi

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings
echo "== shape rules and file references (docs/architecture.md §7)"
python3 scripts/code_shape.py --check
python3 scripts/file_refs.py --check
echo "== cargo test"
cargo test --workspace
