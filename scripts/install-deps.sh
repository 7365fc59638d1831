#!/usr/bin/env bash
# Installs, from Debian 12's apt, whatever dobcsim needs to build, test and plot that is not installed yet.
# Needs root (or sudo). Usage: scripts/install-deps.sh [--run | --containers | --fuzz]
#   --run: only what building and running the scenarios needs (scripts/a4d.sh: the main job, its plots), not the
#          tests' and benchmarks' libraries, readers, load and cluster tools (a fresh machine gets to its first plot
#          sooner; scripts/test.sh installs the rest)
#   --containers: also podman & co.;  --fuzz: also clang and its runtime (libFuzzer, ASan, UBSan) for scripts/fuzz.sh
set -euo pipefail

run_only=0
for arg in "$@"; do [[ $arg == --run ]] && run_only=1; done
# What building and running the scenarios needs (--run installs only these).
packages=(
  g++ cmake ninja-build make pkg-config ccache
  libfastrtps-dev fastddsgen                   # Fast DDS 2.9.1 and its IDL generator
  libsundials-dev                              # CVODE, ARKODE
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libsdp-dev                                   # CSDP, the SDP solver behind the LMI design tools
  python3 python3-matplotlib                   # plots (run with /usr/bin/python3)
  procps
  libzip-dev libexpat1-dev                     # the FMU loader (common/fmi): unzip, modelDescription.xml
  libmatio-dev libzstd-dev liblz4-dev          # recordings as MATLAB .mat and MCAP (common/formats)
)
# The rest: the tests, the benchmarks, secure and Python components, and the tools the tests drive.
if ((run_only == 0)); then
  packages+=(
    fastdds-tools                              # fast-discovery-server (--start-discovery-server)
    libgtest-dev libbenchmark-dev
    iproute2                                   # network namespaces (tests/system/netns_test.sh)
    openssl                                    # DDS Security: the PKI of a run (dobcsim-pki)
    stress-ng                                  # CPU load for the determinism-under-load test
    valgrind                                   # DHAT: who allocates on the step path (tests/system/allocation_test.cpp)
    time                                       # /usr/bin/time: bench/cold_build.sh
    pybind11-dev python3-dev python3-numpy      # Python control laws (dobcsim-py-controller)
    cyclonedds-tools                           # idlc: checks that idl/dobcsim.idl is standard IDL 4
  )
fi
# The readers the tests check the recordings with (scipy.io.loadmat; the npm package @mcap/core, tests/formats/node:
# node and npm, Debian's where the machine has none of its own). An image that builds without tests skips them
# (DOBCSIM_SKIP_TEST_READERS=1, docker/Dockerfile).
if [[ ${DOBCSIM_SKIP_TEST_READERS:-0} != 1 ]] && ((run_only == 0)); then
  packages+=(python3-scipy)
  if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
    packages+=(nodejs npm)
  fi
fi
# A single-node Slurm cluster for the sweep test (scripts/slurm-cluster.sh); not in images that skip that test.
if [[ ${DOBCSIM_SKIP_SLURM:-0} != 1 ]] && ((run_only == 0)); then
  packages+=(slurm-wlm munge)
fi
for arg in "$@"; do
  case $arg in
    # dnsname: pods and containers on a podman network find each other by name (docker/kube: the discovery server);
    # catatonit: the pause process of a pod's infra container (podman kube play)
    --containers) packages+=(podman buildah runc uidmap slirp4netns debootstrap docker-compose
                             golang-github-containernetworking-plugin-dnsname catatonit) ;;
    --fuzz) packages+=(clang libclang-rt-14-dev) ;;
    --run) ;;
    *) echo "install-deps: unknown option '$arg' (expected --run, --containers or --fuzz)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: everything is installed"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get -o DPkg::Lock::Timeout=600 update -qq
$sudo apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends "${missing[@]}"
