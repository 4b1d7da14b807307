#!/usr/bin/env bash
# Installs exactly the Debian 12 packages pushbench builds, tests and benchmarks with.
# Idempotent: packages already present are skipped by apt; safe to run on every CI start.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config git
  # engine
  libbox2d-dev      # physics (box2d::box2d)
  libcgal-dev       # convex decomposition (header-only, one .cpp)
  libeigen3-dev     # maths
  nlohmann-json3-dev libcli11-dev libspdlog-dev
  libnanoflann-dev  # k-NN at scale
  libapriltag-dev   # marker detection (camera tracker)
  libboost-dev      # Boost.Beast and Asio: the command socket (header-only)
  # renderer: off-screen GL (OSMesa and EGL surfaceless), ImGui, fonts, images and video
  libosmesa6-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libimgui-dev fonts-dejavu-core
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  visp-images-data  # real photographs of AprilTags with reference corners (tests)
  # a real V4L2 camera device for tests: the kernel's vivid driver, in a QEMU virtual machine
  qemu-system-x86 linux-image-amd64 busybox-static cpio v4l-utils
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: need root to install: ${missing[*]}" >&2
  exit 2
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
