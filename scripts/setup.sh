#!/usr/bin/env bash
# Installs the Debian 12 packages Loom needs (idempotent; runs as root or through sudo)
# and configures + builds the project into build/ (Release by default).
#
#   scripts/setup.sh            install packages, configure, build
#   scripts/setup.sh --deps     install packages only
#
# Environment: BUILD_DIR (default build), BUILD_TYPE (default Release),
#              LOOM_WERROR=ON to turn warnings into errors (CI does).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
    build-essential cmake ninja-build pkg-config clang-format
    libtbb-dev libeigen3-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
    libpcg-cpp-dev libembree-dev libopenexr-dev libimath-dev libstb-dev libpugixml-dev
    libjpeg62-turbo-dev libpng-dev  # decoding JPEG and PNG (stb writes PNG)
    libgtest-dev libgmock-dev libbenchmark-dev
    python3-matplotlib python3-numpy
    pybind11-dev python3-dev python3-pytest  # the Python module (docs/python.md)
    libcpp-httplib-dev chromium  # loom serve (docs/serve.md) and its browser test
    parallel  # docs/cluster.md: shards of a sweep (and their test)
    clang-14 libfuzzer-14-dev  # scripts/fuzz.sh
)

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
    echo "setup: installing ${missing[*]}"
    sudo_cmd=()
    [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
    export DEBIAN_FRONTEND=noninteractive
    "${sudo_cmd[@]}" apt-get update -qq
    "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
[[ "${1:-}" == "--deps" ]] && exit 0

build_dir="${BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build_dir" -G Ninja \
    -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" \
    -DLOOM_WERROR="${LOOM_WERROR:-OFF}"
cmake --build "$build_dir" --parallel "$(nproc)"
