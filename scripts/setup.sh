#!/usr/bin/env bash
# Installs every dependency from Debian's archive, then configures and builds
# rendezvous into ./build. Run as root (or through sudo) on Debian 12.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  # toolchain (build-essential's gcc 12 brings the ASan, UBSan and TSan runtimes of
  # scripts/sanitize.sh: libasan8, libubsan1, libtsan2 through libgcc-12-dev)
  build-essential cmake ninja-build pkg-config git
  # the libFuzzer harnesses (fuzz/, docs/fuzzing.md): clang and its fuzzer, ASan and
  # UBSan runtimes (libclang_rt.fuzzer-x86_64.a is in libclang-rt-14-dev)
  clang-14 libclang-rt-14-dev
  # the code formatter of scripts/format.sh and .clang-format (docs/contributing.md)
  clang-format-14
  # C++ libraries
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # the rendezvous command's allocator, with transparent huge pages (apps/CMakeLists.txt)
  libjemalloc-dev
  # the MuJoCo plant (docs/physics.md): Debian's MuJoCo 2.2.2; its CMake config needs
  # libqhull-dev's headers; its offscreen renderer runs on Mesa's headless EGL
  libmujoco-dev libqhull-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
  # DDS middleware (distributed deployment)
  libfastrtps-dev libfastcdr-dev fastddsgen
  # `fastdds shm clean`: the deploy tests remove stale shared-memory files first (tests/deploy)
  fastdds-tools
  # a second DDS vendor, the ROS 2 peer of the interoperation tests (docs/deployment.md)
  cyclonedds-dev cyclonedds-tools
  # the live view's WebSocket server (Boost.Beast, header-only)
  libboost-dev
  # the secure fleet's keystore (`rendezvous-fleet keystore create`: CAs, certificates,
  # S/MIME-signed governance and permissions; docs/deployment.md)
  openssl
  # figures, animation, report test, benchmark peers
  python3 python3-matplotlib python3-numpy python3-scipy python3-yaml ffmpeg chromium
  # the rendezvous Python module (docs/python.md) and its tests; pandas and tqdm
  # give Result.to_pandas() and the progress bars (pandas also reads the fleet's CSVs
  # in tests/deploy/fleet_test.py); nbclient and ipykernel run the example notebook
  # in the tests
  pybind11-dev python3-dev python3-pytest python3-pandas python3-tqdm
  python3-nbclient python3-nbformat python3-ipykernel
  # rendezvous.sweep(..., executor=client): a sweep's shards on a dask.distributed
  # Client (docs/python.md; tests/python/test_dask.py starts a LocalCluster)
  python3-distributed
  # network namespaces, netem, and its netfilter stand-in (iptables statistic match
  # for loss, a netfilter queue for delay) for the fleet fault tests
  iproute2 kmod iptables libnetfilter-queue-dev
  # the single-node Slurm cluster of tests/slurm (sweep-submit, docs/sweep.md)
  munge slurmctld slurmd slurm-client
)

# node and npm run the test clients written with Foxglove's readers (tests/node);
# Debian's nodejs and npm, unless the machine already has a node with its npm.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then packages+=(nodejs npm); fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${packages[@]}"

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DRENDEZVOUS_BUILD_PYTHON=ON
cmake --build build -j"$(nproc)"

# The libFuzzer harnesses (docs/fuzzing.md): clang, in a build folder of their own
# where everything is instrumented; only the parsers and checks they exercise.
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++-14 \
      -DRENDEZVOUS_BUILD_FUZZERS=ON -DRENDEZVOUS_BUILD_TESTS=OFF -DRENDEZVOUS_BUILD_APPS=OFF
cmake --build build-fuzz -j"$(nproc)" --target fuzzers

# The npm packages of the node test clients, at the versions package-lock.json pins.
npm ci --prefix tests/node --no-audit --no-fund

# `import rendezvous` for Debian's /usr/bin/python3 (and so for Jupyter kernels)
# with no PYTHONPATH: build/python/rendezvous.pth names this build's module folder
# and python/ (docs/python.md). A .pth rather than a copy, so that a rebuild is
# what the next interpreter imports.
site="$(/usr/bin/python3 -c 'import sysconfig; print(sysconfig.get_path("platlib"))')"
$SUDO mkdir -p "$site"
$SUDO install -m 644 build/python/rendezvous.pth "$site/rendezvous.pth"
