#!/usr/bin/env bash
# The performance comparison in one command: tirelab's lumped closed-loop run against the same
# scheme in plain C and against scipy's solve_ivp (LSODA, Radau) at equal accuracy; also the
# N = 1000 cell run. Prints a table and writes it to target/compare/report.md.
#
#   scripts/compare.sh [compare.py options: --repeat K --scipy-repeat K --cells-repeat K --strict]
#
# Installs numpy and scipy into .tools/venv (once), compiles benches/compare/lumped.c, builds the
# compare_run example in release mode, and runs benches/compare/compare.py.
set -euo pipefail
# shellcheck source=scripts/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cd "$ROOT"

VENV="$ROOT/.tools/venv"
PY="$VENV/bin/python"
if [ ! -x "$PY" ]; then
  command -v python3 >/dev/null || apt_install python3 python3-venv
  say "creating the Python venv in .tools/venv"
  if ! python3 -m venv "$VENV"; then
    # Debian's python3 keeps venv (ensurepip) in a separate package
    rm -rf "$VENV"
    apt_install python3-venv
    python3 -m venv "$VENV" || die "cannot create a venv in $VENV"
  fi
fi
if ! "$PY" -c 'import numpy, scipy' 2>/dev/null; then
  say "installing numpy and scipy into .tools/venv"
  "$PY" -m pip install --quiet numpy scipy
fi

command -v gcc >/dev/null || apt_install gcc libc6-dev
mkdir -p target/compare
say "compiling benches/compare/lumped.c"
gcc -O3 -march=native -o target/compare/lumped benches/compare/lumped.c -lm

say "building the compare_run example (release)"
cargo build --release --example compare_run

say "running the comparison"
"$PY" benches/compare/compare.py "$@"
