"""Rayleigh-Taylor instability at Atwood 0.5, Re 256 against He, Chen & Zhang 1999 (issue 13):
runs cases/rayleigh_taylor_he1999_2d.toml with the release `sph` (skipping a run whose output folder
already holds a finished run.json), measures the bubble and spike fronts in every frame and writes
validation/rayleigh_taylor_he.md, validation/rayleigh_taylor_he.png (fronts against t* with the data)
and validation/rayleigh_taylor_he_fluids.png (the two fluids at t* = 1, 2, 3).

Usage: validation/.venv/bin/python validation/rayleigh_taylor_he.py [--out validation/work/rt_he] [--n 32,64]

Fronts (the data's "highest point of the light fluid" / "lowest point of the heavy fluid" are the
extremes of the interface, the 0.5 contour of the volume fraction in He et al.'s and Lethe's
interface-capturing runs): the heavy-fluid colour C(y) = sum_j V_j W c_j / sum_j V_j W, with a
Wendland C2 of support 2 dx, sampled up the vertical lines x = 0 (the bubble's axis) and x = H/2
(the spike's), and the lowest height where C reaches 1/2 on each. The particle extremes (highest
light particle + dx/2, lowest heavy particle - dx/2) are printed beside it as a cross-check.
Errors: (y - y_ref)/(y_ref - 2H), relative to the reference displacement from the mean interface
2H, i.e. to the growth of the instability; relative to y (0.27-0.64 m) they would read 1-20 times
smaller and say little about the instability early on; the misses over H are printed beside them.
"""
import argparse, json, math, os, subprocess
import numpy as np, h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SPH = os.environ.get("SPH", os.path.join(ROOT, "target", "release", "sph"))
REF = next(p for p in [os.path.join(ROOT, "..", "shared", "reference"), os.path.join(ROOT, "validation", "reference")] if os.path.isdir(p))
CASE = os.path.join(ROOT, "cases", "rayleigh_taylor_he1999_2d.toml")
H, G = 0.25, 9.81
T0 = math.sqrt(H / G)


def run(out, sets=()):
    done = os.path.join(out, "run.json")
    if os.path.exists(done) and json.load(open(done)).get("status") == "completed":
        return
    cmd = [SPH, "run", CASE, "--threads", "1", "--out", out] + [a for s in sets for a in ("--set", s)]
    print(" ".join(cmd), flush=True)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


# The frame reader of the multi-fluid validation (same HDF5 layout).
from multi_fluid import frames  # noqa: E402


def colour_front(fr, x0, dx):
    """Lowest y on the line x = x0 where the heavy-fluid colour reaches 1/2."""
    fl = fr["kind"] == 0
    x, y = fr["x"][fl, 0], fr["x"][fl, 1]
    c = (fr["mat"][fl] == 1).astype(float)
    vol = fr["m"][fl] / fr["rho"][fl]
    ddx = (x - x0 + 0.5 * H) % H - 0.5 * H
    near = np.abs(ddx) < 2 * dx
    ddx, y, c, vol = ddx[near], y[near], c[near], vol[near]
    ys = np.arange(0.0, 1.0, 0.05 * dx)
    r = np.hypot(ddx[None, :], ys[:, None] - y[None, :]) / (2 * dx)
    w = np.where(r < 1, (1 - r) ** 4 * (1 + 4 * r), 0.0) * vol[None, :]
    s = w.sum(1)
    C = np.where(s > 0, (w * c[None, :]).sum(1) / np.where(s > 0, s, 1), 0.0)
    k = int(np.argmax(C >= 0.5))
    if k == 0:
        return float("nan")
    return ys[k - 1] + (0.5 - C[k - 1]) / (C[k] - C[k - 1]) * (ys[k] - ys[k - 1])


def particle_extremes(fr, dx):
    fl = fr["kind"] == 0
    y = fr["x"][:, 1]
    return y[fl & (fr["mat"] == 0)].max() + 0.5 * dx, y[fl & (fr["mat"] == 1)].min() - 0.5 * dx


