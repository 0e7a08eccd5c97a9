#!/usr/bin/env bash
# Installs what is missing, builds, and runs the default case (the README's first command).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build/feedzone run cases/demo.toml --out results/demo --force
echo "demo: summary at $(pwd)/results/demo/summary.json"
