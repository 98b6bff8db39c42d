# Still-tank check: peak and final max/rms fluid speed over the frames of a run, in % of sqrt(gH).
# Usage: python validation/walls_still.py OUTDIR [H]   (needs numpy, h5py)
import h5py, numpy as np, sys, math
d = sys.argv[1]; H = float(sys.argv[2]) if len(sys.argv) > 2 else 0.5
f = h5py.File(d + '/particles.h5', 'r')
names = sorted(f['frames'])
s = math.sqrt(9.81 * H)
out = []
for n in names:
    g = f['frames'][n]; k = g['kind'][:]; fl = k == 0
    v = np.linalg.norm(g['velocity'][:][fl], axis=1); x = g['position'][:][fl]
    i = np.argmax(v)
    out.append((g.attrs['time'], v.max() / s, np.sqrt((v**2).mean()) / s, x[i]))
mx = max(o[1] for o in out); rm = max(o[2] for o in out)
t, m, r, where = max(out, key=lambda o: o[1])
print(f"{d}: max|v|/sqrt(gH) peak {100*m:.2f}% at t={t:.2f} x={where}, rms peak {100*rm:.3f}%, last frame max {100*out[-1][1]:.2f}% rms {100*out[-1][2]:.3f}%")
