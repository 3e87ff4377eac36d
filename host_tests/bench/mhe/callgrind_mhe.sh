#!/usr/bin/env bash
# Instruction counts per MHE estimate under callgrind (one figure-8 lap, float and double).
#   cmake --preset host-release && cmake --build --preset host-release -j2 --target mhe_callgrind
#   host_tests/bench/mhe/callgrind_mhe.sh [build/host-release]
# Prints median / max / min instructions (Ir) of prepare (incl. the arrival-cost update),
# feedback and their sum per estimate (the initialising first window is not counted).
set -euo pipefail
build="${1:-build/host-release}"
exe="${build}/host_tests/bench/mhe/mhe_callgrind"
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
    def row(name, xs):
        print(f"{tag:6s} {name:8s} median {statistics.median(xs):9.0f}  max {max(xs):9d}  min {min(xs):9d}")
    print(f"{tag}: {len(n)} estimates")
    row("prepare", [prep[i] for i in n])
    row("feedback", [fb[i] for i in n])
    row("estimate", [prep[i] + fb[i] for i in n])
PY
