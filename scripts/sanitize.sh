#!/usr/bin/env bash
# The sanitizer stage of the test command (scripts/test.sh): one clang build in ./build-asan
# (-O1, AddressSanitizer + UndefinedBehaviorSanitizer with -fno-sanitize-recover=all, so every
# finding fails; the libFuzzer harnesses on, benchmarks off). It runs the whole CTest suite except
# `slow` under the sanitizers (this includes every harness replaying its seed and regression
# inputs), then fuzzes every harness for a short fixed time.
#
# The fuzzing runs use a fixed seed (RIDGELINE_FUZZ_SEED, default 1), so that the gate gives the
# same answer for the same commit and a failure can be replayed; exploring further is a longer
# run with other seeds: `RIDGELINE_FUZZ_SEED=0 scripts/sanitize.sh 600` (0: libFuzzer picks one).
# A finding fails the script; its input is printed in base64 in the log (CI keeps no files) and
# written under build-asan/fuzz-findings/.
# Usage: scripts/sanitize.sh [SECONDS_PER_HARNESS]   (default 20; 0 skips the fuzzing runs)
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds="${1:-20}"
fuzz_seed="${RIDGELINE_FUZZ_SEED:-1}"
jobs="$(nproc)"
start=$(date +%s)

CC=clang CXX=clang++ cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DRIDGELINE_BUILD_FUZZERS=ON -DRIDGELINE_SANITIZE=address,undefined \
  -DRIDGELINE_BUILD_BENCHMARKS=OFF
cmake --build build-asan -j"${jobs}"

# LeakSanitizer stays on: only the third-party leaks listed (with reasons) in lsan.supp are ignored.
# alloc_dealloc_mismatch is off (ASan has no suppressions for it): PCL 1.13 allocates its point
# clouds with Eigen's aligned malloc inside the uninstrumented libpcl_* and frees them through an
# operator delete instantiated in our instrumented code (pcl::ProgressiveMorphologicalFilter).
# max_allocation_size_mb: no test allocates 4 GiB at once, and a parser that tries to (assimp, in
# its child process) is stopped there instead of filling the machine.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:alloc_dealloc_mismatch=0:check_initialization_order=1:max_allocation_size_mb=4096"
export LSAN_OPTIONS="suppressions=${PWD}/scripts/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=${PWD}/scripts/ubsan.supp"
# Left out: install_and_consume (installs and builds a separate project: packaging, not memory).
ctest --test-dir build-asan --output-on-failure -j"${jobs}" --label-exclude slow -E '^install_and_consume$'

if [[ "${fuzz_seconds}" -gt 0 ]]; then
  work="$(mktemp -d)"
  trap 'rm -rf "${work}"' EXIT
  rm -rf build-asan/fuzz-findings
  for harness in build-asan/tests/fuzz/fuzz_*; do
    name="$(basename "${harness}")"
    mkdir -p "${work}/${name}"
    inputs=(tests/fuzz/corpus/"${name}")
    [[ -d tests/fuzz/regressions/${name} ]] && inputs+=(tests/fuzz/regressions/"${name}")
    echo "== ${name}: ${fuzz_seconds} s, seed ${fuzz_seed}"
    # New inputs go to the scratch directory; a finding is written under build-asan/fuzz-findings/.
    mkdir -p build-asan/fuzz-findings
    rc=0
    "${harness}" "${work}/${name}" "${inputs[@]}" -max_total_time="${fuzz_seconds}" -timeout=10 \
      -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 -seed="${fuzz_seed}" \
      -artifact_prefix="build-asan/fuzz-findings/${name}-" > "${work}/${name}.log" 2>&1 || rc=$?
    grep -E '^stat::number_of_executed_units' "${work}/${name}.log" || true
    if [[ "${rc}" -ne 0 ]]; then
      tail -n 60 "${work}/${name}.log" >&2
      for finding in build-asan/fuzz-findings/"${name}"-*; do
        [[ -f "${finding}" ]] || continue
        echo "sanitize.sh: ${finding} in base64 (replay: base64 -d > in; build-asan/tests/fuzz/${name} in):" >&2
        base64 -w 0 "${finding}" >&2
        echo >&2
      done
      echo "sanitize.sh: ${name} found a crash, leak or hang; the input is in build-asan/fuzz-findings/" >&2
      exit 1
    fi
  done
fi
echo "sanitize.sh: clean in $(( $(date +%s) - start )) s"
