#!/usr/bin/env bash
# The main job: builds every target and runs the closed-loop field run on the default
# scenario (the paper's figure-8), writing the report folder (default: out/field-run).
# Usage: toolchain/main-job.sh [scenario.toml] [output-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-scenarios/paper_figure8.toml}
outdir=${2:-out/field-run}
jobs=${TT_JOBS:-$(nproc)}

for p in host-release cortex-m7 aarch64-linux; do
  echo "=== build $p"
  cmake --preset "$p" >/dev/null
  cmake --build --preset "$p" -j "$jobs"
done

echo "=== Cortex-M7 images under qemu-system-arm"
ctest --preset cortex-m7 --output-on-failure

field_run=build/host-release/tools/field_run/field_run
if [ -x "$field_run" ] && [ -f "$scenario" ]; then
  echo "=== field run: $scenario -> $outdir"
  "$field_run" --scenario "$scenario" --out "$outdir"
  python3 tools/report/make_report.py "$outdir"
  echo "report: $outdir/report.md and $outdir/report.html"
else
  echo "main-job: the closed-loop field run ($field_run, $scenario) is not built yet; targets built and checked above" >&2
fi
