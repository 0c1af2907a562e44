#!/usr/bin/env bash
# Fetches and builds OpenSplat (github.com/pierotofy/OpenSplat) in CPU mode OUTSIDE the repository
# (default /tmp/opensplat) against Debian's libtorch-dev and libopencv-dev; none of its code is
# committed here. Used by scripts/peer_opensplat.sh (lego) and scripts/peer_opensplat_capture.sh
# (COLMAP captures).
#   scripts/opensplat_build.sh [WORK]       -> WORK/build/opensplat
# OPENSPLAT_GIT, NANOFLANN_GIT, CXXOPTS_GIT override where sources are cloned from (e.g. local
# mirrors: `git clone` from a bare mirror's git directory works). The build runs under `nice -n 10`
# (OPENSPLAT_NICE overrides): it is long and the machine is shared.
set -euo pipefail
work="${1:-/tmp/opensplat}"
need=()
for p in libtorch-dev libopencv-dev nlohmann-json3-dev cmake g++ git python3 ffmpeg; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if ((${#need[@]})); then
  sudo=""; [[ $(id -u) -eq 0 ]] || sudo="sudo"
  $sudo apt-get install -y -qq --no-install-recommends "${need[@]}"
fi
mkdir -p "$work"
[[ -d "$work/src/.git" ]] || git clone -q "${OPENSPLAT_GIT:-https://github.com/pierotofy/OpenSplat}" "$work/src"
# CPU only: no CUDA toolkit -> OpenSplat's CMake falls back to CPU. Its FetchContent dependencies are
# provided locally so the build needs no network at configure time: nanoflann v1.5.5 and cxxopts
# v3.2.0 cloned at their tags, nlohmann_json from Debian's nlohmann-json3-dev through a tiny
# interface-target shim.
deps="$work/deps"
mkdir -p "$deps"
[[ -d "$deps/nanoflann" ]] || git clone -q --branch v1.5.5 "${NANOFLANN_GIT:-https://github.com/jlblancoc/nanoflann}" "$deps/nanoflann"
[[ -d "$deps/cxxopts" ]] || git clone -q --branch v3.2.0 "${CXXOPTS_GIT:-https://github.com/jarro2783/cxxopts}" "$deps/cxxopts"
mkdir -p "$deps/nlohmann_json"
cat > "$deps/nlohmann_json/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.16)
project(nlohmann_json_shim CXX)
add_library(nlohmann_json INTERFACE)
add_library(nlohmann_json::nlohmann_json ALIAS nlohmann_json)
CM
if [[ ! -x "$work/build/opensplat" ]]; then
  torch_dir=$(python3 - <<'PY'
import glob
c = glob.glob('/usr/lib/*/cmake/Torch') + glob.glob('/usr/share/cmake/Torch') + glob.glob('/usr/lib/cmake/Torch')
print(c[0] if c else '')
PY
)
  nice -n "${OPENSPLAT_NICE:-10}" cmake -S "$work/src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DGPU_RUNTIME=CPU \
    ${torch_dir:+-DTorch_DIR=$torch_dir} \
    -DFETCHCONTENT_SOURCE_DIR_NANOFLANN="$deps/nanoflann" -DFETCHCONTENT_SOURCE_DIR_CXXOPTS="$deps/cxxopts" \
    -DFETCHCONTENT_SOURCE_DIR_NLOHMANN_JSON="$deps/nlohmann_json" -DFETCHCONTENT_FULLY_DISCONNECTED=ON
  nice -n "${OPENSPLAT_NICE:-10}" cmake --build "$work/build" -j"$(nproc)"
fi
