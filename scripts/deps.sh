#!/usr/bin/env bash
# Installs the system packages the test suite needs (CMake, a C++ compiler, Eigen, pkg-config, valgrind,
# Mesa's software Vulkan for the GPU-path tests, Python's venv for the nuScenes devkit check). Idempotent; needs root (apt) only when
# something is missing.
set -euo pipefail
need=()
command -v cmake >/dev/null || need+=(cmake)
command -v g++ >/dev/null || need+=(g++)
command -v pkg-config >/dev/null || need+=(pkg-config)
# valgrind memcheck over the C ABI tests (scripts/valgrind.sh).
command -v valgrind >/dev/null || need+=(valgrind)
[ -f /usr/include/eigen3/Eigen/Geometry ] || need+=(libeigen3-dev)
[ -e /usr/share/vulkan/icd.d/lvp_icd.x86_64.json ] || [ -e /usr/share/vulkan/icd.d/lvp_icd.json ] || need+=(mesa-vulkan-drivers)
ldconfig -p 2>/dev/null | grep -q libvulkan.so.1 || need+=(libvulkan1)
# The nuScenes devkit check makes a Python venv (python3-venv; pip comes with it).
command -v python3 >/dev/null || need+=(python3)
python3 -c "import ensurepip, venv" 2>/dev/null || need+=(python3-venv)
if [ ${#need[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${need[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "need root (or sudo) to apt-get install ${need[*]}" >&2; exit 1; }
  SUDO=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${need[@]}"
