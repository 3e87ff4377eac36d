#!/usr/bin/env python3
"""PIL agreement: the Cortex-M7 image against its host twin (host_tests/targets/pil).

Three checks, each of which fails the run:
  1. float agreement: the image (newlib libm) and pil_twin (glibc libm) run the same 60 s closed
     loop; every float of every 5 Hz "C" line must agree within the per-group tolerance below,
     and every integer field (tick, mode, solver statuses, reference source) exactly;
  2. fixed-point replay: pil_twin replays the image's "L" lines (the 100 Hz loop inputs) through
     PidFx / SpeedCascade and must reproduce every output bit for bit;
  3. pinned libm: the image and twin linked with pil_exact_libm.cpp must print identical traces
     (every C and L line byte for byte): with libm taken out, the compiled float32 code agrees.
It also saves the image's trace (audit/pil-m7.log) for tools/field_run `audit --pil` and writes
a Markdown/JSON report with the measured maximum differences.

Usage: pil_compare.py --image M7.elf --image-exact M7X.elf --twin TWIN --twin-exact TWINX
                      --out-dir DIR -- <emulator command ending in -kernel>
"""
import argparse
import json
import os
import struct
import subprocess
import sys

FIELDS = ("x_t y_t theta x_i y_i psi v mu kappa eta beta delta_t_ref delta_i_ref speed_ref "
          "xte_tractor xte_trailer plant_x_t plant_y_t plant_theta plant_x_i plant_y_i plant_psi "
          "plant_delta_t plant_delta_i plant_v").split()
# Tolerance per field group: about 3x the largest difference measured on this 60 s run with the
# target libm (docs/pil.md lists the measured maxima). Units: m, rad, m/s, -.
GROUPS = {
    "position [m]": (["x_t", "y_t", "x_i", "y_i", "xte_tractor", "xte_trailer", "plant_x_t", "plant_y_t",
                      "plant_x_i", "plant_y_i"], 0.20),
    "angle [rad]": (["theta", "psi", "delta_t_ref", "delta_i_ref", "plant_theta", "plant_psi",
                     "plant_delta_t", "plant_delta_i"], 0.10),
    "hitch angle beta [rad]": (["beta"], 5e-3),
    "speed [m/s]": (["v", "speed_ref", "plant_v"], 1e-3),
    "slip mu [-]": (["mu"], 1e-3),
    "slip kappa, eta [-]": (["kappa", "eta"], 0.12),
}


def run(cmd, timeout=600):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    return r.returncode, r.stdout, r.stderr


def cycles(text):
    return [ln.split() for ln in text.splitlines() if ln.startswith("C ")]


def trace(text):
    return [ln for ln in text.splitlines() if ln.startswith(("C ", "L "))]


def f32(h):
    return struct.unpack(">f", bytes.fromhex(h))[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--image", required=True)
    ap.add_argument("--image-exact", required=True)
    ap.add_argument("--twin", required=True)
    ap.add_argument("--twin-exact", required=True)
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("emulator", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    emu = [x for x in a.emulator if x != "--"]
    os.makedirs(a.out_dir, exist_ok=True)
    errors = []

    rc_m, _, m7 = run(emu + [a.image])          # semihosting output: QEMU's stderr
    open(os.path.join(a.out_dir, "pil-m7.log"), "w", encoding="utf-8").write(m7)
    rc_h, host, _ = run([a.twin, "run"])
    open(os.path.join(a.out_dir, "pil-host.log"), "w", encoding="utf-8").write(host)
    if rc_m != 0 or "m7 fw_app: PASS" not in m7:
        errors.append(f"image run failed (exit {rc_m})")
    if rc_h != 0:
        errors.append(f"host twin run failed (exit {rc_h})")

    # 1. float agreement
    cm, ch = cycles(m7), cycles(host)
    if len(cm) != len(ch) or not cm:
        errors.append(f"cycle count differs: image {len(cm)}, host {len(ch)}")
    maxd = {f: (0.0, 0) for f in FIELDS}
    int_mismatch = 0
    identical = 0
    for x, y in zip(cm, ch):
        if x == y:
            identical += 1
        if x[1:6] != y[1:6]:
            int_mismatch += 1
        for j, name in enumerate(FIELDS):
            d = abs(f32(x[6 + j]) - f32(y[6 + j]))
            if not d <= maxd[name][0]:
                maxd[name] = (d, int(x[1], 16))
    if int_mismatch:
        errors.append(f"{int_mismatch} cycles differ in an integer field (mode, status, source)")
    group_rows = []
    for g, (names, tol) in GROUPS.items():
        worst = max(names, key=lambda n: maxd[n][0])
        d, tick = maxd[worst]
        group_rows.append((g, d, worst, tick, tol))
        if not d <= tol:
            errors.append(f"{g}: max difference {d:.3g} ({worst} at tick {tick}) above tolerance {tol:g}")

    # 2. fixed-point replay of the image's loop inputs
    trace_path = os.path.join(a.out_dir, "pil-m7.log")
    rc_r, rep, rep_err = run([a.twin, "replay", trace_path])
    if rc_r != 0:
        errors.append(f"fixed-point replay failed: {rep.strip()} {rep_err.strip()}")

    # 3. pinned libm: whole traces identical
    rc_mx, _, m7x = run(emu + [a.image_exact])
    rc_hx, hostx, _ = run([a.twin_exact, "run"])
    tm, th = trace(m7x), trace(hostx)
    diff_lines = sum(1 for x, y in zip(tm, th) if x != y) + abs(len(tm) - len(th))
    if rc_mx != 0 or rc_hx != 0 or not tm:
        errors.append(f"pinned-libm runs failed (image exit {rc_mx}, host exit {rc_hx})")
    if diff_lines:
        first = next((i for i, (x, y) in enumerate(zip(tm, th)) if x != y), min(len(tm), len(th)))
        errors.append(f"pinned libm: {diff_lines} of {len(tm)} trace lines differ (first: line {first})")

    md = ["# PIL agreement: Cortex-M7 image vs host twin (60 s closed loop)", "",
          f"Cycles compared: {len(cm)} (5 Hz), bit-identical cycles with the target libm: {identical}; "
          f"integer-field mismatches: {int_mismatch}.", "",
          "| quantity | max abs difference | where | tolerance |", "| --- | ---: | --- | ---: |"]
    for g, d, worst, tick, tol in group_rows:
        md.append(f"| {g} | {d:.3g} | {worst}, tick {tick} | {tol:g} |")
    md += ["", f"Fixed-point replay (host PidFx/SpeedCascade on the image's recorded inputs): {rep.strip()}",
           "", f"Pinned libm (pil_exact_libm.cpp on both): {len(tm)} trace lines, {diff_lines} differ.",
           "", "Findings: " + ("none" if not errors else "")] + [f"- {e}" for e in errors]
    report = "\n".join(md) + "\n"
    print(report)
    open(os.path.join(a.out_dir, "pil-agreement.md"), "w", encoding="utf-8").write(report)
    json.dump({"cycles": len(cm), "identical_cycles": identical, "int_mismatch": int_mismatch,
               "max_diff": {k: v[0] for k, v in maxd.items()},
               "tolerance": {g: t for g, (_, t) in GROUPS.items()},
               "replay": rep.strip(), "exact_libm_lines": len(tm), "exact_libm_diff_lines": diff_lines,
               "errors": errors},
              open(os.path.join(a.out_dir, "pil-agreement.json"), "w", encoding="utf-8"), indent=1)
    if errors:
        print("pil_compare: FAIL", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
