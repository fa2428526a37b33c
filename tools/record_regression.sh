#!/usr/bin/env bash
# Records the DQN regression data (tests/data/regression/<isa>-<gemm>/) for this machine's build
# from the commit whose results the test holds training to (aa92ff9), so that a machine with
# another instruction set or GEMM backend gets its own reference. Builds that commit's orthorl in
# a temporary worktree and runs the three configs of tests/rl/test_regression.cpp.
#   tools/record_regression.sh            (takes a few minutes: three 500k-step runs)
set -euo pipefail
cd "$(dirname "$0")/.."
commit=aa92ff9
work=$(mktemp -d)
trap 'git worktree remove --force "$work/src" >/dev/null 2>&1 || true; rm -rf "$work"' EXIT
git worktree add -q --detach "$work/src" "$commit"
cmake -S "$work/src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DORTHORL_BUILD_TESTS=OFF -DORTHORL_BUILD_BENCH=OFF >/dev/null
cmake --build "$work/build" --target orthorl >/dev/null
bin="$work/build/cli/orthorl"
# The key of this build, as the test computes it.
simd=$(g++ -march=native -dM -E - </dev/null | grep -q __AVX512F__ && echo avx512 ||
       (g++ -march=native -dM -E - </dev/null | grep -q __AVX2__ && echo avx2 || echo sse))
gemm=$([ "$simd" = avx512 ] && echo orthorl || echo eigen)
out="tests/data/regression/$simd-$gemm"
mkdir -p "$out"
run() {
  "$bin" train "$@" --out "$work/$name" >/dev/null
  mkdir -p "$out/$name"
  cp "$work/$name/metrics.csv" "$work/$name/eval_episodes.csv" "$out/$name/"
}
name=cp-k2 run --preset cartpole-dqn --k 2 --seed 0
name=cp-none run --preset cartpole-dqn --projection none --seed 0
name=ac-k2 run --preset acrobot-dqn --k 2 --seed 0
echo "recorded $out"
