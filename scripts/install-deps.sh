#!/usr/bin/env bash
# Install the Debian 12 packages suffsim needs to build and test.
# Does nothing (and needs no network) when everything is already present.
# Usage: scripts/install-deps.sh [--test]   (--test adds the test-only anchors and
# the lint tools of scripts/lint.sh)
set -euo pipefail
build_pkgs=(build-essential cmake pkg-config libyaml-dev libsqlite3-dev libhdf5-dev
            libpng-dev libjpeg62-turbo-dev libtiff-dev libarchive-dev nettle-dev libcgal-dev libgmp-dev libmpfr-dev zlib1g-dev librandom123-dev libomp-dev)
test_pkgs=(valgrind sqlite3 hdf5-tools python3-numpy python3-skimage python3-h5py python3-pil python3-tifffile voro++ voro++-dev
           chromium-headless-shell
           slurm-wlm munge
           clang-format clang-tidy cppcheck)
want=("${build_pkgs[@]}")
if [ "${1:-}" = "--test" ]; then want+=("${test_pkgs[@]}"); fi
missing=()
for p in "${want[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done
if [ ${#missing[@]} -eq 0 ]; then
    exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
