#!/usr/bin/env bash
# Runs one fuzz target under AFL++ for a number of executions (default 1,000,000), then lists
# what it found. Usage: tests/fuzz/run.sh scene|ply|obj|gltf [EXECUTIONS]
# Needs cargo-afl once: `cargo install cargo-afl` (it builds AFL++ for the installed rustc).
# Findings land in tests/fuzz/out/<target>/default/{crashes,hangs}; each one found becomes a
# file in tests/fuzz/regressions/<target>/, which `tests/tests/fuzz_regressions.rs` replays
# in CI.
set -euo pipefail
target=${1:?usage: run.sh scene|ply|obj|gltf [executions]}
executions=${2:-1000000}
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
cd "$here"
cargo afl build --release --bin "$target"

corpus="$here/out/$target.seeds"
rm -rf "$corpus" && mkdir -p "$corpus"
case "$target" in
  scene) cp "$repo"/scenes/*.ron "$repo"/scenes/hard/*.ron "$corpus"/ ;;
  ply | obj | gltf) cp "$here/seeds/$target"/* "$corpus"/ ;;
  *) echo "unknown target $target" >&2; exit 2 ;;
esac
if [ -d "$here/regressions/$target" ]; then cp "$here/regressions/$target"/* "$corpus"/ 2>/dev/null || true; fi

# No UI (a log instead), no CPU-governor or core-pattern checks (containers), a 1 s hang
# limit, and 2 GiB of address space: an allocation sized by a header field aborts, a crash.
export AFL_NO_UI=1 AFL_SKIP_CPUFREQ=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1 AFL_AUTORESUME=1
rm -rf "out/$target"
cargo afl fuzz -i "$corpus" -o "out/$target" -t 1000 -m 2048 -E "$executions" "target/release/$target" \
  > "out/$target.log" 2>&1 || { tail -20 "out/$target.log"; exit 1; }
stats="out/$target/default/fuzzer_stats"
grep -E '^(execs_done|execs_per_sec|corpus_count|saved_crashes|saved_hangs|run_time)' "$stats"
ls "out/$target/default/crashes" "out/$target/default/hangs" 2>/dev/null | grep -v README || true
