#!/usr/bin/env bash
# Fuzzes the scene loader: builds fuzz/scene_loader_fuzzer.cpp with clang, libFuzzer,
# AddressSanitizer and UndefinedBehaviorSanitizer in ./build-fuzz and runs it from the seeds in
# test/fuzz/scene_loader (the shipped scenes and a few broken ones) and the corpus in
# test/fuzz/scene_loader_corpus (506 inputs, merged with -merge=1 from a 15-minute run), with
# the scene-key dictionary test/fuzz/scene.dict. To refresh the corpus after a long run:
#   build-fuzz/devel/lib/mps_sim/scene_loader_fuzzer -merge=1 NEW_DIR test/fuzz/scene_loader \
#     test/fuzz/scene_loader_corpus out/fuzz/corpus   (then replace scene_loader_corpus by NEW_DIR)
# Usage: scripts/fuzz.sh [SECONDS]   (default 600)
# Leaves out/fuzz/: log.txt (libFuzzer's statistics), corpus/ (the inputs it found that reach new
# code) and crash-*/timeout-*/oom-* files for any failure, each a scene text that reproduces it:
#   build-fuzz/devel/lib/mps_sim/scene_loader_fuzzer out/fuzz/crash-...
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
bash scripts/setup.sh --fuzz
export PATH="/usr/bin:$PATH"
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS="$flags" -DMPS_BUILD_FUZZERS=ON \
  -DCATKIN_ENABLE_TESTING=OFF -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DPython3_EXECUTABLE=/usr/bin/python3 > build-fuzz.log 2>&1 || { cat build-fuzz.log; exit 1; }
make -C build-fuzz -j"$(nproc)" scene_loader_fuzzer >> build-fuzz.log 2>&1 \
  || { tail -40 build-fuzz.log; exit 1; }
mkdir -p out/fuzz/corpus
# One process: the machine has two cores and the build tree stays usable alongside.
ASAN_OPTIONS=detect_leaks=1 build-fuzz/devel/lib/mps_sim/scene_loader_fuzzer \
  out/fuzz/corpus test/fuzz/scene_loader test/fuzz/scene_loader_corpus -dict=test/fuzz/scene.dict \
  -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
  -print_final_stats=1 -artifact_prefix=out/fuzz/ 2>&1 | tee out/fuzz/log.txt | grep -E \
  "^#[0-9]+ +(pulse|DONE)|ERROR|SUMMARY|stat::" || true
status="${PIPESTATUS[0]}"
ls out/fuzz/crash-* out/fuzz/timeout-* out/fuzz/oom-* 2>/dev/null && status=1
exit "$status"
