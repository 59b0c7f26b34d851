#!/usr/bin/env bash
# Installs the Debian 12 packages lumis builds with, if any is missing. Safe to run again.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config ccache
  libopencv-dev libglm-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libbenchmark-dev
  libopenscenegraph-dev openscenegraph libtinygltf-dev libstb-dev
  libegl-dev libgl1-mesa-dri libegl-mesa0
  libv4l-dev libopenmesh-dev
  liblua5.4-dev
  libimgui-dev libglfw3-dev xvfb xauth xdotool # the editor (editor/) and its GUI test under Xvfb
  clang libclang-rt-14-dev # libFuzzer (-fsanitize=fuzzer) and the sanitizer runtimes for fuzz/
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "lumis: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
