#!/usr/bin/env bash
# The paper issue's variants beside the dp 0.02 flume that scripts/flume.sh runs:
#   out/flume_dp004, out/flume_dp003   the same flume at dp 0.04 and 0.03 (DBC, no diffusion, 17 s)
#   out/flume_fourtakas                dp 0.04 with Fourtakas density diffusion, to t = 10 s
#   out/flume_mdbc                     dp 0.02 with mDBC (and Fourtakas), to t = 10 s
# each post-processed on its own, then the dp 0.02 report (out/flume/post/report/report.md)
# again with every run that exists overlaid (cases/lines.yaml's report.compare).
# The t = 10 s runs are analysed at 10 s (post_t10/), and so is the dp 0.02 run for the
# DBC-mDBC comparison (out/flume/post_t10/report/report.md), its frames cut at 10 s
# (times.to) so that the gauges' windows end where the 10 s runs' do.
# Time on a 2-core CPU: dp 0.04 about 15 min, dp 0.03 about 40 min, dp 0.02 about 1.5 h,
# Fourtakas 10 min, mDBC 2 h. ONLY="dp004 fourtakas" runs a subset; a finished run is not
# rerun (delete its directory to redo it). Extra arguments go to every solver run.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --workspace --bins
bin=target/release
only=${ONLY:-"dp004 dp003 fourtakas mdbc"}

# run NAME TMAX GENCASE_ARGS... : gencase + solver unless the run reached TMAX already
run() {
    local name=$1 tmax=$2
    shift 2
    local dir=out/$name
    if [ -f "$dir/frames/parts.vtk.series" ] && [ -f "$dir/post/report/report.json" ]; then
        echo "$dir: done already"
        return
    fi
    "$bin/gencase" cases/flume.yaml --out "$dir" --tmax "$tmax" "$@"
    "$bin/solver" "$dir" ${SOLVER_ARGS:-}
}

# report DIR TIME: the run's own report at TIME (16.78 s: post/, otherwise post_t<TIME>/)
report() {
    local dir=$1 t=$2
    if [ "$t" = 16.78 ]; then
        "$bin/post" cases/lines.yaml --case "$dir" --set 'report.compare=[]'
    else
        "$bin/post" cases/lines.yaml --case "$dir" --out "$dir/post_t$t" \
            --set "report.time=$t" --set "crests.0.time=$t" --set "times.to=$t" --set 'report.compare=[]'
    fi
}

for v in $only; do
    case $v in
        dp004) run flume_dp004 17 --dp 0.04 && report out/flume_dp004 16.78 ;;
        dp003) run flume_dp003 17 --dp 0.03 && report out/flume_dp003 16.78 ;;
        fourtakas)
            run flume_fourtakas 10 --dp 0.04 --set constants.density_diffusion=fourtakas
            report out/flume_fourtakas 10
            [ -d out/flume_dp004/frames ] && report out/flume_dp004 10
            ;;
        mdbc)
            run flume_mdbc 10 --set constants.boundary=mdbc --set constants.density_diffusion=fourtakas
            report out/flume_mdbc 10
            ;;
        *) echo "unknown variant $v (dp004 dp003 fourtakas mdbc)" >&2; exit 2 ;;
    esac
done

if [ -d out/flume/frames ]; then
    "$bin/post" cases/lines.yaml --case out/flume --set 'report.label=dp 0.02'
    "$bin/post" cases/lines.yaml --case out/flume --out out/flume/post_t10 \
        --set report.time=10 --set crests.0.time=10 --set times.to=10 --set 'report.label=DBC dp 0.02, 10 s' \
        --set 'report.compare=[{dir: out/flume_mdbc, report: out/flume_mdbc/post_t10/report, label: "mDBC dp 0.02, 10 s"}, {dir: out/flume_fourtakas, report: out/flume_fourtakas/post_t10/report, label: "Fourtakas dp 0.04, 10 s"}, {dir: out/flume_dp004, report: out/flume_dp004/post_t10/report, label: "dp 0.04, 10 s"}]'
    echo "reports: out/flume/post/report/report.md (convergence), out/flume/post_t10/report/report.md (DBC, mDBC, Fourtakas at 10 s)"
else
    echo "the dp 0.02 run (scripts/flume.sh) is not there yet: each variant's report is under out/<name>/post*/report/"
fi
