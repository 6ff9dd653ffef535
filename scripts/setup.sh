#!/usr/bin/env bash
# Installs every Debian 12 package visbuf needs to build, test and run on a
# new machine (lavapipe is the Vulkan device when there is no GPU).
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  libvulkan-dev glslc spirv-tools libspirv-cross-c-shared-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  libglm-dev libfmt-dev libcli11-dev nlohmann-json3-dev libstb-dev libtinygltf-dev libmeshoptimizer-dev
  libwebp-dev libdraco-dev
  libgtest-dev libembree-dev assimp-testmodels clang libclang-rt-14-dev
  libglfw3-dev libimgui-dev libx11-dev xvfb xauth
  python3 python3-matplotlib python3-jsonschema
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO=sudo
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
echo "setup: all packages present"
