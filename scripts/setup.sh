#!/usr/bin/env bash
# One-command set-up for a fresh Debian 12 machine:
#   1. installs every Debian package clshade needs (idempotent, no prompts),
#   2. configures and builds (Release) into build/,
#   3. renders the default scene to out/default.png and out/default.exr.
# Run as root, or as a user with sudo.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake pkg-config git
  ocl-icd-opencl-dev opencl-headers opencl-clhpp-headers pocl-opencl-icd clinfo
  libglm-dev libopenexr-dev libpng-dev zlib1g-dev libjpeg-dev libopenimageio-dev openimageio-tools libtinygltf-dev nlohmann-json3-dev libstb-dev
  libgtest-dev libgmock-dev libcli11-dev librandom123-dev
  libbenchmark-dev python3 python3-matplotlib
  libembree-dev
  assimp-testmodels
  clang libclang-rt-14-dev
  libopenmpi-dev openmpi-bin
)

as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  as_root apt-get update -qq
  as_root apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all Debian packages already installed"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"

mkdir -p out
./build/clshade render -o out/default.png -o out/default.exr
echo "setup: rendered out/default.png and out/default.exr"
