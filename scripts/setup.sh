#!/usr/bin/env bash
# Installs every build and test dependency from Debian 12's packages. Idempotent:
# packages already present are skipped, and nothing runs apt when all are there.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libembree-dev        # ray casting (Embree 3)
  libtbb-dev           # threads (oneTBB)
  libopenexr-dev libimath-dev  # EXR images
  libpng-dev           # PNG images
  libstb-dev           # PNG and Radiance HDR reading (stb_image; compare's references)
  nlohmann-json3-dev   # JSON scenes
  libcli11-dev         # command line
  libpcg-cpp-dev       # PCG32 random numbers
  libtinyobjloader-dev # OBJ/MTL meshes
  libtinygltf-dev      # glTF 2.0 scenes
  libopenmpi-dev openmpi-bin  # MPI ranks: one chain per rank under mpirun (docs/cluster.md)
  libgtest-dev libgmock-dev  # tests
  clang-15 libfuzzer-15-dev  # the sanitizer build and its fuzzers (scripts/build.sh asan)
  openimageio-tools    # tests only: idiff, the cross-check of compare's RMSE and mean error
  libbenchmark-dev     # benchmarks
  pybind11-dev python3-dev  # the Python module
  python3-numpy python3-pytest  # its arrays and its tests
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages are installed"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "setup: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
