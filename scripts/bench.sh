#!/usr/bin/env bash
# Regenerates docs/benchmarks.md, docs/performance.md, docs/data/benchmarks.json and the
# pictures (docs/images/bench_times.png, docs/images/path_quality_*.png).
#   scripts/bench.sh            full run: 10 environments per size, 9^2 .. 2049^2, every shared map
#   scripts/bench.sh --quick    smoke test: 3 environments, up to 257^2, short budgets
# Any further options go to bench_paper (--budget S, --map-budget S, --envs N, --max-size N,
# --no-maps, --paper-limit S: past S seconds of the paper suite, one environment per further
# size); see bench/bench_paper.cpp.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
if ! command -v gnuplot >/dev/null; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "hbvp: error: gnuplot is missing (Debian package gnuplot-nox); run this as root" >&2
    exit 2
  fi
  echo "hbvp: installing gnuplot-nox" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends gnuplot-nox >/dev/null
fi
dir=build/bench
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DHBVP_BUILD_TESTS=OFF >/dev/null
cmake --build "$dir" -j"$(nproc)" --target bench_paper
work="$dir/paper"
"$dir/bench/bench_paper" --docs docs --work "$work" "$@"
gnuplot "$work/bench_times.gp"
echo "hbvp: wrote docs/benchmarks.md, docs/performance.md, docs/data/benchmarks.json, docs/images/"
