#!/usr/bin/env bash
# Formats libcsg's C++ sources with clang-format 14 and the repository's .clang-format.
#   scripts/format.sh           rewrite the files in place
#   scripts/format.sh --check   change nothing; list the files that differ and exit 1 if any do
# Version 14 is pinned because clang-format's output changes between releases.
set -euo pipefail
cd "$(dirname "$0")/.."
fmt=$(command -v clang-format-14 || true)
if [[ -z "$fmt" ]]; then
  echo "format: clang-format-14 not found (scripts/install-deps.sh --test installs it)" >&2
  exit 77
fi
mapfile -t files < <(git ls-files 'include/*.hpp' 'src/*.cpp' 'src/*.hpp' 'tools/*.cpp' 'tools/*.hpp' \
  'tests/*.cpp' 'tests/*.hpp' 'bench/*.cpp' 'bench/*.hpp' 'python/*.cpp' 2>/dev/null || true)
if ((${#files[@]} == 0)); then
  # Not a git checkout (an unpacked release): every source under the usual folders.
  mapfile -t files < <(find include src tools tests bench python -name '*.cpp' -o -name '*.hpp' 2>/dev/null | sort)
fi
if [[ "${1:-}" == "--check" ]]; then
  bad=0
  for f in "${files[@]}"; do
    [[ -f "$f" ]] || continue
    if ! "$fmt" --style=file "$f" | cmp -s - "$f"; then echo "format: $f differs from .clang-format"; bad=1; fi
  done
  ((bad == 0)) && echo "format: ${#files[@]} files follow .clang-format"
  exit $bad
fi
"$fmt" --style=file -i "${files[@]}"
