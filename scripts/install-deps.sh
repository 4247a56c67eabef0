#!/usr/bin/env bash
# Installs the Debian packages hbvp needs, only those missing. Run as root on Debian 12.
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(cmake g++ make pkg-config libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev
          libyaml-cpp-dev libpng-dev zlib1g-dev nlohmann-json3-dev libeigen3-dev
          pybind11-dev python3-dev python3-numpy python3-pytest python3-scipy python3-matplotlib
          libcpp-httplib-dev chromium)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "hbvp: installing ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then
    echo "hbvp: error: missing packages (${missing[*]}); run this as root" >&2
    exit 2
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
# The viewer's browser tests: Playwright from the npm registry (the version in
# server/tests/browser/package-lock.json), driving Debian's chromium; no browser download.
# Playwright needs Node.js 20 or later.
browser=server/tests/browser
if [ ! -d "$browser/node_modules" ]; then
  if command -v npm >/dev/null 2>&1; then
    PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --prefix "$browser" --no-fund --no-audit >/dev/null
  else
    echo "hbvp: warning: no npm; the viewer's browser tests will not run (install Node.js 20+)" >&2
  fi
fi
