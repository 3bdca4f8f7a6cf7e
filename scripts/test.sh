#!/usr/bin/env bash
# Install, build, and run every test through ctest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh" --test --venv
cd "$root/build"
ctest --output-on-failure -j"$(nproc)" "$@"
