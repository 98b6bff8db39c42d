#!/usr/bin/env bash
# Throughput benchmark: cases/dam_break_2d.toml at ~10k, 100k and 1M particles with 1 and 2 threads,
# and the peers' geometry (bench/peer_dam_break_2d.toml) for time-to-solution. Prints a Markdown
# table (paste into bench/RESULTS.md). Run on a quiet machine: `bash bench/run.sh`. With
# SPH_OLD=path/to/an/older/sph the older build runs beside this one, alternating, in the same run.
# The 100k "bare" row is the same scene with no optional term (no viscosity, artificial viscosity or
# density diffusion: the pressure and continuity pairs alone). All rows use --set simulation.cfl=0.2
# so the step count per run is the same for every build.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p sph-cli >/dev/null 2>&1
SPH=./target/release/sph
tmp=$(mktemp -d)
json() { python3 -c "import json,sys; d=json.load(open('$1')); print(d['$2'])"; }
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(free -g | awk '/Mem/{print $2}') GiB"
echo
BINS=(${SPH_OLD:+"old=$SPH_OLD"} "new=$SPH")
BARE=(--set 'simulation.density_diffusion={ model = "molteni2009", delta = 0 }' --set simulation.artificial_viscosity=0 --set 'fluid[0].viscosity=0')
echo "| build | fluid particles | all particles | threads | steps | wall s | particle-steps/s | sim-s per wall-s | peak RSS MB | RSS B/particle |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for spec in "0.00206:400:" "0.000653:120:" "0.000653:120:bare" "0.0002065:25:"; do
  IFS=: read -r dx steps bare <<< "$spec"
  extra=(); [[ -n "$bare" ]] && extra=("${BARE[@]}")
  for t in 1 2; do
    for bin in "${BINS[@]}"; do
      name=${bin%%=*}; exe=${bin#*=}
      out=$tmp/db_${dx}_${t}_$name
      "$exe" run cases/dam_break_2d.toml --out "$out" --quiet --threads $t "${extra[@]}" --set simulation.cfl=0.2 \
        --set simulation.dx=$dx --set simulation.max_steps=$steps --set simulation.output_interval=100
      n=$(json $out/run.json n_fluid); nb=$(json $out/run.json n_boundary); nw=$(json $out/run.json n_wall)
      wall=$(json $out/run.json wall_seconds); ps=$(json $out/run.json particle_steps_per_second)
      simt=$(json $out/run.json time); rss=$(json $out/run.json peak_rss_bytes)
      python3 -c "n=$n+$nb+$nw; print(f'| $name{\" (bare)\" if \"$bare\" else \"\"} | {$n:,} | {n:,} | $t | $steps | {$wall:.1f} | {$ps/1e6:.2f} M | {$simt/$wall:.2e} | {$rss/1e6:.0f} | {$rss/n:.0f} |')"
    done
  done
done
echo
echo "Peers' geometry, to t = 0.45 s (time to solution):"
echo
echo "| threads | particles | steps | mean dt s | wall s | particle-steps/s | sim-s per wall-s |"
echo "|---|---|---|---|---|---|---|"
for t in 1 2; do
  out=$tmp/peer_$t
  $SPH run bench/peer_dam_break_2d.toml --out "$out" --quiet --threads $t
  n=$(json $out/run.json n_fluid); nb=$(json $out/run.json n_boundary); steps=$(json $out/run.json steps)
  wall=$(json $out/run.json wall_seconds); ps=$(json $out/run.json particle_steps_per_second); simt=$(json $out/run.json time)
  python3 -c "print(f'| $t | {$n+$nb:,} ({$n:,} fluid) | $steps | {$simt/$steps:.2e} | {$wall:.1f} | {$ps/1e6:.2f} M | {$simt/$wall:.4f} |')"
done
rm -rf "$tmp"
