#!/usr/bin/env bash
# Renders every shipped scene with two `candela` binaries and compares the frames byte for byte:
# the check that a refactor changed no pixel. Raster frames (MSAA as the scene says, plus FXAA
# and TAA over four frames) and traced frames (path and direct integrators, fixed seed) as EXR,
# whose bytes are the film's f32 values.
#
#   docs/structure/frames_identical.sh OLD_CANDELA NEW_CANDELA [OUT_DIR]
#
# Prints one line per image (`same` or `DIFFERS`) and exits non-zero if any differs.
set -euo pipefail
old=$1 new=$2 out=${3:-$(mktemp -d)}
cd "$(dirname "$0")/../.."
runs=(
    "both --spp 4 --seed 7"
    "both --spp 2 --seed 3 --integrator direct"
    "raster --aa fxaa"
    "raster --aa taa --frames 4"
)
status=0
for scene in scenes/*.ron; do
    name=$(basename "$scene" .ron)
    for i in "${!runs[@]}"; do
        read -r mode rest <<<"${runs[$i]}"
        for side in old new; do
            bin=${!side}
            dir="$out/$side/$name.$i"
            mkdir -p "$dir"
            pattern="$dir/frame.exr"
            [[ $rest == *--frames* ]] && pattern="$dir/frame_{}.exr"
            # shellcheck disable=SC2086 # the run's options are words
            "$bin" render "$scene" --mode "$mode" $rest --width 96 --height 64 --out "$pattern" >/dev/null
        done
        for f in "$out/old/$name.$i"/*.exr; do
            g="$out/new/$name.$i/$(basename "$f")"
            if cmp -s "$f" "$g"; then
                echo "same     $name [${runs[$i]}] $(basename "$f")"
            else
                echo "DIFFERS  $name [${runs[$i]}] $(basename "$f")"
                status=1
            fi
        done
    done
done
exit $status
