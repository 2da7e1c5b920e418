#!/usr/bin/env bash
# Fuzzes a loader with clang, libFuzzer, AddressSanitizer and UndefinedBehaviorSanitizer (built in
# ./build-fuzz). Targets:
#   scene_loader     fuzz/scene_loader_fuzzer.cpp: scene files. Seeds in test/fuzz/scene_loader
#                    (the shipped scenes and a few broken ones), corpus in
#                    test/fuzz/scene_loader_corpus (506 inputs, merged with -merge=1 from a
#                    15-minute run), dictionary test/fuzz/scene.dict.
#   geometry_loader  fuzz/geometry_loader_fuzzer.cpp: NIfTI volumes and STL/OBJ/PLY meshes (the
#                    first byte picks the format: 0 NIfTI, 1 STL, 2 OBJ, 3 PLY). Seeds in
#                    test/fuzz/geometry_loader (that byte and a small valid file: an 8^3 ball
#                    volume, a unit cube as ascii and binary STL, OBJ and PLY), corpus in
#                    test/fuzz/geometry_loader_corpus.
# To refresh a corpus after a long run:
#   build-fuzz/devel/lib/mps_sim/TARGET_fuzzer -merge=1 NEW_DIR test/fuzz/TARGET \
#     test/fuzz/TARGET_corpus out/fuzz/TARGET/corpus   (then replace TARGET_corpus by NEW_DIR)
# Usage: scripts/fuzz.sh [SECONDS] [TARGET]   (defaults 600, scene_loader)
# Leaves out/fuzz/TARGET/: log.txt (libFuzzer's statistics), corpus/ (the inputs it found that
# reach new code) and crash-*/timeout-*/oom-* files for any failure, each an input that
# reproduces it:   build-fuzz/devel/lib/mps_sim/TARGET_fuzzer out/fuzz/TARGET/crash-...
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
target="${2:-scene_loader}"
case "$target" in
  scene_loader) extra=(-dict=test/fuzz/scene.dict -max_len=8192) ;;
  # assimp sizes its arrays by the counts a file claims, so a bogus count in a PLY body is a huge
  # allocation: a std::bad_alloc that the scene loader turns into a scene error, but one that
  # ASan reports as out-of-memory whatever it is told. Fork mode logs those (oom-* files) and
  # goes on; crashes, leaks and hangs still stop it.
  geometry_loader) extra=(-max_len=65536 -fork=1 -ignore_ooms=1 -ignore_timeouts=0 -ignore_crashes=0) ;;
  *) echo "fuzz.sh: unknown target '$target' (scene_loader or geometry_loader)" >&2; exit 2 ;;
esac
bash scripts/setup.sh --fuzz
export PATH="/usr/bin:$PATH"
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
# oneTBB's headers (inside OpenVDB) are left uninstrumented: see the list.
flags="$flags -fsanitize-ignorelist=$PWD/test/fuzz/sanitizer_ignorelist.txt"
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS="$flags" -DMPS_BUILD_FUZZERS=ON \
  -DCATKIN_ENABLE_TESTING=OFF -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DPython3_EXECUTABLE=/usr/bin/python3 > build-fuzz.log 2>&1 || { cat build-fuzz.log; exit 1; }
make -C build-fuzz -j"$(nproc)" "${target}_fuzzer" >> build-fuzz.log 2>&1 \
  || { tail -40 build-fuzz.log; exit 1; }
out="out/fuzz/$target"
mkdir -p "$out/corpus" "test/fuzz/${target}_corpus"
# One process: the machine has two cores and the build tree stays usable alongside.
ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS="suppressions=$PWD/test/fuzz/lsan_suppressions.txt" "build-fuzz/devel/lib/mps_sim/${target}_fuzzer" \
  "$out/corpus" "test/fuzz/$target" "test/fuzz/${target}_corpus" "${extra[@]}" \
  -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$out/" 2>&1 | tee "$out/log.txt" | grep -E \
  "^#[0-9]+ +(pulse|DONE)|ERROR|SUMMARY|stat::" || true
status="${PIPESTATUS[0]}"
# Any failure file fails the run (out-of-memory ones only for the scene loader: see above).
failures=("$out"/crash-* "$out"/timeout-* "$out"/leak-*)
[ "$target" = scene_loader ] && failures+=("$out"/oom-*)
for f in "${failures[@]}"; do
  if [ -e "$f" ]; then echo "$f"; status=1; fi
done
exit "$status"
