#!/usr/bin/env bash
# FormatCheck: every C++ and CUDA source of the repository is as .clang-format has it.
# The style is fixed with clang-format 14 (Debian bookworm's, which setup.sh installs);
# other versions format some constructs differently, so they skip (77) rather than fail.
# To reformat: clang-format -i $(the files listed below).
set -u
src=${1:?usage: check_format.sh SOURCE_DIR}
cf=${CLANG_FORMAT:-clang-format}
if ! command -v "$cf" >/dev/null 2>&1; then
  echo "FormatCheck: clang-format not found (setup.sh installs it): skipped"
  exit 77
fi
major=$("$cf" --version | sed -n 's/.*version \([0-9]*\).*/\1/p')
if [ "$major" != 14 ]; then
  echo "FormatCheck: clang-format $major found, the style is fixed with version 14: skipped"
  exit 77
fi
cd "$src" || exit 1
mapfile -t files < <(find cuda vtkVFRayMapper plugin Testing -type f \
  \( -name '*.h' -o -name '*.cpp' -o -name '*.cxx' -o -name '*.cu' -o -name '*.cuh' \) | sort)
if ! "$cf" --dry-run -Werror "${files[@]}"; then
  echo "FormatCheck: the files above differ from .clang-format's style; run clang-format -i on them"
  exit 1
fi
echo "FormatCheck: ${#files[@]} files formatted as .clang-format has them"
