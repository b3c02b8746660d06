#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs exactly the Debian packages pelletdem needs that are missing, and
# unpacks the header-only JSON Schema validator (valijson) into .deps/.
#
# Why valijson is unpacked rather than installed: Debian's libvalijson-dev
# depends on Qt, Poco, yaml-cpp, jsoncpp, picojson and rapidjson (about 70
# packages) although only its nlohmann adapter is used here. `apt-get download`
# fetches the same Debian package from the Debian archive and `dpkg -x` unpacks
# its headers locally; nothing outside Debian's registry is touched.
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libboost-dev libboost-filesystem-dev
  nlohmann-json3-dev libspdlog-dev catch2 libcli11-dev
  gnuplot-nox
  libnlopt-cxx-dev
  libopenmpi-dev openmpi-bin
  clang-format
  python3-vtk9 python3-numpy
  python3-dev pybind11-dev python3-pytest python3-jsonschema
)
# Optional extras named on the command line (e.g. `install-deps.sh clang-tidy` for make tidy).
packages+=("$@")

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

valijson_dir="$here/.deps/valijson"
if [ ! -f "$valijson_dir/usr/include/valijson/validator.hpp" ] && [ ! -f /usr/include/valijson/validator.hpp ]; then
  echo "install-deps: unpacking libvalijson-dev headers into .deps/valijson"
  tmp=$(mktemp -d)
  chmod 777 "$tmp"
  if ! (cd "$tmp" && apt-get download libvalijson-dev >/dev/null 2>&1); then
    "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
    (cd "$tmp" && apt-get download libvalijson-dev >/dev/null)
  fi
  mkdir -p "$valijson_dir"
  dpkg -x "$tmp"/libvalijson-dev_*.deb "$valijson_dir"
  rm -rf "$tmp"
fi
echo "install-deps: all dependencies present"
