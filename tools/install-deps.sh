#!/usr/bin/env bash
# Installs Vertebra's build and test dependencies from Debian packages.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
# clang + libclang-rt-14-dev: only for tools/fuzz-and-sanitize.sh (ASan/UBSan, libFuzzer).
# python3-rosidl + rosidl-tools: rosidl's adapter translates idl/*/msg,srv,action
# to IDL for fastddsgen; python3-empy: the adapter's templates need it (Debian's
# python3-rosidl does not depend on it).
$SUDO apt-get install -y --no-install-recommends \
  build-essential cmake pkg-config \
  libceres-dev libeigen3-dev libsuitesparse-dev \
  liburdfdom-dev libtinyxml2-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev \
  libgtest-dev libbenchmark-dev \
  liborocos-kdl-dev libkdl-parser-dev \
  libfastrtps-dev fastddsgen openssl \
  chromium libjs-three libjs-chart.js python3 \
  clang libclang-rt-14-dev \
  python3-rosidl rosidl-tools python3-empy
# chromium, libjs-three, libjs-chart.js: vertebra-view inlines three.js and
# Chart.js into its HTML and renders PNGs / runs the browser tests in headless
# chromium, driven by tools/view/vertebra-view-browser.py (python3 stdlib only).
