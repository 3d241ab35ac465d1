#!/usr/bin/env bash
# Quick start, part one: set up and build (scripts/build.sh), then solve the office case.
# Prints the summary on stdout and the report folder (out/office/ unless --out is given).
# Extra arguments go to `exitance solve`, e.g. ./scripts/run-default.sh --quality draft
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

./scripts/build.sh
build/app/exitance solve cases/office/office.toml "$@"
