#!/usr/bin/env bash
# Installs strand's Debian packages (if missing) and builds it. Used by share/run.sh and
# share/test.sh. Environment: STRAND_BUILD_DIR (default build), STRAND_BUILD_TYPE (Release),
# STRAND_SANITIZE (OFF), STRAND_CMAKE_ARGS (extra CMake options).
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(build-essential cmake pkg-config libeigen3-dev libfftw3-dev libfmt-dev libspdlog-dev
          libtomlplusplus-dev doctest-dev libcli11-dev libmuparser-dev zlib1g-dev nlohmann-json3-dev libopenmpi-dev openmpi-bin python3-matplotlib
          python3-numpy pybind11-dev python3-pybind11 python3-pytest python3-pyflakes clang libclang-rt-14-dev
          libhdf5-dev python3-h5py python3-xarray python3-h5netcdf python3-pandas
          paraview python3-paraview xvfb xauth)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y --no-install-recommends "${missing[@]}"
fi
build="${STRAND_BUILD_DIR:-build}"
# shellcheck disable=SC2086 # STRAND_CMAKE_ARGS is a list of extra -D options
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE="${STRAND_BUILD_TYPE:-Release}" -DSTRAND_SANITIZE="${STRAND_SANITIZE:-OFF}" \
  ${STRAND_CMAKE_ARGS:-}
cmake --build "$build" -j"$(nproc)"
# Lets python3 import the module from this build (as an editable install would): a .pth file in
# the user's site-packages naming "$build/python". Not for sanitizer builds (no module there).
if [ -d "$build/python" ] && [ "${STRAND_SANITIZE:-OFF}" = "OFF" ]; then
  for py in /usr/bin/python3 python3; do
    command -v "$py" > /dev/null || continue
    site="$("$py" -m site --user-site)"
    mkdir -p "$site" && echo "$PWD/$build/python" > "$site/strand-build.pth"
  done
  echo "python3: 'import strand' uses $PWD/$build/python (via strand-build.pth in the user's site-packages)"
fi
