#!/usr/bin/env bash
# Fresh Debian 12: install what is missing, build with tests, run the test suite (ctest).
set -euo pipefail
cd "$(dirname "$0")/.."
. tools/deps.sh
saren_install_deps
cmake -S . -B build-test -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build-test -j "$(nproc)"
cd build-test
ctest --output-on-failure -j "$(nproc)" --timeout 900
