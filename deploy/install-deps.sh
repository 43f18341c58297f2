#!/usr/bin/env bash
# Installs every Debian package Aerie needs to build, test and run. Idempotent: packages that are
# already installed are skipped, and nothing is fetched when all are present. Works as root and
# uses sudo otherwise.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config ccache clang-format
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # make fuzz: clang with libFuzzer and the sanitizers' runtimes
  clang libclang-rt-14-dev
  # RTKLIB str2str: the RTCM relay is tested and benchmarked against it
  rtklib
  # gpsd's gpsdecode: the simulated base's RTCM 3 stream is checked with it (tests/sim)
  gpsd-clients
  # messaging: LCM (lcm-gen, lcm-logger, lcm-logplayer); its pkg-config file needs glib
  liblcm-dev liblcm-bin libglib2.0-dev
  # runtime libraries
  libboost-dev libssl-dev libgeographiclib-dev libeigen3-dev libyaml-cpp-dev
  nlohmann-json3-dev libcli11-dev libspdlog-dev libsqlite3-dev sqlite3
  # planning, perception, operator console
  libcgal-dev libgmp-dev libmpfr-dev libopencv-dev libnanoflann-dev libimgui-dev libstb-dev
  # the console's window (GLFW) and its offscreen frames (Mesa EGL, surfaceless platform)
  libglfw3-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
  # EDLines (cv::ximgproc::EdgeDrawing) for the Challenge 1 platform detector; PCG, the platform
  # filter's random engine (a third of its step was std::mt19937_64)
  libopencv-contrib-dev libpcg-cpp-dev
  # multicast route set-up for the udpm tests; the hosts of deploy/netns-fleet.sh (ip netns,
  # a bridge, veth pairs) and its radio faults (nftables' bridge filter: cut links, frame loss)
  iproute2 nftables
  # systemd-analyze: the deploy/systemd units are verified by the tests
  systemd
  # GNU parallel: aerie campaign --emit-jobs writes a job file for it (tests/cli)
  parallel
  # the dashboard's browser test: Debian's Chromium, driven by playwright-core from npm
  chromium
  # the tests' scripts read summary.json and CSV files with Python
  python3
)
# npm (with Debian's nodejs) unless a node installation already brings its own npm.
if ! command -v npm >/dev/null 2>&1; then packages+=(npm); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO="sudo"
  else
    echo "install-deps: not root and no sudo; install these packages: ${missing[*]}" >&2
    exit 1
  fi
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
