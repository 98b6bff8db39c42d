"""Schaefer & Turek (1996) 2D-2 (Re 100): periodic vortex shedding behind a cylinder in a channel,
the flow entering through an inlet and leaving through an outlet (cases/cylinder_re100_2d.toml,
open boundaries, issue 17).

Runs the `sph` CLI (or reuses a run with --reuse) and writes validation/cylinder_re100.md:
- St = f D / U_mean, f from the peak of the lift's spectrum in 1-10 Hz over the periodic window,
  refined by the upward zero crossings of the lift band-passed around it;
- Cd_max and Cl_max: the maxima of a least-squares fit of the gauge samples in the window with the
  mean and the first 4 harmonics of f (the acoustic noise of the instantaneous samples averages out);
  also the raw maxima of the samples and the mean of the per-cycle maxima of the samples;
- mean dp = p(0.15, 0.2) - p(0.25, 0.2) from the probes (the benchmark's dp at t0 + 1/2f is not
  evaluated; the mean is listed for reference);
against the bounds in ../shared/reference/cylinder_schafer_turek1996.csv; and
validation/cylinder_re100_cd.png (Cd(t), Cl(t), and the last second with the fits) and
validation/cylinder_re100_wake.png (vorticity and speed at the last frame).
Usage: validation/.venv/bin/python validation/cylinder_re100.py [--reuse] [--tag=NAME]
       [--window=SECONDS] [--threads=N] [key=value ...]
(key=value: --set overrides of the case; --tag writes cylinder_re100_NAME.md and its plots
instead; --window: the periodic window is the last SECONDS of the run, default 3)
"""
import csv
import json
import os
import pathlib
import subprocess
import sys

os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")  # read a run that is still writing
import h5py  # noqa: E402
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "validation"
WORK = OUT / "work" / "cylinder_re100"
SPH = pathlib.Path(os.environ.get("SPH", ROOT / "target" / "release" / "sph"))
ARGS = sys.argv[1:]
REUSE = "--reuse" in ARGS
SETS = [a for a in ARGS if "=" in a and not a.startswith("--")]


def opt(name, default):
    return next((a.split("=", 1)[1] for a in ARGS if a.startswith(f"--{name}=")), default)


TAG = opt("tag", "")
SUFFIX = f"_{TAG}" if TAG else ""
WINDOW = float(opt("window", "3"))
THREADS = opt("threads", "1")
RHO, U_MEAN, D = 1.0, 1.0, 0.1
XC, YC = 0.2, 0.2
BOUNDS = {"strouhal_number": (0.295, 0.305), "max_drag_coefficient": (3.22, 3.24),
          "max_lift_coefficient": (0.99, 1.01), "pressure_difference_mean": (2.46, 2.50)}
TARGET = {"strouhal_number": 0.03, "max_drag_coefficient": 0.05}  # issue 17


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    data = np.array([[float(x) for x in r] for r in rows[1:]])
    return {h: data[:, i] for i, h in enumerate(rows[0])}


def up_crossings(t, y):
    """Times where y crosses zero upwards (linear interpolation)."""
    i = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    return t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])


def harmonic_fit(t, y, f, n):
    """Least-squares fit of y with a constant and n harmonics of f; returns a callable."""
    cols = [np.ones_like(t)]
    for k in range(1, n + 1):
        cols += [np.cos(2 * np.pi * k * f * t), np.sin(2 * np.pi * k * f * t)]
    c, *_ = np.linalg.lstsq(np.array(cols).T, y, rcond=None)

    def ev(tt):
        out = np.full_like(tt, c[0])
        for k in range(1, n + 1):
            out += c[2 * k - 1] * np.cos(2 * np.pi * k * f * tt) + c[2 * k] * np.sin(2 * np.pi * k * f * tt)
        return out
    return ev


