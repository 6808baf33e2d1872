#!/usr/bin/env bash
# Installs what burden's build, tests, examples and benchmarks need on Debian 12, if missing.
# Safe to run again: it only calls apt-get when a package is absent.
set -euo pipefail
pkgs=(cmake make g++ libeigen3-dev catch2 libbenchmark-dev libcli11-dev zlib1g-dev libopenmpi-dev openmpi-bin)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "burden: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
