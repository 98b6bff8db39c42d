#!/usr/bin/env bash
# Peers side by side (issue 5 part 5; not in CI): a throwaway virtual environment with PySPH and
# SPlisHSPlasH's pysplishsplash from the package index, the same 2D dam break as
# bench/peer_dam_break_2d.toml (1 m x 2 m column, 4 m x 4 m tank) at the same spacing in each code,
# THREADS threads each (1), to t = END; prints throughput and front error against Martin & Moyce.
#   bash bench/peers/run.sh            (DX=0.03 → ~2,200 fluid particles; ~5-10 min on 2 cores)
set -uo pipefail
cd "$(dirname "$0")/../.."
# THREADS=1 by default: on a shared 2-core machine OpenMP codes run slower with 2 threads than 1.
DX=${DX:-0.03} END=${END:-0.6} EVERY=${EVERY:-0.02} THREADS=${THREADS:-1}
work=${WORK:-$(mktemp -d)}
venv=$work/venv
echo "machine: $(nproc)-core $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs) VM; load $(cut -d' ' -f1-3 /proc/loadavg); $(date -u +%FT%TZ)"
if [[ ! -x $venv/bin/python ]]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q --upgrade pip setuptools wheel cython numpy h5py
  "$venv/bin/pip" install -q pysph || echo "PySPH: pip install failed"
  "$venv/bin/pip" install -q pysplishsplash || echo "pysplishsplash: pip install failed"
fi
py=$venv/bin/python
cargo build --release -p sph-cli >/dev/null 2>&1
dirs=()
mem() { /usr/bin/time -f %M -o "$1.rss" "${@:2}"; } # peak resident set [KiB] into RUN_DIR.rss
# ours: the weakly compressible scheme as the scene has it (boundary force particles), then the
# divergence-free scheme (dfsph needs pressure-carrying walls: adami2012 wall particles)
mem "$work/sph" ./target/release/sph run bench/peer_dam_break_2d.toml --out "$work/sph" --quiet --threads "$THREADS" \
  --set simulation.dx=$DX --set simulation.end_time=$END --set simulation.output_interval=$EVERY \
  && "$py" bench/peers/ours_fronts.py "$work/sph" $DX && dirs+=("$work/sph")
mem "$work/sph_dfsph" ./target/release/sph run bench/peer_dam_break_2d.toml --out "$work/sph_dfsph" --quiet --threads "$THREADS" \
  --set simulation.dx=$DX --set simulation.end_time=$END --set simulation.output_interval=$EVERY \
  --set simulation.scheme=dfsph --set 'boundary[0].model=adami2012' \
  && "$py" bench/peers/ours_fronts.py "$work/sph_dfsph" $DX "DFSPH, Wendland C2, CFL 0.2, adami2012 walls" && dirs+=("$work/sph_dfsph")
# PySPH (its first run compiles its kernels with Cython: excluded from its solver time)
if OMP_NUM_THREADS=$THREADS mem "$work/pysph" "$py" bench/peers/pysph_dam_break.py $DX $END $EVERY "$work/pysph" > "$work/pysph.log" 2>&1; then
  dirs+=("$work/pysph")
else
  echo "PySPH failed:"; tail -5 "$work/pysph.log"
fi
# SPlisHSPlasH: the wheel's bundled libGLdispatch crashes (SIGSEGV in __glDispatchInit, called from
# the system libGLX at import); preloading the system libGLdispatch avoids it.
gl=$(ls /lib/x86_64-linux-gnu/libGLdispatch.so.0 /usr/lib64/libGLdispatch.so.0 2>/dev/null | head -1)
for m in ${SPLISH_METHODS:-dfsph wcsph}; do
  if LD_PRELOAD=$gl OMP_NUM_THREADS=$THREADS mem "$work/splish_$m" "$py" bench/peers/splishsplash_dam_break.py $DX $END $EVERY "$work/splish_$m" $m > "$work/splish_$m.log" 2>&1; then
    dirs+=("$work/splish_$m")
  else
    echo "SPlisHSPlasH $m failed:"; tail -5 "$work/splish_$m.log"
  fi
done
"$py" bench/peers/compare.py validation/reference/dam_break_front.csv $DX "${dirs[@]}"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg); work dir $work"
