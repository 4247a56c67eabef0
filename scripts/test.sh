#!/usr/bin/env bash
# Quick start, part 2: install what is missing, build everything and run the test suite.
#   scripts/test.sh             Release build, all tests (and the benchmarks are compiled)
#   scripts/test.sh --sanitize  AddressSanitizer + UndefinedBehaviorSanitizer build, all tests
# The Release run then installs hbvp to a temporary prefix and builds and runs examples/cpp
# against it with find_package(hbvp), as a user's project would, and installs the Python
# package to a staging root and imports it from there. The ctest suite includes the Python
# tests (pytest, Release only: the sanitised build leaves the bindings out).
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
# The sanitised run leaves out the browser tests: the Release run drives the page, and the
# server's C++ tests run under the sanitizers.
if [ "${1:-}" = "--sanitize" ]; then
  ctest --test-dir "$dir" --output-on-failure -j"$(nproc)" -LE browser
else
  ctest --test-dir "$dir" --output-on-failure -j"$(nproc)"
fi
if [ "${1:-}" != "--sanitize" ]; then
  prefix=$(mktemp -d)
  trap 'rm -rf "$prefix"' EXIT
  cmake --install "$dir" --prefix "$prefix/install" >/dev/null
  cmake -S examples/cpp -B "$prefix/example" -DCMAKE_PREFIX_PATH="$prefix/install" >/dev/null
  cmake --build "$prefix/example" -j"$(nproc)" >/dev/null
  "$prefix/example/plan_map" data/maps/arena2.map 1 112 268 190
  "$prefix/install/bin/hbvp" --version
  # Bad input: exit 2 and one line.
  status=0
  "$prefix/example/plan_map" data/maps/arena2.map 1 112 0 0 2>"$prefix/err" || status=$?
  if [ "$status" != 2 ] || [ "$(wc -l <"$prefix/err")" != 1 ]; then
    echo "examples/cpp: a start on an obstacle gave exit $status and: $(cat "$prefix/err")" >&2
    exit 1
  fi
  echo "examples/cpp: built against the installed package, ran, and rejected bad input"
  # The Python package as scripts/demo.sh installs it, under a staging root, imported from
  # another folder by Debian's python3.
  DESTDIR="$prefix/py" cmake --install "$dir" --component python >/dev/null
  site=$(find "$prefix/py" -type d -name hbvp -path '*-packages/*' -printf '%h\n' | head -n 1)
  map="$PWD/data/maps/arena2.map"
  (cd "$prefix" && PYTHONPATH="$site" /usr/bin/python3 -c "
import hbvp
m = hbvp.read_map('$map')
s = hbvp.solve(m, [(112, 1)])
p = s.trace((190, 268))
assert hbvp.__file__.startswith('$site') and s.converged and p.reached, (hbvp.__file__, s, p)
print('python: the installed package solved arena2:', s.report.brief())")
fi
