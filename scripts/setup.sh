#!/usr/bin/env bash
# Installs every Debian package articover needs to build, test and run (Debian 12).
# Idempotent: only missing packages are installed. Run as root or with sudo available.
set -euo pipefail
PKGS=(
  build-essential cmake ninja-build pkg-config git
  libbullet-dev libassimp-dev libeigen3-dev libompl-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri
  libpng-dev zlib1g-dev libtinyxml2-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev glslang-tools clang-format
  libopencv-imgproc-dev libembree-dev
  python3 python3-dev python3-numpy python3-matplotlib pybind11-dev
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PKGS[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