def main():
    out = WORK / ("run" + SUFFIX)
    out.mkdir(parents=True, exist_ok=True)
    if not (REUSE and (out / "gauges.csv").exists()):
        cmd = [str(SPH), "run", str(ROOT / "cases" / "cylinder_re100_2d.toml"), "--out", str(out),
               "--quiet", "--threads", THREADS]
        for s in SETS:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True)
    g = read_csv(out / "gauges.csv")
    t = g["time"]
    cd = 2 * g["cylinder_fx"] / (RHO * U_MEAN**2 * D)
    cl = 2 * g["cylinder_fy"] / (RHO * U_MEAN**2 * D)
    t_end = t[-1]
    t0 = t_end - WINDOW
    w = t >= t0 - 1e-9
    tw, cdw, clw = t[w], cd[w], cl[w]
    # Frequency: the peak of the lift's spectrum (Hann window, zero-padded FFT) in the band
    # 1-10 Hz (St 0.1-1; the acoustic noise of the samples lies above it), refined by the upward zero
    # crossings of the lift band-passed to [0.5 f, 1.5 f] (FFT filter; linear interpolation).
    dt = np.median(np.diff(tw))
    nfft = 1 << 16
    x = clw - clw.mean()
    spec = np.abs(np.fft.rfft(x * np.hanning(len(x)), nfft))
    freqs = np.fft.rfftfreq(nfft, dt)
    band = (freqs >= 1.0) & (freqs <= 10.0)
    f_fft = freqs[band][np.argmax(spec[band])]
    # Peak prominence: the peak against the median of the band's spectrum.
    prominence = spec[band].max() / np.median(spec[band])
    X = np.fft.rfft(x)
    fx = np.fft.rfftfreq(len(x), dt)
    X[(fx < 0.5 * f_fft) | (fx > 1.5 * f_fft)] = 0
    clb = np.fft.irfft(X, len(x))
    tz = up_crossings(tw, clb)
    f_zero = (len(tz) - 1) / (tz[-1] - tz[0]) if len(tz) >= 2 else float("nan")
    f = f_zero if np.isfinite(f_zero) else f_fft
    # The lift's oscillation in 1-10 Hz (sqrt(2) x its rms): ~1 for the benchmark's shedding.
    Xs = np.fft.rfft(x)
    Xs[(fx < 1.0) | (fx > 10.0)] = 0
    amp_band = np.sqrt(2) * np.fft.irfft(Xs, len(x)).std()
    st = f * D / U_MEAN
    fit_cl = harmonic_fit(tw, clw, f, 4)
    fit_cd = harmonic_fit(tw, cdw, f, 4)
    tf = np.linspace(t0, t_end, 20000)
    cl_fit, cd_fit = fit_cl(tf), fit_cd(tf)
    # Per-cycle maxima of the samples between successive up-crossings.
    cyc_cl, cyc_cd, cyc_cl_min = [], [], []
    for a, b in zip(tz[:-1], tz[1:]):
        s = (tw >= a) & (tw < b)
        cyc_cl.append(clw[s].max())
        cyc_cl_min.append(clw[s].min())
        cyc_cd.append(cdw[s].max())
    dp, f_probe = float("nan"), float("nan")
    if (out / "probes.csv").exists():
        p = read_csv(out / "probes.csv")
        pw = p["time"] >= t0 - 1e-9
        dp = float((p["front_pressure"] - p["back_pressure"])[pw].mean())
        vb = p["back_velocity_y"][pw] - p["back_velocity_y"][pw].mean()
        sv = np.abs(np.fft.rfft(vb * np.hanning(len(vb)), nfft))
        fv = np.fft.rfftfreq(nfft, np.median(np.diff(p["time"][pw])))
        bv = (fv >= 1.0) & (fv <= 10.0)
        f_probe = fv[bv][np.argmax(sv[bv])]
    run = json.loads((out / "run.json").read_text()) if (out / "run.json").exists() else {"status": "no run.json (stopped)"}
    res = {"strouhal_number": st, "max_drag_coefficient": cd_fit.max(),
           "max_lift_coefficient": cl_fit.max(), "pressure_difference_mean": dp}
    # The last frame: vorticity and speed binned on a grid of 2 dx.
    with h5py.File(out / "particles.h5", "r") as fh:
        keys = sorted(fh["frames"].keys())
        scene = str(fh.attrs.get("scene", ""))
        fr = fh["frames"][keys[-1]]
        tw_snap = float(fr.attrs["time"])
        x, v, k = fr["position"][:], fr["velocity"][:], fr["kind"][:]
    s = k == 0
    x, v = x[s], v[s]
    dx = float(next((a.split("=", 1)[1] for a in SETS if a.startswith("simulation.dx=")), 0.01))
    cell = 2 * dx
    nx, ny = int(np.ceil(2.2 / cell)), int(np.ceil(0.41 / cell))
    ix = np.clip((x[:, 0] / cell).astype(int), 0, nx - 1)
    iy = np.clip((x[:, 1] / cell).astype(int), 0, ny - 1)
    n = np.zeros((ny, nx))
    su, sv = np.zeros((ny, nx)), np.zeros((ny, nx))
    np.add.at(n, (iy, ix), 1)
    np.add.at(su, (iy, ix), v[:, 0])
    np.add.at(sv, (iy, ix), v[:, 1])
    with np.errstate(invalid="ignore"):
        ug, vg = su / n, sv / n
    omega = np.gradient(vg, cell, axis=1) - np.gradient(ug, cell, axis=0)
    speed = np.hypot(ug, vg)

    dt = np.median(np.diff(tw))
    # Report.
    dxs = " ".join(SETS) if SETS else "(as written: dx = 0.00804, D/12.4, particle shifting A = 2)"
    lines = ["# Schaefer & Turek 2D-2 (Re 100) through open boundaries", "",
             f"`cases/cylinder_re100_2d.toml` {dxs}: inlet with the parabolic profile (U_max 1.5 m/s,",
             "U_mean 1 m/s), outlet at " + ("the background pressure" if "background_pressure" in scene else "p = 0 (no background pressure)")
             + ", adami2012 wall particles for the channel and the",
             "cylinder, force from the force gauge on the cylinder's wall particles (sampled every",
             f"{dt:g} s). Window t in [{t0:.3f}, {t_end:.3f}] s ({len(tz) - 1} lift cycles). {run.get('steps', '?')} steps,",
             f"{float(run.get('wall_seconds', 'nan')):.0f} s wall on 1 thread ({run.get('status')}; a resumed run: its last part). Generated by `validation/cylinder_re100.py`.", "",
             ("**Shedding did not develop** in the window: no clear peak in the lift's spectrum (below 10 x the "
              f"1-10 Hz median) and the lift's oscillation in 1-10 Hz has amplitude {amp_band:.2f} (the benchmark's"
              " ~1), so St and Cl_max below measure the gauge's noise, not a shedding cycle." if prominence < 10 else
              f"Shedding: a clear lift peak at {f_fft:.3f} Hz ({prominence:.0f} x the band's median; the wake "
              f"probe's v at (0.25, 0.2) peaks at {f_probe:.3f} Hz), lift amplitude in 1-10 Hz {amp_band:.2f}"
              + (" (weak: the benchmark's ~1)." if amp_band < 0.7 else ".")), "",
             "| quantity | measured | benchmark bounds | off the nearer bound | issue 17 target |",
             "|---|---|---|---|---|"]
    for q, val in res.items():
        lo, hi = BOUNDS[q]
        off = 0.0 if lo <= val <= hi else (val - lo) / lo if val < lo else (val - hi) / hi
        tgt = TARGET.get(q)
        verdict = "" if tgt is None else (f"within {100 * tgt:g}%: " + ("met" if abs(off) <= tgt else "missed"))
        if q in ("strouhal_number", "max_lift_coefficient") and prominence < 10:
            verdict = "n/a: no shedding"
        lines.append(f"| {q} | {val:.4f} | {lo}–{hi} | {100 * off:+.1f}% | {verdict} |")
    lines += ["",
              f"Frequency: zero crossings f = {f_zero:.4f} Hz (St {f_zero * D / U_MEAN:.4f}), spectrum peak "
              f"f = {f_fft:.4f} Hz in 1-10 Hz (St {f_fft * D / U_MEAN:.4f}; the window resolves 1/{WINDOW:g} Hz; "
              f"peak {prominence:.1f} x the band's median). The lift's oscillation in 1-10 Hz: amplitude "
              f"sqrt(2) rms = {amp_band:.3f} (the benchmark's shedding: ~1).",
              f"Maxima from the fit (mean + 4 harmonics of f): Cd_max {cd_fit.max():.4f} (mean {cdw.mean():.4f},"
              f" min {cd_fit.min():.4f}), Cl_max {cl_fit.max():.4f} (min {cl_fit.min():.4f}, mean {clw.mean():+.4f}).",
              f"Raw samples in the window: Cd max {cdw.max():.4f}, Cl max {clw.max():.4f}, Cl min {clw.min():.4f};"
              f" per-cycle maxima of the samples: Cd {np.mean(cyc_cd) if cyc_cd else float('nan'):.4f}"
              f" ± {np.std(cyc_cd) if cyc_cd else float('nan'):.4f},"
              f" Cl {np.mean(cyc_cl) if cyc_cl else float('nan'):.4f} ± {np.std(cyc_cl) if cyc_cl else float('nan'):.4f}"
              f" (Cl min {np.mean(cyc_cl_min) if cyc_cl_min else float('nan'):.4f}).", "",
              f"![Cd, Cl](cylinder_re100{SUFFIX}_cd.png)", "", f"![wake](cylinder_re100{SUFFIX}_wake.png)", ""]
    (OUT / f"cylinder_re100{SUFFIX}.md").write_text("\n".join(lines))

    def lowpass(y, fc=10.0):
        Y = np.fft.rfft(y)
        Y[np.fft.rfftfreq(len(y), np.median(np.diff(t))) > fc] = 0
        return np.fft.irfft(Y, len(y))
    fig, ax = plt.subplots(3, 1, figsize=(7, 7))
    ax[0].plot(t, cd, lw=0.4, color="0.6", label="samples")
    ax[0].plot(t, lowpass(cd), lw=0.8, color="C0", label="below 10 Hz")
    ax[0].axhspan(*BOUNDS["max_drag_coefficient"], color="g", alpha=0.3, label="Cd_max bounds")
    ax[0].axvspan(t0, t_end, color="0.9", zorder=0)
    ax[0].set_ylabel("Cd")
    ax[0].set_ylim(0, 6)
    ax[0].legend(loc="upper right", fontsize=7, ncol=3)
    ax[1].plot(t, cl, lw=0.4, color="0.6", label="samples")
    ax[1].plot(t, lowpass(cl), lw=0.8, color="C1", label="below 10 Hz")
    ax[1].axhspan(*BOUNDS["max_lift_coefficient"], color="g", alpha=0.3, label="Cl_max bounds")
    ax[1].axvspan(t0, t_end, color="0.9", zorder=0)
    ax[1].set_ylabel("Cl")
    ax[1].set_ylim(-2, 2)
    ax[1].set_xlabel("t [s]")
    ax[1].legend(loc="upper right", fontsize=7, ncol=3)
    z = tw >= t_end - 1.0 - 1e-9
    zf = tf >= t_end - 1.0
    ax[2].plot(tw[z], cdw[z], ".", ms=2, color="C0", label="Cd samples")
    ax[2].plot(tf[zf], cd_fit[zf], color="C0", lw=1, label="Cd fit")
    ax[2].plot(tw[z], clw[z], ".", ms=2, color="C1", label="Cl samples")
    ax[2].plot(tf[zf], cl_fit[zf], color="C1", lw=1, label="Cl fit")
    ax[2].axhspan(*BOUNDS["max_drag_coefficient"], color="g", alpha=0.3)
    ax[2].axhspan(*BOUNDS["max_lift_coefficient"], color="g", alpha=0.3)
    ax[2].set_xlabel("t [s]")
    ax[2].set_title(f"last second; St = {st:.3f}", fontsize=9)
    ax[2].legend(loc="lower left", fontsize=7, ncol=4)
    fig.tight_layout()
    fig.savefig(OUT / f"cylinder_re100{SUFFIX}_cd.png", dpi=110)

    fig, ax = plt.subplots(2, 1, figsize=(10, 4.2))
    ext = [0, nx * cell, 0, ny * cell]
    im = ax[0].imshow(omega, origin="lower", extent=ext, cmap="RdBu_r", vmin=-60, vmax=60)
    fig.colorbar(im, ax=ax[0], label="vorticity [1/s]")
    im = ax[1].imshow(speed, origin="lower", extent=ext, cmap="viridis", vmin=0, vmax=2.0)
    fig.colorbar(im, ax=ax[1], label="|u| [m/s]")
    for a in ax:
        a.add_patch(plt.Circle((XC, YC), 0.05, color="k"))
        a.set_aspect("equal")
    ax[0].set_title(f"t = {tw_snap:g} s (fluid velocities binned on {cell:g} m cells)", fontsize=9)
    fig.tight_layout()
    fig.savefig(OUT / f"cylinder_re100{SUFFIX}_wake.png", dpi=120)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
