#!/usr/bin/env bash
# The paper's flume end to end: build, generate the case, run the solver, post-process and
# write the report (out/flume/post/report/report.md).
# FLUME_DP=0.04 scripts/flume.sh runs a coarser flume (about 20 minutes on two cores instead
# of over an hour at the paper's dp 0.02); extra arguments go to the solver (e.g. --device cpu).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --workspace --bins
bin=target/release
"$bin/gencase" cases/flume.yaml ${FLUME_DP:+--dp "$FLUME_DP"}
"$bin/solver" "$@"
"$bin/post" cases/lines.yaml
echo "report: out/flume/post/report/report.md"
