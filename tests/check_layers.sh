#!/usr/bin/env bash
# Every folder of src/ includes only folders below it, in the order src/CMakeLists.txt gives:
# util and grid (the vocabulary), kernels, qspace, multigrid, logspace, exact, solver, search,
# path, plan; io on top of the core, json (the reports for the CLI and Python) beside it. Prints each include that points up, and fails if any does.
set -euo pipefail
cd "$(dirname "$0")/../src"
rank() {
  case $1 in
    util | grid) echo 0 ;;
    kernels) echo 1 ;;
    qspace) echo 2 ;;
    multigrid) echo 3 ;;
    logspace) echo 4 ;;
    exact) echo 5 ;;
    solver) echo 6 ;;
    search) echo 7 ;;
    path) echo 8 ;;
    plan) echo 9 ;;
    io) echo 10 ;;
    json) echo 11 ;;
    *) echo 99 ;;
  esac
}
status=0
for f in */*.cpp */*.hpp; do
  d=${f%%/*}
  if [ "$(rank "$d")" = 99 ]; then
    echo "src/$d/: a folder with no place in the order (add it to tests/check_layers.sh)"
    status=1
  fi
  for inc in $(grep -oE '^#include "[a-z_]+/' "$f" | sed 's/#include "//; s/\///' | sort -u); do
    [ "$inc" = hbvp ] && continue
    if [ "$(rank "$inc")" -gt "$(rank "$d")" ]; then
      echo "src/$f includes $inc/, a folder above $d/"
      status=1
    fi
  done
done
exit $status
