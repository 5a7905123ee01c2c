#!/usr/bin/env bash
# Installs Vertebra's build and test dependencies from Debian packages.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
# python3-rosidl + rosidl-tools: rosidl's adapter translates interfaces/*/msg,srv,action
# to IDL for fastddsgen; python3-empy: the adapter's templates need it (Debian's
# python3-rosidl does not depend on it).
$SUDO apt-get install -y --no-install-recommends \
  build-essential cmake pkg-config \
  libceres-dev libeigen3-dev libsuitesparse-dev \
  liburdfdom-dev libtinyxml2-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev \
  libgtest-dev libbenchmark-dev \
  liborocos-kdl-dev libkdl-parser-dev \
  libfastrtps-dev fastddsgen openssl \
  python3-rosidl rosidl-tools python3-empy
