#!/usr/bin/env bash
# binpick driver: installs missing Debian packages, configures, builds, and runs.
#
#   ./x demo [--sanitize|--tsan]   build, then run the main job
#   ./x test [--sanitize|--tsan]   build, then run the whole test suite with ctest
#   ./x build [--sanitize|--tsan]  build only
#   ./x bench [FILTER]             build, then run the Google Benchmark programs
#   ./x fuzz [TARGET] [--seconds S]
#                                  libFuzzer (clang-14) over every parser, S s each (60)
#   ./x deps                       install missing packages only
#
# Release builds go to build/, ASan+UBSan builds (--sanitize) to build-asan/,
# ThreadSanitizer builds (--tsan) to build-tsan/, the fuzz program to build-fuzz/.
set -euo pipefail
cd "$(dirname "$0")"

# The one install list. OMPL's CMake config names Boost serialization/filesystem/system
# and ODE without libompl-dev depending on them, hence the four explicit entries.
PACKAGES=(
  build-essential cmake ccache pkg-config git
  libeigen3-dev liburdfdom-dev libtinyxml-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libode-dev
  libfcl-dev liboctomap-dev libceres-dev libsqlite3-dev libopen3d-dev libassimp-dev libbullet-dev libpng-dev
  libpq-dev          # the fleet's experience store on a PostgreSQL server (libpq)
  postgresql-15      # the tests start a throwaway server of their own (initdb, pg_ctl)
  chromium python3   # the experiment report is rendered in a real headless browser and checked
)

# Only ./x fuzz needs them: clang with libFuzzer's runtime.
FUZZ_PACKAGES=(clang-14 libclang-rt-14-dev)

install_deps() {
  local missing=()
  local status
  local wanted=("${PACKAGES[@]}" "$@")
  for p in "${wanted[@]}"; do
    status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
    [[ "$status" == "install ok installed" ]] || missing+=("$p")
  done
  [[ ${#missing[@]} -eq 0 ]] && return 0
  echo "x: installing missing packages: ${missing[*]}"
  if [[ $(id -u) -ne 0 ]]; then
    echo "x: error: packages are missing and this is not root; run: sudo apt-get install ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

SANITIZE=0 TSAN=0
build() {
  local dir=build type=Release extra=()
  if [[ $SANITIZE -eq 1 ]]; then
    dir=build-asan type=RelWithDebInfo extra=(-DBINPICK_SANITIZE=ON)
  elif [[ $TSAN -eq 1 ]]; then
    dir=build-tsan type=RelWithDebInfo extra=(-DBINPICK_TSAN=ON -DBINPICK_BUILD_BENCHMARKS=OFF)
  fi
  if command -v ccache >/dev/null 2>&1; then
    extra+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  fi
  if [[ ! -f "$dir/CMakeCache.txt" ]]; then
    cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE="$type" "${extra[@]}" >/dev/null
  fi
  cmake --build "$dir" -j"$(nproc)"
  BUILD_DIR=$dir
}

cmd=${1:-help}
shift || true
args=()
for a in "$@"; do
  case "$a" in
    --sanitize) SANITIZE=1 ;;
    --tsan) TSAN=1 ;;
    *) args+=("$a") ;;
  esac
done
if [[ $SANITIZE -eq 1 && $TSAN -eq 1 ]]; then
  echo "x: --sanitize and --tsan exclude each other (one sanitizer per build folder)" >&2
  exit 2
fi
if [[ $SANITIZE -eq 1 ]]; then
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
fi
if [[ $TSAN -eq 1 ]]; then
  # The first report fails the test that made it; no suppressions.
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
fi

case "$cmd" in
  deps) install_deps ;;
  build) install_deps; build ;;
  test)
    install_deps; build
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)" ${args[@]+"${args[@]}"}
    ;;
  demo)
    install_deps; build
    "$BUILD_DIR/binpick" demo --out "$BUILD_DIR/demo" ${args[@]+"${args[@]}"}
    ;;
  bench)
    install_deps; build
    for b in "$BUILD_DIR"/benchmarks/bench_*; do
      [[ -x "$b" ]] || continue
      if [[ ${#args[@]} -gt 0 ]]; then "$b" --benchmark_filter="${args[0]}"; else "$b"; fi
    done
    ;;
  fuzz)
    install_deps "${FUZZ_PACKAGES[@]}"
    seconds=60 target=""
    set -- ${args[@]+"${args[@]}"}
    while [[ $# -gt 0 ]]; do
      case "$1" in
        --seconds) seconds=${2:?--seconds needs a number}; shift 2 ;;
        *) target=$1; shift ;;
      esac
    done
    if [[ ! -f build-fuzz/CMakeCache.txt ]]; then
      launcher=()
      command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
      CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBINPICK_FUZZ=ON \
        -DBINPICK_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
    fi
    cmake --build build-fuzz -j"$(nproc)" --target binpick_fuzz
    export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}
    export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
    targets=()
    for d in tests/fuzz/corpus/*/; do targets+=("$(basename "$d")"); done
    if [[ -n "$target" ]]; then
      [[ -d "tests/fuzz/corpus/$target" ]] || { echo "x: no fuzz target '$target' (targets: ${targets[*]})" >&2; exit 2; }
      targets=("$target")
    fi
    found=0
    printf '%-18s %12s %8s %8s  %s\n' target executions cov ft findings
    for t in "${targets[@]}"; do
      work=build-fuzz/corpus/$t findings=build-fuzz/findings/$t
      mkdir -p "$work" "$findings"
      stamp=$(mktemp)
      # Mutated inputs grow in build-fuzz/corpus; the committed seeds are read, never written.
      (BINPICK_FUZZ_TARGET=$t build-fuzz/tests/fuzz/binpick_fuzz -max_total_time="$seconds" -timeout=10 \
        -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 -artifact_prefix="$findings/" \
        "$work" "tests/fuzz/corpus/$t") >"build-fuzz/$t.log" 2>&1 || true
      execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "build-fuzz/$t.log" | awk '{print $2}' | tail -1)
      cov=$(grep -o 'cov: [0-9]*' "build-fuzz/$t.log" | awk '{print $2}' | tail -1)
      ft=$(grep -o 'ft: [0-9]*' "build-fuzz/$t.log" | awk '{print $2}' | tail -1)
      n=$(find "$findings" -type f -newer "$stamp" | wc -l)  # this run's findings only
      rm -f "$stamp"
      found=$((found + n))
      printf '%-18s %12s %8s %8s  %s\n' "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" \
        "$([[ $n -gt 0 ]] && echo "$n in $findings (log build-fuzz/$t.log)" || echo none)"
    done
    if [[ $found -gt 0 ]]; then
      echo "x: findings: fix each, then keep it in tests/fuzz/regressions/<target>/ so ./x test replays it" >&2
      exit 1
    fi
    ;;
  *)
    sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
    [[ "$cmd" == help || "$cmd" == -h || "$cmd" == --help ]] || exit 2
    ;;
esac
