#!/usr/bin/env bash
# The GL-lock load test (#24): the wgpu test binary with 2 test threads while CPU-heavy
# processes keep every core busy, RUNS times in a row (default 5); prints each run's result
# and time, and exits non-zero if any run failed. A slow machine may make the GPU tests slower,
# never make them fail (wgpu's GL backend panics when its context lock waits over 6 s).
# Usage: tests/gpu_under_load.sh [RUNS]   (from the repository root)
set -euo pipefail
runs=${1:-5}
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
binary=$(cargo test -q -p candela-tests --test gpu --no-run --message-format=json 2>/dev/null |
    sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -1)
burners=()
for _ in $(seq "$(nproc)"); do
    (while :; do :; done) &
    burners+=($!)
done
trap 'kill "${burners[@]}" 2>/dev/null' EXIT
failed=0
for run in $(seq "$runs"); do
    start=$(date +%s)
    if "$binary" --test-threads 2 >"/tmp/gpu_under_load.$run.log" 2>&1; then result=ok; else result=FAILED; failed=1; fi
    echo "run $run: $result in $(($(date +%s) - start)) s ($(grep -c '\.\.\. ok' "/tmp/gpu_under_load.$run.log") tests ok; log /tmp/gpu_under_load.$run.log)"
done
exit $failed
