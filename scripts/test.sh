#!/usr/bin/env bash
# Quick start, part 2: install what is missing, build everything and run the test suite.
#   scripts/test.sh             Release build, all tests (and the benchmarks are compiled)
#   scripts/test.sh --sanitize  AddressSanitizer + UndefinedBehaviorSanitizer build, all tests
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
if [ "${1:-}" = "--sanitize" ]; then
  dir=build/sanitize
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHBVP_SANITIZE=ON \
        -DHBVP_BUILD_BENCH=OFF >/dev/null
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1
else
  dir=build/test
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$dir" -j"$(nproc)"
ctest --test-dir "$dir" --output-on-failure -j"$(nproc)"
