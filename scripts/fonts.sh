#!/usr/bin/env bash
# Regenerate the subset fonts in assets/fonts/ (committed; the build only reads them).
#
# Noto Sans, Noto Sans Math and Noto Sans Symbols 2 (SIL OFL 1.1, no reserved font names) from
# Debian's fonts-noto-core, cut down for the size of the web build: Noto Sans keeps Latin,
# Greek, punctuation, sub/superscripts and combining marks; the other two keep exactly the
# characters tirelab's sources use that Noto Sans lacks. Run it after adding a new symbol to the
# UI (the UI tests fail on a missing glyph). Needs fontTools (pip) — run by hand, not by the build.
set -euo pipefail
source "$(dirname "$0")/lib.sh"
apt_install fonts-noto-core
command -v pyftsubset >/dev/null || die "pyftsubset not found: pip install fonttools"
out="$ROOT/assets/fonts"
mkdir -p "$out"
rm -f "$out"/*.ttf
python3 - "$ROOT" "$out" <<'PY'
import pathlib, subprocess, sys
from fontTools.ttLib import TTFont
root, out = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
src = pathlib.Path('/usr/share/fonts/truetype/noto')
used = set()
for f in (root / 'src').rglob('*.rs'):
    used |= {c for c in f.read_text(encoding='utf-8') if ord(c) > 0x7e}
ranges = [(0x20, 0x7e), (0xa0, 0xff), (0x391, 0x3c9), (0x2010, 0x2027), (0x2030, 0x203a), (0x2070, 0x208e)]
base = {cp for a, b in ranges for cp in range(a, b + 1)}
fonts = [('NotoSans-Regular', 'NotoSans-Subset'), ('NotoSansMath-Regular', 'NotoSansMath-Subset'),
         ('NotoSansSymbols2-Regular', 'NotoSansSymbols2-Subset')]
missing = {ord(c) for c in used}
for i, (name, subset) in enumerate(fonts):
    cmap = TTFont(src / f'{name}.ttf').getBestCmap()
    want = ({cp for cp in base if cp in cmap} if i == 0 else set()) | {cp for cp in missing if cp in cmap}
    missing -= want
    codes = ','.join(f'U+{cp:04X}' for cp in sorted(want))
    subprocess.run(['pyftsubset', str(src / f'{name}.ttf'), f'--unicodes={codes}',
                    '--layout-features=kern,liga,mark,mkmk,ccmp', '--no-hinting', '--desubroutinize',
                    '--drop-tables+=FFTM,DSIG', f'--output-file={out / (subset + ".ttf")}'], check=True)
    print(f'{subset}: {len(want)} characters')
if missing:
    print('no Noto font has:', ' '.join(chr(c) for c in sorted(missing)))
PY
ls -la "$out"
