#!/usr/bin/env bash
# Quick start, part 1: install what is missing, build in Release, plan on the bundled map, and
# install the Python package for Debian's /usr/bin/python3 (`import hbvp` from any folder).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DHBVP_BUILD_TESTS=OFF \
      -DHBVP_BUILD_BENCH=OFF >/dev/null
cmake --build build/release -j"$(nproc)" --target hbvp _hbvp >/dev/null
cmake --install build/release --component python >/dev/null
(cd / && /usr/bin/python3 -c "import hbvp; print('Python: hbvp', hbvp.__version__, 'in', hbvp.__path__[0])")
build/release/apps/hbvp plan data/maps/arena2.map --goal 1,112 \
  --start 268,190 --start 273,207 --start 110,60 --start 130,150 --png demo.png
