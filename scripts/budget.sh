#!/usr/bin/env bash
# The web build's size budget: the wasm after wasm-bindgen and wasm-opt must stay within
# 4 MiB raw and 1.5 MiB gzipped.
set -euo pipefail
source "$(dirname "$0")/lib.sh"
wasm="$ROOT/dist/tirelab_bg.wasm"
[ -f "$wasm" ] || die "no $wasm: run scripts/web.sh build first"
raw=$(stat -c %s "$wasm")
gz=$(gzip -9 -c "$wasm" | wc -c)
js=$(stat -c %s "$ROOT/dist/tirelab.js")
raw_max=$((4 * 1024 * 1024))
gz_max=$((3 * 512 * 1024))
awk -v r="$raw" -v g="$gz" -v j="$js" 'BEGIN { printf "wasm %d bytes (%.2f MiB, budget 4 MiB), gzip %d bytes (%.2f MiB, budget 1.5 MiB); js %d bytes\n", r, r / 1048576, g, g / 1048576, j }'
[ "$raw" -le "$raw_max" ] || die "the wasm is over its 4 MiB budget"
[ "$gz" -le "$gz_max" ] || die "the gzipped wasm is over its 1.5 MiB budget"
