#!/usr/bin/env bash
# Renders the tape of examples/02_bottleneck.cpp (Tape::dot()) as docs/tutorial_tape.png with
# Graphviz's dot (Debian package graphviz). Needs a built tree:
#   tools/render_tape.sh [build/release]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
command -v dot >/dev/null || { echo "render_tape.sh: needs Graphviz's dot (apt-get install graphviz)" >&2; exit 2; }
dotfile=$(mktemp)
trap 'rm -f "$dotfile"' EXIT
"$build/examples/02_bottleneck" --dot "$dotfile" >/dev/null
dot -Tpng -Gdpi=80 "$dotfile" -o docs/tutorial_tape.png
echo "wrote docs/tutorial_tape.png"
