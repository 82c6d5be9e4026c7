#!/usr/bin/env bash
# Fuzzes the readers (URDF, project, stack, ik line) for as long as asked.
# usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]     (default 600 s, every target)
# With clang installed it builds libFuzzer binaries (ASan + UBSan) in build-fuzz/ and runs them;
# without it, or with FUZZ_ENGINE=runner, it runs the deterministic runner (marionette-fuzz) of
# build/. Findings are written to tests/data/fuzz/TARGET/, where ctest replays them ever after:
# fix the reader, keep the file. Run it with nice: it uses one core per target at a time.
set -euo pipefail
source_dir=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(urdf project stack ik_line)
engine=${FUZZ_ENGINE:-auto}
if [ "$engine" = auto ]; then
  if command -v clang++ >/dev/null 2>&1; then engine=libfuzzer; else engine=runner; fi
fi

seed_dirs() {
  case "$1" in
    urdf) echo robots tests/data/urdf tests/data/meshes ;;
    project) echo resources/projects tests/data/projects ;;
    stack) echo tests/data/stacks ;;
    ik_line) echo ;;
  esac
}

status=0
if [ "$engine" = libfuzzer ]; then
  build="$source_dir/build-fuzz"
  cmake -S "$source_dir" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
        -DMARIONETTE_LIBFUZZER=ON -DMARIONETTE_BUILD_UI=OFF -DMARIONETTE_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$build" --parallel 2 --target $(printf 'libfuzzer_%s ' "${targets[@]}")
  for target in "${targets[@]}"; do
    findings="$source_dir/tests/data/fuzz/$target"
    corpus="$build/corpus/$target"
    mkdir -p "$findings" "$corpus"
    seeds=()
    for dir in $(seed_dirs "$target"); do seeds+=("$source_dir/$dir"); done
    echo "fuzz.sh: libFuzzer on $target for $seconds s" >&2
    "$build/tests/fuzz/libfuzzer_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -max_len=1048576 \
      -artifact_prefix="$findings/" "$corpus" "$findings" "${seeds[@]}" 2>"$build/libfuzzer_$target.log" || status=1
    grep -E '^(#[0-9]+ +DONE|Done [0-9]+ runs)' "$build/libfuzzer_$target.log" | tail -1 || true
  done
else
  runner="$source_dir/build/tests/fuzz/marionette-fuzz"
  [ -x "$runner" ] || cmake --build "$source_dir/build" --parallel 2 --target marionette-fuzz
  for target in "${targets[@]}"; do
    findings="$source_dir/tests/data/fuzz/$target"
    mkdir -p "$findings"
    echo "fuzz.sh: marionette-fuzz on $target for $seconds s" >&2
    "$runner" "$target" --seconds "$seconds" --seed "${FUZZ_SEED:-$RANDOM}" --crashes "$findings" || status=1
  done
fi
[ "$status" -eq 0 ] || echo "fuzz.sh: findings were written to tests/data/fuzz/: fix the readers and keep the inputs as regressions" >&2
exit "$status"
