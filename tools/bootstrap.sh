#!/usr/bin/env bash
# Fresh Debian 12: install what is missing, build (Release), run the default scenario.
set -euo pipefail
cd "$(dirname "$0")/.."
. tools/deps.sh
saren_install_deps
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j "$(nproc)"
./build/saren repose
