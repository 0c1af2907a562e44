#!/usr/bin/env bash
# Installs the Debian packages listed in scripts/packages.txt that are missing, then configures and
# builds cinesplat (Release) in build/. Idempotent: a second run installs nothing and rebuilds only
# what changed. Used by ./run.sh and ./test.sh.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

mapfile -t packages < <(grep -v '^\s*#' scripts/packages.txt | awk 'NF {print $1}')
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${#missing[@]} missing packages: ${missing[*]}"
  sudo=""
  [[ $(id -u) -eq 0 ]] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The build folder, extra configure arguments and the targets to build can be changed through the
# environment (scripts/sanitize.sh and scripts/fuzz.sh use build-asan, build-tsan and build-fuzz):
#   CINE_BUILD_DIR=build-asan CINE_CMAKE_ARGS="-DCINE_SANITIZE=address,undefined" CINE_TARGETS="a b"
build_dir="${CINE_BUILD_DIR:-build}"
werror=OFF
[[ "${CI:-}" == "true" ]] && werror=ON
read -r -a extra_args <<< "${CINE_CMAKE_ARGS:-}"
stamp="werror=$werror ${CINE_CMAKE_ARGS:-}"
configured="$(cat "$build_dir/.configured" 2>/dev/null || true)"
# A local run (CI unset) keeps a folder that a CI=true run configured with -Werror: the flag only
# adds checks, and switching it changes every compile line, so ./test.sh after `CI=true
# scripts/setup.sh` would rebuild everything (and miss ccache). The reverse must reconfigure:
# CI's build has to see every warning as an error.
if [[ "${CI:-}" != "true" && "$configured" == "werror=ON ${CINE_CMAKE_ARGS:-}" ]]; then
  werror=ON stamp="$configured"
fi
if [[ ! -f "$build_dir/build.ninja" ]] || [[ "$configured" != "$stamp" ]]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCINE_WERROR="$werror" "${extra_args[@]}"
  echo "$stamp" > "$build_dir/.configured"
fi
read -r -a targets <<< "${CINE_TARGETS:-}"
if ((${#targets[@]})); then
  cmake --build "$build_dir" --parallel "$(nproc)" --target "${targets[@]}"
else
  cmake --build "$build_dir" --parallel "$(nproc)"
fi
