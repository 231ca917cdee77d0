#!/usr/bin/env bash
# Installs the Debian 12 packages soty needs to build, test and benchmark. Idempotent: when
# everything is present it only checks (about a second) and installs nothing.
set -euo pipefail
pkgs=(build-essential cmake ninja-build ccache pkg-config
      libeigen3-dev libhdf5-dev zlib1g-dev hdf5-tools libopencv-dev libcli11-dev libbox2d-dev
      libgtest-dev libgmock-dev libbenchmark-dev libfann-dev
      python3-h5py python3-numpy xvfb xauth xdotool imagemagick)
pkgs+=(nlohmann-json3-dev)  # JSON for soty-play match --json and soty-train evaluate --json
pkgs+=(protobuf-compiler libprotobuf-dev)  # net: FIRASim and VSSReferee wire formats (docs/host.md)
pkgs+=(clang-14 libclang-rt-14-dev)  # scripts/fuzz.sh: libFuzzer, ASan, UBSan
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}" >&2
  sudo=""; [[ $(id -u) -eq 0 ]] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
