#!/usr/bin/env bash
# Installs Vertebra's build and test dependencies from Debian packages.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
# clang + libclang-rt-14-dev: only for tools/fuzz-and-sanitize.sh (ASan/UBSan, libFuzzer).
$SUDO apt-get install -y --no-install-recommends \
  build-essential cmake pkg-config \
  libceres-dev libeigen3-dev libsuitesparse-dev \
  liburdfdom-dev libtinyxml2-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev \
  libgtest-dev libbenchmark-dev \
  liborocos-kdl-dev libkdl-parser-dev \
  libfastrtps-dev fastddsgen openssl \
  clang libclang-rt-14-dev
