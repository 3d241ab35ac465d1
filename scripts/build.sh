#!/usr/bin/env bash
# Set-up shared by run-default.sh and test.sh: installs the Debian 12 packages that are
# missing (scripts/setup.sh), then configures and builds exitance (Release, Ninja) into build/.
# With CI=true the build treats warnings as errors.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

./scripts/setup.sh

configure=(cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release)
if [[ "${CI:-}" == "true" ]]; then
  configure+=(-DEXITANCE_WERROR=ON)
fi
"${configure[@]}"
cmake --build build -j2
