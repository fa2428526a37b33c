#!/usr/bin/env bash
# Renders the tape of examples/02_bottleneck.cpp (Tape::dot()) as docs/tutorial_tape.png with
# Graphviz's dot (Debian package graphviz), and keeps its source beside it as
# docs/tutorial_tape.dot: the examples' test holds that file against what the program writes
# now, so a picture that no longer shows the tape fails the tests. Needs a built tree:
#   tools/render_tape.sh [build/release]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
command -v dot >/dev/null || { echo "render_tape.sh: needs Graphviz's dot (apt-get install graphviz)" >&2; exit 2; }
"$build/examples/02_bottleneck" --dot docs/tutorial_tape.dot >/dev/null
dot -Tpng -Gdpi=80 docs/tutorial_tape.dot -o docs/tutorial_tape.png
echo "wrote docs/tutorial_tape.dot and docs/tutorial_tape.png"
