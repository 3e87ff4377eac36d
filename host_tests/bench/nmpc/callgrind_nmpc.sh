#!/usr/bin/env bash
# Instruction counts per NMPC step under callgrind (one figure-8 lap, float and double).
#   cmake --preset host-release && cmake --build --preset host-release -j2 --target nmpc_callgrind
#   host_tests/bench/nmpc/callgrind_nmpc.sh [build/host-release]
# Prints median / max / min instructions (Ir) of prepare, feedback and their sum per sample.
# The first sample (cold start: the trajectory is initialised inside feedback) is reported
# separately and excluded from the statistics.
set -euo pipefail
build="${1:-build/host-release}"
exe="${build}/host_tests/bench/nmpc/nmpc_callgrind"
out="$(mktemp -d)"
trap 'rm -rf "${out}"' EXIT
valgrind --tool=callgrind --callgrind-out-file="${out}/cg.out" --dump-instr=no \
  --collect-atstart=yes "${exe}" >/dev/null 2>"${out}/valgrind.log" || { cat "${out}/valgrind.log"; exit 1; }
python3 - "${out}" <<'PY'
import glob, os, re, statistics, sys
out = sys.argv[1]
ir = {}
for f in glob.glob(os.path.join(out, "cg.out.*")):
    trig, total = None, None
    with open(f) as fh:
        for line in fh:
            if line.startswith("desc: Trigger:"):
                m = re.search(r"Client Request: (\S+)", line)
                trig = m.group(1) if m else None
            elif line.startswith("summary:") or line.startswith("totals:"):
                total = int(line.split()[1])
    if trig:
        ir[trig] = total
for tag in ("float", "double"):
    prep = {int(k.split("-")[2]): v for k, v in ir.items() if k.startswith(tag + "-prep-")}
    fb = {int(k.split("-")[2]): v for k, v in ir.items() if k.startswith(tag + "-fb-")}
    n = sorted(set(prep) & set(fb))
    if not n:
        continue
    cold = prep[n[0]] + fb[n[0]]
    rest = n[1:]
    step = [prep[i] + fb[i] for i in rest]
    def row(name, xs):
        print(f"{tag:6s} {name:8s} median {statistics.median(xs):9.0f}  max {max(xs):9d}  min {min(xs):9d}  "
              f"max/median {max(xs)/statistics.median(xs):.3f}")
    print(f"{tag}: {len(rest)} samples (+1 cold start of {cold} Ir excluded)")
    row("prepare", [prep[i] for i in rest])
    row("feedback", [fb[i] for i in rest])
    row("step", step)
PY
