#!/usr/bin/env bash
# Quick start, step 1: install the Debian packages linea needs (only those missing), build,
# and render the default scene headless to out/default.png.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake ninja-build g++ pkg-config libglfw3-dev libglm-dev libosmesa6-dev
          libtinygltf-dev nlohmann-json3-dev libstb-dev libopenimageio-dev libgtest-dev
          libegl-dev gnuplot-nox clang libclang-rt-14-dev xvfb xauth xdotool
          glslang-tools mesa-vulkan-drivers libvulkan-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

bash tools/configure.sh --force
cmake --build build -j"$(nproc)"
mkdir -p out
./build/bin/linea render models/default.gltf -o out/default.png --size 960x720
echo "setup: the default scene is in $(pwd)/out/default.png"
