#!/usr/bin/env bash
# shotdyn developer entry point; the README's quick start.
#
#   tools/dev.sh run [ARGS...]   install missing packages, build, run `shotdyn run ARGS` (default case)
#   tools/dev.sh test            install missing packages, build (the same build as run), run ctest
#   tools/dev.sh sanitize        Debug build with ASan + UBSan, unit tests (not the validation runs)
#   tools/dev.sh validate        full-size validation checks and their plots (minutes)
#   tools/dev.sh fuzz [SECONDS]  clang + libFuzzer build; each fuzz target for SECONDS (default 60)
#
# Packages come from Debian 12 only (apt-get); nothing is downloaded at build time.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${SHOTDYN_BUILD_DIR:-$ROOT/build/release}"
JOBS="${SHOTDYN_JOBS:-$(nproc)}"

PACKAGES=(cmake ninja-build g++ pkg-config ccache
          libsundials-dev libsuitesparse-dev libeigen3-dev libtomlplusplus-dev libcli11-dev
          nlohmann-json3-dev libgtest-dev libbenchmark-dev python3 python3-matplotlib python3-vtk9
          libopenmpi-dev openmpi-bin
          pybind11-dev python3-dev python3-numpy python3-scipy python3-pandas)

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

# Compiler cache: a rebuild from a fresh clone (CI clones main into a new folder every
# time) reuses the objects of earlier builds. BASEDIR and NOHASHDIR make hits independent
# of the clone's path (debug info then names paths relative to it). Set either variable
# yourself to change this; SHOTDYN_NO_CCACHE=1 turns it off.
use_ccache() {
  [ -z "${SHOTDYN_NO_CCACHE:-}" ] && command -v ccache >/dev/null || return 0
  export CMAKE_C_COMPILER_LAUNCHER="${CMAKE_C_COMPILER_LAUNCHER:-ccache}"
  export CMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}"
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$ROOT}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
}

# run, test and validate share one build: the same flags (warnings as errors, as the release
# preset and CI build), so `tools/dev.sh test` after `tools/dev.sh run` rebuilds nothing.
configure_and_build() {
  use_ccache
  cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSHOTDYN_WARNINGS_AS_ERRORS=ON "$@" >&2
  cmake --build "$BUILD" -j "$JOBS" >&2
}

cmd="${1:-}"
[ $# -gt 0 ] && shift
configure_sanitizer_build() {
  use_ccache
  cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" \
        -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DSHOTDYN_FUZZ=ON \
        -DSHOTDYN_BUILD_BENCHMARKS=OFF -DSHOTDYN_BUILD_VALIDATION=OFF -DSHOTDYN_MPI=OFF -DSHOTDYN_PYTHON=OFF >&2
  # (MPI sweeps and the Python package are tested in the release build: OpenMPI's own
  # allocations would trip LeakSanitizer, and an instrumented module needs ASan preloaded
  # into the uninstrumented interpreter.)
}

case "$cmd" in
  run)
    install_missing
    configure_and_build
    exec "$BUILD/apps/shotdyn" run "$@"
    ;;
  test)
    install_missing
    configure_and_build
    ctest --test-dir "$BUILD" --output-on-failure -j "$JOBS" "$@"
    ;;
  sanitize)
    # One clang build serves both the sanitizer run of the test suite and the fuzz step
    # (tools/dev.sh fuzz reuses it): ASan + UBSan everywhere, libFuzzer coverage hooks, Debug
    # (assertions kept) at -O1, not -O0, which keeps Eigen's expression templates and the AD
    # kernels ~30x faster, so the program-level tests (a full firing) finish in seconds.
    PACKAGES+=(clang-14 libclang-rt-14-dev)
    install_missing
    BUILD="${SHOTDYN_BUILD_DIR:-$ROOT/build/sanitize}"
    configure_sanitizer_build
    cmake --build "$BUILD" -j "$JOBS" >&2
    # Skipped here only (the release step runs them):
    # - the firing of the built-in default at its shipped converged mesh (320 + 96 elements,
    #   rtol 1e-7; about 5 min under the sanitizers); the same code paths (bands, interface,
    #   pressure, recorder, outputs) run here on the coarse meshes of the other program tests;
    # - the finite-difference check of launch sensitivities (three rifled-round runs, one with
    #   IDAS sensitivities at ~160x a plain run's cost: ~50 s in release); the sensitivity code
    #   runs here in the whirl and command tests;
    # - the projectile's ν state sensitivity against two runs (6 s in release, 345 s here); the
    #   same test runs here for the band tilt and clearance, and the ν tangent model in the
    #   residual-derivative tests;
    # - the same for the driving band's offsets (7 s each in release: with the exact Jacobian
    #   product, one Jacobian a step); their ∂F/∂p, s(0) and s'(0) tests run here.
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --test-dir "$BUILD" --output-on-failure -j "$JOBS" \
        -E '^(ShotdynProgram\.DefaultRunFiresTheRoundAndPrintsLaunchParameters|LaunchSensitivity\.RifledRoundMatchesCentralDifferencesOfTwoRuns|NuTiltClearance/TangentStateSensitivity\.MatchesCentralDifferencesOfTwoRunsBeforeContact/(part_projectile_material_nu|band_driving_offset_[01]_)( .*)?)$' "$@"
    ;;
  fuzz)
    # The sanitizer step's clang build (coverage hooks + ASan + UBSan); builds the fuzz targets.
    PACKAGES+=(clang-14 libclang-rt-14-dev)
    install_missing
    SECONDS_PER_TARGET="${1:-60}"
    BUILD="${SHOTDYN_BUILD_DIR:-$ROOT/build/sanitize}"   # the sanitizer step's build, reused
    configure_sanitizer_build
    cmake --build "$BUILD" -j "$JOBS" --target fuzz_case_reader fuzz_csv_table >&2
    FUZZ="$ROOT/tests/fuzz"
    for target in case_reader csv_table; do
      # The working corpus grows in the build folder, seeded from the repository; a crash,
      # leak or hang writes its input to artifacts/ and fails this step. To keep a finding,
      # copy it to tests/fuzz/regression/<target>/ (replayed by ctest in every build).
      corpus="$BUILD/corpus/$target"
      artifacts="$BUILD/artifacts/$target/"
      mkdir -p "$corpus" "$artifacts"
      case "$target" in
        case_reader) seeds=("$ROOT/tests/data/cases/good" "$ROOT/tests/data/cases/bad" "$ROOT/cases") ;;
        csv_table) seeds=("$FUZZ/seeds/csv_table") ;;
      esac
      echo "dev.sh: fuzzing $target for ${SECONDS_PER_TARGET} s" >&2
      log="$BUILD/fuzz-$target.log"
      rc=0
      ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
        "$BUILD/tests/fuzz/fuzz_$target" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 -max_len=16384 \
          -dict="$FUZZ/$target.dict" -artifact_prefix="$artifacts" -print_final_stats=1 \
          "$corpus" "${seeds[@]}" "$FUZZ/regression/$target" >"$log" 2>&1 || rc=$?
      grep -E "^(#[0-9]+[[:space:]]+(INITED|DONE)|Done|stat::number_of_executed_units|stat::peak_rss_mb|SUMMARY)" "$log" >&2 || true
      echo "dev.sh: fuzz_$target corpus: $(ls "$corpus" | wc -l) inputs; log: $log" >&2
      if [ "$rc" -ne 0 ] || [ -n "$(ls -A "$artifacts")" ]; then
        tail -n 60 "$log" >&2
        echo "dev.sh: fuzz_$target failed (exit $rc); failing inputs in $artifacts" >&2
        exit 1
      fi
    done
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
