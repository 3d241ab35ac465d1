#!/usr/bin/env bash
# Quick start, part two: set up and build (scripts/build.sh), then run the whole test suite.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

./scripts/build.sh
ctest --test-dir build --output-on-failure -j2
