"""Side-by-side table of the peer runs: throughput and front error against Martin & Moyce (1952),
both n^2 = 2 series in validation/reference/dam_break_front.csv, T = t sqrt(2 g / a), a = 1 m.

    python compare.py REFERENCE_CSV DX RUN_DIR...

Each code places its column differently (first frame's front Z0: ours 1 - dx/2, PySPH 1 + dx/2 as its
example shifts the fluid by dx, SPlisHSPlasH 1 - 3dx/2 as it drops particles inside the wall's
volume map): the error is computed on Z - Z0 + (1 - dx/2), i.e. on the distance travelled, with the
raw Z0 listed. Peak memory: the process's largest resident set (`/usr/bin/time -f %M`, written by run.sh to
RUN_DIR.rss in KiB; ours also in run.json), interpreter and libraries included."""
import csv
import json
import math
import os
import sys

ref = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#")) if r["source"].startswith("martin_moyce")]
dx = float(sys.argv[2])
rows = []
for d in sys.argv[3:]:
    r = json.load(open(os.path.join(d, "fronts.json")))
    T = [t * math.sqrt(2 * 9.81 / 1.0) for t in r["times"]]
    Z = [z - r["fronts"][0] + (1 - dx / 2) for z in r["fronts"]]
    errs = []
    for p in ref:
        tt, zz = float(p["T"]), float(p["Z_over_a"])
        if T[0] <= tt <= T[-1]:
            k = next(i for i in range(1, len(T)) if T[i] >= tt)
            z = Z[k - 1] + (Z[k] - Z[k - 1]) * (tt - T[k - 1]) / (T[k] - T[k - 1])
            errs.append((z - zz) / zz)
    sim = r["times"][-1]
    rss = 0
    if os.path.exists(d.rstrip("/") + ".rss"):
        lines = [l for l in open(d.rstrip("/") + ".rss").read().split() if l.strip().isdigit()]
        rss = int(lines[-1]) * 1024 if lines else 0
    r["rss"] = rss or r.get("peak_rss_bytes", 0)
    # pressure-solve iterations per step: ours from run.json, SPlisHSPlasH's from its log (RUN_DIR.log)
    r["iters"] = "—"
    if os.path.exists(os.path.join(d, "run.json")):
        s = json.load(open(os.path.join(d, "run.json"))).get("solver")
        if s:
            r["iters"] = f"{s['density_iterations_mean']:.1f} ({s['density_not_converged']} at the cap)"
    elif os.path.exists(d.rstrip("/") + ".log"):
        for l in open(d.rstrip("/") + ".log"):
            if l.startswith("Average number: DFSPH - iterations:"):
                r["iters"] = f"{float(l.split(':')[-1]):.1f}"
    rows.append((r, r["particles"] * r["steps"] / r["solver_seconds"], r["fluid"] * r["steps"] / r["solver_seconds"], sim / r["solver_seconds"], errs))
base = rows[0]
print("| code | particles (fluid) | steps | solver s | particle-steps/s (all / fluid) | sim-s per wall-s | time-to-solution vs sph | density iterations/step | Z0 | front error vs Martin & Moyce: mean abs, range (N points) | peak memory (per particle) |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for r, ps, pf, rate, e in rows:
    em = sum(abs(x) for x in e) / len(e) if e else float("nan")
    rng = f"{100*min(e):+.1f}…{100*max(e):+.1f}%" if e else "—"
    print(f"| {r['code']} | {r['particles']:,} ({r['fluid']:,}) | {r['steps']:,} | {r['solver_seconds']:.1f} | {ps/1e6:.2f} M / {pf/1e6:.2f} M | {rate:.4f} | {rate/base[3]:.2f}× | {r['iters']} | {r['fronts'][0]:.3f} | {100*em:.1f}%, {rng} ({len(e)}) | {r['rss']/2**20:.0f} MiB ({r['rss']/r['particles']/1024:.1f} KiB) |")
