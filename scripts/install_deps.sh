#!/usr/bin/env bash
# Installs the Debian 12 packages panto needs to build, test and plot, and only those that are
# missing. Idempotent: a second run installs nothing. Fails loudly (non-zero exit, the apt error
# on stderr) when a package cannot be installed.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev        # Eigen 3.4: dense linear algebra
  libceres-dev         # Ceres 2.1: least squares (ROM fitting, calibration)
  libnlopt-cxx-dev     # NLopt 2.7: derivative-free optimisation (calibration)
  libsundials-dev      # SUNDIALS 6.4: CVODE / IDA time integration
  libyaml-cpp-dev      # case files
  libcli11-dev         # command line
  nlohmann-json3-dev   # summary.json
  libhdf5-dev          # snapshots (C and C++ bindings)
  libgmsh-dev          # meshes for the 2D flow solver (generation and .msh files)
  libfftw3-dev         # Welch power spectral densities
  libsuitesparse-dev   # UMFPACK 5: the wall-resolved flow's sparse LU
  libgtest-dev libgmock-dev
  libbenchmark-dev     # bench/
  libopenmpi-dev openmpi-bin  # MPI sweeps (mpirun -n N panto sweep ...)
  gnuplot-nox          # PNG figures (pngcairo terminal)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install_deps: missing packages (${missing[*]}) and not root; run as root or install them" >&2
  exit 1
fi

echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install_deps: done"
