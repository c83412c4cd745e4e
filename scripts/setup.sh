#!/usr/bin/env bash
# Installs the Debian 12 packages illum builds and tests with (as root, or
# through sudo). Does nothing when they are all present already.
set -euo pipefail

packages=(
  g++ cmake ninja-build pkg-config
  nlohmann-json3-dev libtinyobjloader-dev libtinygltf-dev libcli11-dev libstb-dev libpng-dev
  libopenexr-dev openexr
  libdraco-dev libmeshoptimizer-dev gltfpack
  libgtest-dev libgmock-dev libbenchmark-dev
  libosmesa6-dev assimp-testmodels
  clang-14 libclang-rt-14-dev fonts-dejavu-core
  libsdl2-dev xvfb xdotool x11-apps
  universal-ctags strace
  slurmctld slurmd slurm-client munge ffmpeg iproute2
  emscripten nodejs chromium
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-pil
  python3-setuptools python3-wheel python3-pip python3-venv
  python3-matplotlib python3-nbclient python3-nbformat python3-ipykernel
)

# npm: these machines' Node.js (NodeSource's nodejs package) brings its
# own, which Debian's npm package conflicts with; Debian's only where
# there is none.
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
echo "setup: installing ${missing[*]}" >&2
$sudo apt-get update -q
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
