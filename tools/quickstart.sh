#!/usr/bin/env bash
# breach quick start on Debian 12: install what is missing, build, then run the main job or the tests.
#
#   tools/quickstart.sh run  [breach run arguments]   install + build + `breach run` (bundled ro-ro case)
#   tools/quickstart.sh test [ctest arguments]        install + build + the whole test suite (CTest)
#
# Environment: BUILD_DIR (default build), BREACH_WARNINGS_AS_ERRORS=ON|OFF (default OFF; CI sets ON),
# BREACH_SANITIZERS=ON|OFF (ASan + UBSan build, default OFF).
set -euo pipefail

mode="${1:-}"
case "$mode" in
  run|test) shift ;;
  *) echo "usage: $0 run|test [arguments]" >&2; exit 2 ;;
esac

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

# Debian packages the build needs (tools/packages.txt, one per line).
mapfile -t packages < <(grep -vE '^\s*(#|$)' tools/packages.txt)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "quickstart: installing ${missing[*]}" >&2
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

build_dir="${BUILD_DIR:-build}"
jobs="$(nproc)"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release \
  -DBREACH_WARNINGS_AS_ERRORS="${BREACH_WARNINGS_AS_ERRORS:-OFF}" \
  -DBREACH_SANITIZERS="${BREACH_SANITIZERS:-OFF}" >/dev/null
cmake --build "$build_dir" -j "$jobs"

if [ "$mode" = run ]; then
  exec "$build_dir/bin/breach" run "$@"
else
  cd "$build_dir"
  exec ctest --output-on-failure -j "$jobs" "$@"
fi
