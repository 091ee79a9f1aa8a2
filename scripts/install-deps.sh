#!/usr/bin/env bash
# Installs the Debian packages fcvio needs; does nothing when all are present.
# `install-deps.sh fuzz` also installs what `make fuzz` needs (clang, libFuzzer).
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libopencv-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libcairo2-dev
  clang-format
  parallel
)
fuzz_packages=(clang libclang-rt-14-dev)
if [ "${1:-}" = "fuzz" ]; then
  packages+=("${fuzz_packages[@]}")
fi
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
