"""Front of one of our runs from its CSV export (no h5py needed): the largest x of fluid within 2 dx of
the floor per frame, and its error against Martin & Moyce (1952) as compare.py computes it.

    sph export --all --format csv OUT_DIR; python fronts_csv.py OUT_DIR DX"""
import csv, glob, json, math, sys
out, dx = sys.argv[1], float(sys.argv[2])
run = json.load(open(out + "/run.json"))
ts, zs = [], []
for f in sorted(glob.glob(out + "/export/csv/frame_*.csv")):
    rows = list(csv.DictReader(open(f)))
    fl = [(float(r["x"]), float(r["y"])) for r in rows if r["kind"] == "0"]
    zs.append(max(x for x, y in fl if y < 2 * dx))
ts = [0.02 * k for k in range(len(zs))]
ref = [r for r in csv.DictReader(l for l in open(__import__("os").path.join(__import__("os").path.dirname(__file__), "../../validation/reference/dam_break_front.csv")) if not l.startswith("#")) if r["source"].startswith("martin_moyce")]
T = [t * math.sqrt(2 * 9.81 / 1.0) for t in ts]
Z = [z - zs[0] + (1 - dx / 2) for z in zs]
errs = []
for p in ref:
    tt, zz = float(p["T"]), float(p["Z_over_a"])
    if T[0] <= tt <= T[-1]:
        k = next(i for i in range(1, len(T)) if T[i] >= tt)
        z = Z[k - 1] + (Z[k] - Z[k - 1]) * (tt - T[k - 1]) / (T[k] - T[k - 1])
        errs.append((z - zz) / zz)
s = run.get("solver") or {}
print(f"{out}: fluid {run['n_fluid']} all {run['n_fluid']+run['n_boundary']+run['n_wall']} steps {run['steps']} wall {run['wall_seconds']:.2f} s Z0 {zs[0]:.3f} "
      f"front err mean {100*sum(abs(e) for e in errs)/len(errs):.1f}% range {100*min(errs):+.1f}..{100*max(errs):+.1f}% ({len(errs)} pts) status {run['status']}")
if s: print("  solver", {k: (round(v, 6) if isinstance(v, float) else v) for k, v in s.items()})
print("  warnings", len(run["warnings"]), run["warnings"][:2])
