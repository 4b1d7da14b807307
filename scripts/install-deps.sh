#!/usr/bin/env bash
# Installs exactly the Debian 12 packages pushbench builds, tests and benchmarks with.
# Idempotent: packages already present are skipped by apt; safe to run on every CI start.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config git
  curl              # the serve tests talk to the server as a user would
  iproute2          # robot_link.unreachable takes a route away in a network namespace of its own
  python3           # scripts: the layering check, the output comparison
  clang-format      # scripts/check-format.sh (CI fails on an unformatted file)
  # engine
  libbox2d-dev      # physics (box2d::box2d)
  libcgal-dev       # convex decomposition (header-only, one .cpp)
  libeigen3-dev     # maths
  nlohmann-json3-dev libcli11-dev libspdlog-dev
  libnanoflann-dev  # k-NN at scale
  libapriltag-dev   # marker detection (camera tracker)
  libboost-dev      # Boost.Beast and Asio: the command socket (header-only)
  libompl-dev       # planning the object's way among obstacles (engine/plan)
  libsodium-dev     # the robot link's keys and MACs (link/protocol)
  libssl-dev openssl  # TLS for serve (Beast's ssl_stream); the tests make a self-signed certificate
  # renderer: off-screen GL (OSMesa and EGL surfaceless), ImGui, fonts, images and video
  libosmesa6-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libimgui-dev fonts-dejavu-core
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  libmujoco-dev     # benchmarks only: the fidelity pushes in MuJoCo 2.2 (the engine never links it)
  visp-images-data  # real photographs of AprilTags with reference corners (tests)
  # the page in a real browser (tests): Debian's Chromium, driven by playwright-core from npm
  chromium
  # a real V4L2 camera device for tests: the kernel's vivid driver, in a QEMU virtual machine
  qemu-system-x86 linux-image-amd64 busybox-static cpio v4l-utils
  # sweeps as Slurm job arrays: a single-node Slurm the tests start and stop themselves
  slurm-wlm munge
)

missing=()
# Node.js and npm come with this machine kind (Node 20); a machine without them gets Debian's.
command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

# The browser tests' npm packages, pinned by tests/web/package-lock.json (no browser download:
# playwright-core drives Debian's /usr/bin/chromium).
npm_ci() {
  local web
  web="$(dirname "$0")/../tests/web"
  if [ ! -d "$web/node_modules/playwright-core" ] || [ "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]; then
    echo "install-deps: npm ci in tests/web"
    (cd "$web" && npm ci --no-audit --no-fund --loglevel=error)
  fi
}

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  npm_ci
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
npm_ci
