#!/usr/bin/env bash
# Installs what is missing, builds, and runs the default case (the README's first command).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
# One thread: on a shared machine a second OpenMP thread that has to wait for a busy core costs far
# more than it gains (docs/performance.md, "Threads on a shared machine"); pass --threads 2 on idle cores.
build/feedzone run cases/demo.toml --out results/demo --force --threads 1
echo "demo: summary at $(pwd)/results/demo/summary.json"
