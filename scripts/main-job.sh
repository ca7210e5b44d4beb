#!/usr/bin/env bash
# The main job: builds cspz (installing missing Debian packages) and runs it end to end.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build/release -j "$(nproc)" --target cspz
tool=build/release/tools/cspz/cspz
"$tool" --version
"$tool" --help