def measure(out, dx):
    rows = []
    for fr in frames(out):
        b, s = colour_front(fr, 0.0, dx), colour_front(fr, 0.5 * H, dx)
        eb, es = particle_extremes(fr, dx)
        rows.append((fr["t"] / T0, b, s, eb, es))
    return np.array(rows)


K, NU = 2 * math.pi / H, H * math.sqrt(G * H) / 256
SIGMA = (math.sqrt(0.5 * G * K + NU ** 2 * K ** 4) - NU * K * K) * T0


def absmiss(m, ref, col, tmax=3.0):
    sel = (m[:, 0] > 0) & (m[:, 0] <= tmax + 1e-6)
    return np.abs(m[sel, col] - np.interp(m[sel, 0], ref[:, 0], ref[:, col])).max() / H


def speed(m, col, t1=2.5, t2=3.0):
    return (np.interp(t2, m[:, 0], m[:, col]) - np.interp(t1, m[:, 0], m[:, col])) / (t2 - t1)


def sigma_early(m):
    k = int(np.argmin(np.abs(m[:, 0] - 0.5)))
    a0, a = 0.5 * (m[0, 1] - m[0, 2]), 0.5 * (m[k, 1] - m[k, 2])
    return math.acosh(a / a0) / m[k, 0]


def reference():
    lines = [l for l in open(os.path.join(REF, "rayleigh_taylor_he1999.csv")) if l[0].isdigit()]
    return np.array([[float(v) for v in l.split(",")] for l in lines])


