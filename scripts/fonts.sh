#!/usr/bin/env bash
# Regenerate the subset fonts in assets/fonts/ (committed; the build only reads them).
#
# Noto Sans, Noto Sans Mono, Noto Sans Math and Noto Sans Symbols 2 (SIL OFL 1.1, no reserved font
# names) from Debian's fonts-noto-core / fonts-noto-mono, cut down to the characters tirelab
# shows: Latin, Greek, punctuation, sub/superscripts, combining dots and bars, arrows, mathematical
# operators and a few symbols. Needs fontTools (pip) — run by hand, not by the build.
set -euo pipefail
source "$(dirname "$0")/lib.sh"
apt_install fonts-noto-core fonts-noto-mono
command -v pyftsubset >/dev/null || die "pyftsubset not found: pip install fonttools"
src=/usr/share/fonts/truetype/noto
out="$ROOT/assets/fonts"
mkdir -p "$out"
text="U+0020-007E,U+00A0-017F,U+0300-036F,U+0370-03FF,U+2000-206F,U+2070-209F,U+2100-214F,U+2190-21FF,U+2200-22FF"
opts=(--layout-features='kern,liga,mark,mkmk,ccmp' --no-hinting --desubroutinize --drop-tables+=FFTM,DSIG)
pyftsubset "$src/NotoSans-Regular.ttf" --unicodes="$text" "${opts[@]}" --output-file="$out/NotoSans-Subset.ttf"
pyftsubset "$src/NotoSansMono-Regular.ttf" --unicodes="$text,U+2500-25FF" "${opts[@]}" --output-file="$out/NotoSansMono-Subset.ttf"
pyftsubset "$src/NotoSansMath-Regular.ttf" --unicodes="U+2190-21FF,U+2200-22FF,U+27F0-27FF,U+2A00-2AFF" "${opts[@]}" --output-file="$out/NotoSansMath-Subset.ttf"
pyftsubset "$src/NotoSansSymbols2-Regular.ttf" --unicodes="U+2300-23FF,U+25A0-25FF,U+2600-26FF,U+2700-27BF" "${opts[@]}" --output-file="$out/NotoSansSymbols2-Subset.ttf"
ls -la "$out"
