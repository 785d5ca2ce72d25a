#!/usr/bin/env bash
# Every C++ source and header is clang-format clean (.clang-format at the top). Usage: check_format.sh SOURCE_DIR
set -u
cd "$1" || exit 1
command -v clang-format >/dev/null || { echo "SKIP: clang-format is not installed (apt-get install clang-format)"; exit 77; }
files=$(find host plugins tests bench examples -name '*.cpp' -o -name '*.hpp' | grep -v '/build')
# shellcheck disable=SC2086
clang-format --dry-run --Werror $files
