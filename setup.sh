#!/usr/bin/env bash
# orthorl set-up: install Debian packages that are missing, configure and build (Release),
# then run one job.
#   ./setup.sh demo    the main job (orthorl demo: the CartPole DQN k sweep and its report)
#   ./setup.sh test    the whole test suite (CTest)
#   ./setup.sh build   only install and build
# Re-running is fast: packages are checked with dpkg first and the build is incremental.
set -euo pipefail
cd "$(dirname "$0")"

job="${1:-demo}"
case "$job" in
  demo|test|build) ;;
  *) echo "setup.sh: unknown job '$job'; accepted: demo, test, build" >&2; exit 2 ;;
esac

# Debian packages the build, the tests and the plots need. The reference BLAS is never
# linked: float32 products run on orthorl's own kernels (tensor/gemm.hpp), the rest on Eigen.
packages=(g++ cmake ninja-build git libeigen3-dev doctest-dev libbenchmark-dev
  libmujoco-dev libqhull-dev libmujoco-samples nlohmann-json3-dev libcli11-dev
  python3 python3-matplotlib python3-numpy)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  echo "setup.sh: installing ${missing[*]}" >&2
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
fi

# Configure once, then build incrementally.
[ -f build/release/build.ninja ] || cmake --preset release >/dev/null
cmake --build build/release --parallel "$(nproc)"

case "$job" in
  build) ;;
  test) ctest --test-dir build/release --output-on-failure --parallel "$(nproc)" ;;
  demo) ./build/release/cli/orthorl demo ;;
esac
