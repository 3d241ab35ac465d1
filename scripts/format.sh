#!/usr/bin/env bash
# The C++ sources against .clang-format: `scripts/format.sh` checks (exit 1 and the first
# differences where a file is not formatted), `scripts/format.sh --fix` rewrites them.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
tool=$(command -v clang-format-14 || command -v clang-format || true)
[[ -n $tool ]] || { echo "format.sh: clang-format is not installed (scripts/setup.sh installs it)" >&2; exit 2; }
mapfile -t files < <(git ls-files '*.cpp' '*.h')
if [[ ${1:-} == --fix ]]; then
    "$tool" -i "${files[@]}"
else
    if ! report=$("$tool" --dry-run -Werror "${files[@]}" 2>&1); then
        head -40 <<<"$report" >&2
        echo "format.sh: these files are not as .clang-format lays them out; run scripts/format.sh --fix" >&2
        exit 1
    fi
fi
