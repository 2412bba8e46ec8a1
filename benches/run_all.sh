#!/usr/bin/env bash
# Reproduces every table of docs/BENCHMARKS.md (and docs/bench-planners.png) in one run:
#   pip install -r benches/peers/requirements.txt   # once; ogr2ogr comes from gdal-bin
#   benches/run_all.sh
# Environment: CARGO_TARGET_DIR (default: target), PYTHON (default: python3),
# ENCROUTE_BENCH_SKIP_PY_INSTALL=1 to bench the `encroute` package already installed instead
# of building and installing ./py first, PEERS_ARGS for extra arguments to peers.py.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target}"
PY="${PYTHON:-python3}"
# The grid bench runs `python3` for GDAL's side: let it find the same interpreter.
case "$PY" in */*) PATH="$(cd "$(dirname "$PY")" && pwd):$PATH"; export PATH ;; esac
RESULTS=target/bench-results
mkdir -p "$RESULTS"
start=$(date +%s)
uptime_start=$(uptime)
echo "run_all: $uptime_start"

cargo build --release --bin plan
if [ "${ENCROUTE_BENCH_SKIP_PY_INSTALL:-0}" != 1 ]; then
    "$PY" -m pip install --quiet --force-reinstall --no-deps ./py
fi

cargo bench -p encroute-s57 --bench decode
ENCROUTE_BENCH_GDAL=1 cargo bench -p encroute-grid --bench grid | tee "$RESULTS/grid-bench.txt"
cargo bench -p encroute-planner --bench plan 2>&1 | tee "$RESULTS/plan-bench.txt"
# Portfolio: the Great Lakes index cold and warm, routes of growing length, windows against one
# grid (docs/BENCHMARKS.md, "Portfolio"); each route in its own process for its peak memory.
cargo build --release --example portfolio_routes
"$CARGO_TARGET_DIR/release/examples/portfolio_routes" index | tee "$RESULTS/portfolio.txt"
for k in 0 1 2 3 4 5; do
    "$CARGO_TARGET_DIR/release/examples/portfolio_routes" route "$k" | tee -a "$RESULTS/portfolio.txt"
done
"$CARGO_TARGET_DIR/release/examples/portfolio_routes" single 45 | tee -a "$RESULTS/portfolio.txt"

# shellcheck disable=SC2086
"$PY" benches/peers/peers.py --plan "$CARGO_TARGET_DIR/release/plan" ${PEERS_ARGS:-}
# The route check (docs/BENCHMARKS.md, "Route check"): criterion in process, then against
# GDAL + shapely in Python.
cargo bench -p encroute-check --bench check 2>&1 | tee "$RESULTS/check-bench.txt"
"$PY" benches/peers/check_peer.py --plan "$CARGO_TARGET_DIR/release/plan"
"$PY" benches/peers/criterion_tables.py --run-summary "$start" "$uptime_start"
echo "run_all: done in $(( $(date +%s) - start )) s; $(uptime)"