def errors(m, ref, col_b=1, col_s=2, tmax=3.0):
    """Per frame with 0 < t* <= tmax: (t*, bubble error, spike error), both relative to the
    data's displacement from 2H, the data interpolated linearly to the frame's t* (its points are
    at most 0.35 apart in t*)."""
    out = []
    for row in m[(m[:, 0] > 0) & (m[:, 0] <= tmax + 1e-6)]:
        yb, ysp = np.interp(row[0], ref[:, 0], ref[:, 1]), np.interp(row[0], ref[:, 0], ref[:, 2])
        out.append((row[0], (row[col_b] - yb) / (yb - 2 * H), (row[col_s] - ysp) / (ysp - 2 * H)))
    return np.array(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(ROOT, "validation", "work", "rt_he"))
    ap.add_argument("--n", default="32", help="resolutions H/dx, comma-separated")
    ap.add_argument("--tmax", type=float, default=3.0, help="end of the runs in t* (the criteria: t* <= 3; the data go to 5)")
    a = ap.parse_args()
    ref = reference()
    md = ["# Rayleigh-Taylor instability, Atwood 0.5, Re 256, against He et al. 1999\n",
          "Written by `validation/rayleigh_taylor_he.py` (2-core machine, `--threads 1`). Case: `cases/rayleigh_taylor_he1999_2d.toml` "
          "(He, Chen & Zhang 1999 via Lethe: 300/100 kg/m³, equal ν = 1.529·10⁻³ m²/s, H = 0.25 m, box 0.25 × 1 m, interface 2H + 0.1H cos(2πx/H)). "
          "Data: `reference/rayleigh_taylor_he1999.csv`. t* = t √(g/H).\n",
          "**Fronts.** The data's bubble (highest point of the light fluid) and spike (lowest point of the heavy fluid) are extremes of the interface, "
          "the 0.5 contour of the volume fraction in the interface-capturing reference runs. Here: the heavy-fluid colour C = Σ V_j W c_j / Σ V_j W "
          "(Wendland C2, support 2 dx) up the lines x = 0 (bubble axis) and x = H/2 (spike axis), and the lowest height where C reaches ½. "
          "A particle sits dx/2 inside its fluid, so the extreme particles ± dx/2 are the cross-check (columns 'particles'); they also catch a tip that has left the axis.\n",
          "**Errors** are (y − y_ref)/(y_ref − 2H): relative to the reference displacement of the front from the mean interface 2H, the growth "
          "of the instability. Relative to y itself (0.27-0.64 m) the same misses would read 1-20 times smaller (most for the bubble and early t*, where the criterion would say nothing about the growth); "
          "the absolute misses relative to H are given beside them. "
          "Note the data's own first point (t* = 0.006) is 2.6 mm (10% of the 25 mm amplitude) below the set-up's bubble and 1.5 mm (6%) below its spike: "
          "the digitised curve carries errors of that size in displacement terms near t* = 0.\n"]
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    ax.plot(ref[:, 0], ref[:, 1], "k-", label="He et al. 1999 (bubble)"); ax.plot(ref[:, 0], ref[:, 2], "k--", label="He et al. 1999 (spike)")
    results = {}
    for n in [int(v) for v in a.n.split(",")]:
        dx = H / n
        out = os.path.join(a.out, f"n{n}")
        run(out, ([f"simulation.dx={dx}"] if n != 32 else []) + [f"simulation.end_time={a.tmax * T0 + 1e-3:.4f}"])
        m = measure(out, dx)
        e = errors(m, ref)
        ex = errors(m, ref, 3, 4)
        results[n] = (m, e, ex)
        j = json.load(open(os.path.join(out, "run.json"))) if os.path.exists(os.path.join(out, "run.json")) else {}
        md.append(f"## H/dx = {n} (dx = {dx:.6g} m, {4 * n * n} fluid particles)\n")
        md.append(f"Run: {j.get('status', '?')}, {j.get('steps', '?')} steps, {j.get('wall_seconds', float('nan')):.0f} s wall on one thread (2 cores shared with other jobs), "
                  f"largest density error {100 * j.get('max_density_error', float('nan')):.2f}%.\n")
        md.append("| t* | bubble y | data | error | spike y | data | error | bubble (particles) | spike (particles) |\n|---|---|---|---|---|---|---|---|---|")
        for row in m[2::2]:
            ts = row[0]
            yb, ysp = np.interp(ts, ref[:, 0], ref[:, 1]), np.interp(ts, ref[:, 0], ref[:, 2])
            b, s, pb, ps = row[1:5]
            md.append(f"| {ts:.1f} | {b:.4f} | {yb:.4f} | {100 * (b - yb) / (yb - 2 * H):+.1f}% | {s:.4f} | {ysp:.4f} | {100 * (s - ysp) / (ysp - 2 * H):+.1f}% | {pb:.4f} | {ps:.4f} |")
        late = e[:, 0] >= 1 - 1e-3
        md.append(f"\nOver t* ≤ 3 (colour fronts): largest bubble error {100 * np.abs(e[:, 1]).max():.1f}% (criterion 5%), largest spike error {100 * np.abs(e[:, 2]).max():.1f}% (criterion 10%); "
                  f"over 1 ≤ t* ≤ 3: bubble {100 * np.abs(e[late, 1]).max():.1f}%, spike {100 * np.abs(e[late, 2]).max():.1f}%. "
                  f"Particle extremes: bubble {100 * np.abs(ex[:, 1]).max():.1f}%, spike {100 * np.abs(ex[:, 2]).max():.1f}%. "
                  f"Absolute misses over H (t* ≤ 3): bubble up to {100 * absmiss(m, ref, 1):.1f}% of H, spike up to {100 * absmiss(m, ref, 2):.1f}% of H. "
                  f"Early growth of the mode (bubble − spike)/2 over t* ≤ 0.5: σ = {sigma_early(m):.3f} per unit t*, against the viscous linear rate "
                  f"√(A g k + ν²k⁴) − νk² = {SIGMA:.3f} (a₀ cosh σt from the measured initial amplitude). "
                  f"Front speeds over 2.5 ≤ t* ≤ 3 (m per unit t*): bubble {speed(m, 1):.4f} (data {speed(ref, 1):.4f}), spike {-speed(m, 2):.4f} (data {-speed(ref, 2):.4f}): "
                  f"the bubble's lag is a start-up delay it is making up, the spike also falls more slowly than the data.\n")
        ax.plot(m[:, 0], m[:, 1], "o", ms=3, label=f"SPH H/dx = {n}, bubble"); ax.plot(m[:, 0], m[:, 2], "s", ms=3, label=f"SPH H/dx = {n}, spike")
        pics = []
        for ts in (1, 2, 3):
            k = int(np.argmin(np.abs(m[:, 0] - ts)))
            if abs(m[k, 0] - ts) < 0.06:
                pics.append((ts, k))
        if pics:
            f2, a2 = plt.subplots(1, len(pics), figsize=(2.2 * len(pics), 6))
            a2 = np.atleast_1d(a2)
            frs = list(frames(out))
            for axk, (ts, k) in zip(a2, pics):
                fr = frs[k]; fl = fr["kind"] == 0
                for mat, col in ((0, "#4a90d9"), (1, "#d9534f")):
                    sel = fl & (fr["mat"] == mat)
                    axk.scatter(fr["x"][sel, 0], fr["x"][sel, 1], s=200.0 / n, c=col, lw=0)
                axk.set_aspect("equal"); axk.set_xlim(0, H); axk.set_ylim(0, 1); axk.set_title(f"t* = {m[k, 0]:.2f}"); axk.set_xticks([0, H])
            f2.suptitle(f"heavy (red) over light (blue), H/dx = {n}"); f2.tight_layout()
            name = f"rayleigh_taylor_he_fluids_n{n}.png"
            f2.savefig(os.path.join(ROOT, "validation", name), dpi=110)
            md.append(f"![fluids at t* = 1, 2, 3]({name})\n")
    variants = [("n32_pb1500", "H/dx = 32, `fluid[0].background_pressure = 1500` (the case before 2026-12-24: about the heavy layer's weight)"),
                ("n32_eps0", "H/dx = 32, `simulation.interface_repulsion = 0` (no repulsion between the fluids)"),
                ("n32_c4", "H/dx = 32, `simulation.kernel = \"wendland_c4\"`"),
                ("n32_h25", "H/dx = 32, `simulation.h_over_dx = 2.5`"),
                ("n32_c44_partial", "H/dx = 32, the derived sound speeds (heavy 44.3 m/s, light 76.7 m/s), background pressure 1500 Pa, stopped at t* = 1.4")]
    if any(os.path.exists(os.path.join(a.out, v, "particles.h5")) for v, _ in variants):
        md.append("## Sensitivity (H/dx = 32)\n")
        md.append("Runs made with `--set` beside the case as written (their folders under the work folder; not re-run by this script).\n")
        md.append("| run | last t* | bubble error at t* = 1 | at the last t* ≤ 3 | largest | spike error at t* = 1 | at the last t* ≤ 3 | largest |\n|---|---|---|---|---|---|---|---|")
        rows_ = [("as written (H/dx = 32)", results[32][0])] if 32 in results else []
        rows_ += [(label, measure(os.path.join(a.out, v), H / 32)) for v, label in variants if os.path.exists(os.path.join(a.out, v, "particles.h5"))]
        for label, m in rows_:
            e = errors(m, ref)
            k1 = int(np.argmin(np.abs(e[:, 0] - 1.0)))
            md.append(f"| {label} | {e[-1, 0]:.1f} | {100 * e[k1, 1]:+.1f}% | {100 * e[-1, 1]:+.1f}% | {100 * np.abs(e[:, 1]).max():.1f}% | {100 * e[k1, 2]:+.1f}% | {100 * e[-1, 2]:+.1f}% | {100 * np.abs(e[:, 2]).max():.1f}% |")
        md.append("")
    ax.axvline(3.0, color="grey", lw=0.5)
    ax.set_xlabel("t* = t √(g/H)"); ax.set_ylabel("y [m]"); ax.legend(fontsize=7); fig.tight_layout()
    fig.savefig(os.path.join(ROOT, "validation", "rayleigh_taylor_he.png"), dpi=110)
    md.insert(4, "![fronts against t*](rayleigh_taylor_he.png)\n")
    open(os.path.join(ROOT, "validation", "rayleigh_taylor_he.md"), "w").write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
