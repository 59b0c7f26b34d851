#!/usr/bin/env bash
# Configures and builds lumis (Release, warnings as errors) into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
"tools/setup.sh"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DLUMIS_WERROR=ON "$@" > /dev/null
cmake --build build -j"$(nproc)"
