#!/usr/bin/env bash
# The main job: builds the host release, runs the closed-loop field run of the whole firmware
# against the independent plant on a scenario (default: the paper's figure-8), with the paper's
# space-based reference and ours side by side, and writes the report (Markdown + self-contained
# HTML with figures and the timing audit).
# Usage: toolchain/main-job.sh [scenario.toml] [output-dir]
#   defaults: scenarios/paper_figure8.toml  out/field-run
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-scenarios/paper_figure8.toml}
outdir=${2:-out/field-run}
jobs=${TT_JOBS:-$(nproc)}
# Debian's python3 carries matplotlib; a python3 earlier on the PATH (pyenv, venv) may not.
py=/usr/bin/python3
[ -x "$py" ] || py=python3

echo "=== build host-release (field_run)"
cmake --preset host-release >/dev/null
cmake --build --preset host-release -j "$jobs" --target field_run

echo "=== field run: $scenario -> $outdir"
build/host-release/tools/field_run/field_run run "$scenario" --compare -o "$outdir"
echo "=== report"
"$py" tools/report/make_report.py "$outdir"
echo "main-job: report in $outdir/report.md and $outdir/report.html"
