# Start-up balance of a tank at rest: the acceleration of every fluid particle in the first force
# evaluation, recomputed from frame 0 of a run (positions, densities, masses, pressures) with the
# solver's formulas for `adami2012` walls (Wendland C2, h = 2 dx; the symmetric pressure term; the
# wall pressure extrapolated as in Adami, Hu & Adams 2012, eq. 27), with the wall particles above
# the free surface kept ("all walls", as before the dry wall particles) and left out ("dry left
# out", the solver now). Prints the largest deviation of a particle's acceleration from that of
# the particle nearest the tank's centre at its height (validation/walls.md, "Free-surface corners").
# Usage: python validation/walls_start.py OUTDIR DIM DX      (needs numpy, h5py)
import h5py, numpy as np, sys, math


def wendland(r, h, d):
    q = r / h
    s = 7 / (4 * math.pi * h * h) if d == 2 else 21 / (16 * math.pi * h**3)
    w = np.where(q < 2, s * (1 - q / 2)**4 * (2 * q + 1), 0.0)
    dw = np.where(q < 2, s * (-5 * q) * (1 - q / 2)**3 / h, 0.0)
    return w, np.where(r > 0, dw / np.maximum(r, 1e-300), 0.0)


def pairs_within(x, y, rc):
    out_i, out_j = [], []
    for s in range(0, len(x), 512):
        d2 = ((x[s:s + 512, None, :] - y[None, :, :])**2).sum(-1)
        ii, jj = np.nonzero(d2 < rc * rc)
        out_i.append(ii + s); out_j.append(jj)
    return np.concatenate(out_i), np.concatenate(out_j)


d_out, d, dx = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
h = 2 * dx
f = h5py.File(d_out + '/particles.h5', 'r')
fr = f['frames'][sorted(f['frames'])[0]]
x = fr['position'][:][:, :d]; fl = fr['kind'][:] == 0
g = np.zeros(d); g[-1] = -9.81
xf, rhof, mf, pf, xw = x[fl], fr['density'][:][fl], fr['mass'][:][fl], fr['pressure'][:][fl], x[~fl]
rho0 = 1000.0; c0 = 10 * math.sqrt(2 * 9.81 * (xf[:, -1].max() - xf[:, -1].min() + dx)); B = rho0 * c0**2 / 7
# Wall pressure, eq. 27 with each fluid neighbour's own density in the hydrostatic term.
i, j = pairs_within(xw, xf, 2 * h)
rij = xw[i] - xf[j]; w, _ = wendland(np.linalg.norm(rij, axis=1), h, d)
sw = np.zeros(len(xw)); sp = np.zeros(len(xw)); sr = np.zeros((len(xw), d))
np.add.at(sw, i, w); np.add.at(sp, i, pf[j] * w); np.add.at(sr, i, rij * (rhof[j] * w)[:, None])
pw = np.where(sw > 0, (sp + sr @ g) / np.where(sw > 0, sw, 1), 0.0)
rhow = np.maximum(rho0 * np.maximum(1 + pw / B, 1e-9)**(1 / 7), 0.1 * rho0)
for label, keep in [("all walls", np.ones(len(xw), bool)), ("dry left out", pw > 0)]:
    X = np.vstack([xf, xw[keep]]); rho = np.concatenate([rhof, rhow[keep]])
    m = np.concatenate([mf, rhow[keep] * dx**d]); p = np.concatenate([pf, pw[keep]])
    a_i, a_j = pairs_within(xf, X, 2 * h); sel = a_i != a_j; a_i, a_j = a_i[sel], a_j[sel]
    r = X[a_i] - X[a_j]; _, fac = wendland(np.linalg.norm(r, axis=1), h, d)
    a = np.zeros((len(xf), d)) + g
    np.add.at(a, a_i, -(fac * (p[a_i] / rho[a_i]**2 + p[a_j] / rho[a_j]**2) * m[a_j])[:, None] * r)
    dev = np.zeros_like(a); ctr = xf.mean(0)
    for z in np.unique(np.round(xf[:, -1], 6)):
        row = np.where(np.abs(xf[:, -1] - z) < 1e-6)[0]
        dev[row] = a[row] - a[row[np.argmin(((xf[row, :-1] - ctr[:-1])**2).sum(1))]]
    n = np.linalg.norm(dev, axis=1); k = np.argmax(n)
    print(f"{label}: largest deviation {n[k] / 9.81:.4f} g at {np.round(xf[k], 3)} ({np.round(dev[k] / 9.81, 4)} g)")
