#!/usr/bin/env bash
# Stability at the extremes, long cases (issue 5 part 3): the CFL sweep per kernel (up to 3 × h/c0
# with a fixed dt beyond 1), the disorder sweep, and the 100,000-step hydrostatic run; then the
# fast cases CI also runs. The tables and per-run lines land in validation/stability/output.txt;
# validation/stability.md is written from them. ~15-25 min on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=validation/stability/output.txt
{
  echo "# $(date -u +%FT%TZ) $(uname -n) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2) ($(nproc) cores)"
  cargo test --release --test stability -- --ignored --nocapture --test-threads 1 2>&1
  cargo test --release --test stability -- --nocapture --test-threads 1 2>&1
} | grep --line-buffered -v '^\s*Compiling' | tee "$out"
