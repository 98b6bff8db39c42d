#!/usr/bin/env bash
# Throughput benchmark: cases/dam_break_2d.toml at ~10k, 100k and 1M particles with 1 and 2 threads,
# and the peers' geometry (bench/peer_dam_break_2d.toml) for time-to-solution. Prints a Markdown
# table (paste into bench/RESULTS.md). Run on a quiet machine: `bash bench/run.sh`.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p sph-cli >/dev/null 2>&1
SPH=./target/release/sph
tmp=$(mktemp -d)
json() { python3 -c "import json,sys; d=json.load(open('$1')); print(d['$2'])"; }
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(free -g | awk '/Mem/{print $2}') GiB"
echo
echo "| fluid particles | all particles | threads | steps | wall s | particle-steps/s | sim-s per wall-s | peak RSS MB | RSS B/particle |"
echo "|---|---|---|---|---|---|---|---|---|"
for spec in "0.00206:400" "0.000653:120" "0.0002065:25"; do
  dx=${spec%%:*}; steps=${spec#*:}
  for t in 1 2; do
    out=$tmp/db_${dx}_$t
    $SPH run cases/dam_break_2d.toml --out "$out" --quiet --threads $t \
      --set simulation.dx=$dx --set simulation.max_steps=$steps --set simulation.output_interval=100
    n=$(json $out/run.json n_fluid); nb=$(json $out/run.json n_boundary)
    wall=$(json $out/run.json wall_seconds); ps=$(json $out/run.json particle_steps_per_second)
    simt=$(json $out/run.json time); rss=$(json $out/run.json peak_rss_bytes)
    python3 -c "n=$n+$nb; print(f'| {$n:,} | {n:,} | $t | $steps | {$wall:.1f} | {$ps/1e6:.2f} M | {$simt/$wall:.2e} | {$rss/1e6:.0f} | {$rss/n:.0f} |')"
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
