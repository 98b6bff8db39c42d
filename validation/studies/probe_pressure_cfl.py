"""Compares the first probe's pressure series of `sph run` outputs made with different
simulation.cfl against the run with the smallest cfl, and writes study.csv, study.md and study.png.

`sph study --metric self` measures against the finest dx of each group of runs that differ only in
dx, so a study that varies cfl alone gives every run an error of 0; this script does the comparison
against the smallest cfl instead. Used by run.sh (dam_break_wall_pressure_cfl):
    python probe_pressure_cfl.py OUT_DIR TITLE CFL=RUN_DIR [CFL=RUN_DIR ...]
Each RUN_DIR holds probes.csv and run.json (`sph run`) and cpu.txt (user+system CPU seconds of the
process, from /usr/bin/time -f %U+%S; includes setup and writing the frames).
The error is ‖q - q_ref‖/‖q_ref‖ of the probe pressure (no fluid at the probe: 0, as in `sph study`),
at the 20 times end·k/20 that `sph study --metric self` samples, and at every output frame.
"""
import csv
import json
import os
import sys

import numpy as np


def load(run_dir):
    with open(os.path.join(run_dir, "probes.csv")) as f:
        rows = list(csv.reader(f))
    t = np.array([float(r[0]) for r in rows[1:]])
    p = np.array([float(r[1]) for r in rows[1:]])
    p = np.where(np.isfinite(p), p, 0.0)
    with open(os.path.join(run_dir, "run.json")) as f:
        info = json.load(f)
    cpu = float("nan")
    cpu_file = os.path.join(run_dir, "cpu.txt")
    if os.path.exists(cpu_file):
        cpu = sum(float(x) for x in open(cpu_file).read().strip().splitlines()[-1].split("+"))
    return t, p, info, cpu, rows[0][1]


def rel(a, b):
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


def main():
    out, title, specs = sys.argv[1], sys.argv[2], sys.argv[3:]
    runs = []
    for s in specs:
        c, d = s.split("=", 1)
        runs.append((float(c), c, d) + load(d))
    runs.sort(key=lambda r: r[0])
    ref = runs[0]
    t_ref, p_ref, end = ref[3], ref[4], ref[5]["time"]
    tail_from = 2.0 * end / 3.0 - 1e-9
    at20 = [int(np.argmin(abs(t_ref - end * k / 20))) for k in range(1, 21)]
    rows = []
    for cfl, c, d, t, p, info, cpu, col in runs:
        if len(t) != len(t_ref) or np.max(abs(t - t_ref)) > 1e-9:
            raise SystemExit(f"{d}: the probe times differ from those of {ref[2]}")
        rows.append(dict(cfl=c, steps=info["steps"], status=info["status"], wall=info["wall_seconds"], cpu=cpu,
                         particles=info["n_fluid"] + info["n_boundary"] + info["n_wall"] + info["n_body"],
                         e20=rel(p[at20], p_ref[at20]), eall=rel(p, p_ref), pmax=float(np.max(p)),
                         tail=float(np.mean(p[t >= tail_from]) / np.mean(p_ref[t_ref >= tail_from]) - 1),
                         imp=float(np.trapezoid(p, t) / np.trapezoid(p_ref, t_ref) - 1),
                         tmax=float(t[np.argmax(p)])))
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "study.csv"), "w") as f:
        f.write("run,simulation.cfl,particles,steps,wall_seconds,cpu_seconds,error_20_times,error_all_frames,"
                "impulse_difference,tail_mean_difference,max_probe_pressure,t_max_probe_pressure,status\n")
        for i, r in enumerate(rows):
            f.write(f"{i + 1},{r['cfl']},{r['particles']},{r['steps']},{r['wall']:.3f},{r['cpu']:.3f},{r['e20']:.6e},"
                    f"{r['eall']:.6e},{r['imp']:.6e},{r['tail']:.6e},{r['pmax']:.6e},{r['tmax']:.6e},{r['status']}\n")
    n = len(t_ref)
    md = [f"# {title}", "",
          f"`sph run` of the scene once per cfl (see run.sh); quantity **{col}** (the first probe). Error: "
          f"‖p - p_ref‖/‖p_ref‖ against the run with the smallest cfl ({ref[1]}), at the 20 times end·k/20 "
          f"that `sph study --metric self` samples and at all {n} output frames (every {t_ref[1] - t_ref[0]:g} s). "
          "No fluid at the probe counts as 0. Impulse: ∫p dt over the run (trapezoid on the frames) relative "
          "to that of the reference run, minus 1; tail: the mean of p over the frames at t ≥ 2/3 end (after the impact), likewise.", "",
          "CPU seconds: the process's user+system CPU time (one thread), including setup and writing the frames; "
          "wall seconds: run.json's stepping time on a machine shared with other work.", "",
          "| # | simulation.cfl | particles | steps | wall s | CPU s | error (20 times) | error (all frames) | impulse | tail | max p (Pa) | at t (s) | status |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for i, r in enumerate(rows):
        md.append(f"| {i + 1} | {r['cfl']} | {r['particles']} | {r['steps']} | {r['wall']:.1f} | {r['cpu']:.1f} | "
                  f"{r['e20']:.3f} | {r['eall']:.3f} | {r['imp']:+.3f} | {r['tail']:+.3f} | {r['pmax']:.0f} | {r['tmax']:.2f} | {r['status']} |")
    open(os.path.join(out, "study.md"), "w").write("\n".join(md) + "\n")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        for cfl, c, d, t, p, *_ in runs:
            ax[0].plot(t, p, label=f"cfl {c}", lw=1)
        ax[0].set_xlabel("t (s)")
        ax[0].set_ylabel(f"{col} (Pa)")
        ax[0].legend(fontsize=7)
        x = [r["cpu"] for r in rows[1:]]
        ax[1].plot(x, [r["e20"] for r in rows[1:]], "o", label="20 times")
        ax[1].plot(x, [r["eall"] for r in rows[1:]], "s", label="all frames")
        for r in rows[1:]:
            ax[1].annotate(r["cfl"], (r["cpu"], r["eall"]), fontsize=7)
        ax[1].set_xscale("log")
        ax[1].set_xlabel("CPU s")
        ax[1].set_ylabel(f"error against cfl {ref[1]}")
        ax[1].legend(fontsize=7)
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "study.png"), dpi=80)
    except ImportError:
        pass


if __name__ == "__main__":
    main()
