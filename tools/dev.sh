#!/usr/bin/env bash
# shotdyn developer entry point; the README's quick start.
#
#   tools/dev.sh run [ARGS...]   install missing packages, build, run `shotdyn run ARGS` (default case)
#   tools/dev.sh test            install missing packages, build with warnings as errors, run ctest
#   tools/dev.sh sanitize        Debug build with ASan + UBSan, unit tests (not the validation runs)
#   tools/dev.sh validate        full-size validation checks and their plots (minutes)
#
# Packages come from Debian 12 only (apt-get); nothing is downloaded at build time.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${SHOTDYN_BUILD_DIR:-$ROOT/build/release}"
JOBS="${SHOTDYN_JOBS:-$(nproc)}"

PACKAGES=(cmake ninja-build g++ pkg-config
          libsundials-dev libsuitesparse-dev libeigen3-dev libtomlplusplus-dev libcli11-dev
          nlohmann-json3-dev libgtest-dev libbenchmark-dev python3 python3-matplotlib
          libopenmpi-dev openmpi-bin)

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "dev.sh: installing missing Debian packages: ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
}

configure_and_build() {
  cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >&2
  cmake --build "$BUILD" -j "$JOBS" >&2
}

cmd="${1:-}"
[ $# -gt 0 ] && shift
case "$cmd" in
  run)
    install_missing
    configure_and_build
    exec "$BUILD/apps/shotdyn" run "$@"
    ;;
  test)
    install_missing
    configure_and_build -DSHOTDYN_WARNINGS_AS_ERRORS=ON
    ctest --test-dir "$BUILD" --output-on-failure -j "$JOBS" "$@"
    ;;
  sanitize)
    install_missing
    BUILD="${SHOTDYN_BUILD_DIR:-$ROOT/build/sanitize}"
    cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DSHOTDYN_SANITIZE=ON \
          -DSHOTDYN_WARNINGS_AS_ERRORS=ON -DSHOTDYN_BUILD_BENCHMARKS=OFF -DSHOTDYN_BUILD_VALIDATION=OFF >&2
    cmake --build "$BUILD" -j "$JOBS" >&2
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --test-dir "$BUILD" --output-on-failure -j "$JOBS" "$@"
    ;;
  validate)
    install_missing
    configure_and_build
    exec "$ROOT/validation/run_all.sh" "$BUILD" "${1:-$ROOT/out/validation}"
    ;;
  *)
    sed -n '2,9p' "${BASH_SOURCE[0]}" >&2
    exit 2
    ;;
esac
