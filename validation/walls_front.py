# Dam-break front against Koshizuka & Oka and Martin & Moyce (1 <= T <= 2.6) from a run of cases/dam_break_2d.toml.
# Usage: python validation/walls_front.py OUTDIR DX   (needs numpy, h5py; reference CSV in ../shared/reference or validation/reference)
import h5py, numpy as np, sys, math, csv
d = sys.argv[1]; a = 0.146; dx = float(sys.argv[2])
f = h5py.File(d + '/particles.h5', 'r')
ref = [r for r in csv.reader(l for l in open(next(p for p in ['../shared/reference/dam_break_front.csv', 'validation/reference/dam_break_front.csv'] if __import__('os').path.exists(p))) if not l.startswith('#'))][1:]
def series(src):
    rows=[r for r in ref if r[0]==src]; return np.array([float(r[1]) for r in rows]), np.array([float(r[2]) for r in rows])
ko=series('koshizuka_oka_1996'); mm=series('martin_moyce_a2.25in')
scale = math.sqrt(2*9.81/a); worst_both=0; worst_near=0; lines=[]
for n in sorted(f['frames']):
    g=f['frames'][n]; T=g.attrs['time']*scale
    if T < 1 or T > 2.6: continue
    k=g['kind'][:]; x=g['position'][:][k==0]
    z=x[x[:,1]<2*dx,0].max()/a
    eko=z/np.interp(T,*ko)-1; emm=z/np.interp(T,*mm)-1
    worst_both=max(worst_both,abs(eko),abs(emm)); worst_near=max(worst_near,min(abs(eko),abs(emm)))
    lines.append(f"T {T:.2f} Z/a {z:.3f} KO {100*eko:+.1f}% MM {100*emm:+.1f}% Ritter {'AHEAD' if z>1+2*T else 'ok'}")
print("\n".join(lines[::3])); print(f"{d}: worst vs both {100*worst_both:.1f}%, vs nearer {100*worst_near:.1f}%")
