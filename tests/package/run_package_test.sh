#!/usr/bin/env bash
# The installed CMake package, from a project outside the tree (tests/package/consumer):
#   1. the build tree under test installed into a prefix, the consumer built against it with
#      robotics, run, and the C program's shared libraries checked for robotics and peers;
#   2. the core alone configured and built from the sources with -DCSPZ_BUILD_ROBOTICS=OFF while
#      pkg-config and CMake see no urdfdom, KDL, FCL, OMPL or qhull, installed, and the consumer
#      built against it without robotics, run.
# Usage: run_package_test.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
src=$1 build=$2 work=$3
rm -rf "$work" && mkdir -p "$work/empty-pkgconfig"
log() { echo "== $*"; }

consume() {  # consume PREFIX ROBOTICS(ON|OFF) NAME
  local prefix=$1 robotics=$2 dir=$work/consumer-$3
  cmake -S "$src/tests/package/consumer" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$prefix" -DEXPECT_ROBOTICS="$robotics" >"$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
  cmake --build "$dir" >>"$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
  "$dir/write_and_read" "$dir/field.cspz"
  "$dir/read_c" "$dir/field.cspz"
  if [ "$robotics" = ON ]; then "$dir/robot_map" "$dir/robot.cspz"; fi
  # The C program links the core and the C API only: no robotics or benchmark library. (qhull,
  # when the core was built with it, is the hull mask scheme's: its decoder rebuilds the hulls.)
  if ldd "$dir/read_c" | grep -Ei 'urdf|kdl|fcl|ompl|zfp|zstd|lzma|roaring|fftw|boost'; then
    echo "read_c links a robotics or benchmark library" >&2
    exit 1
  fi
}

log "install $build, consume with robotics"
cmake --install "$build" --prefix "$work/full" >"$work/install-full.log"
consume "$work/full" ON full

log "core alone: configure and build without the robotics packages"
# Built unoptimised: this step shows that the core builds and installs without those packages,
# and an optimised build of it costs CI minutes for nothing (the consumer's run is tiny). With
# clang when it is installed (scripts/install-deps.sh installs it): it compiles the core in about
# two thirds of GCC's time, and the consumer, built by the default compiler, links it all the same.
compilers=()
if command -v clang++-14 >/dev/null && command -v clang-14 >/dev/null; then
  compilers=(-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14)
fi
PKG_CONFIG_LIBDIR=$work/empty-pkgconfig PKG_CONFIG_PATH= \
  cmake -S "$src" -B "$work/core-build" -G Ninja "${compilers[@]}" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0 \
  -DCMAKE_C_FLAGS_DEBUG=-O0 -DCSPZ_BUILD_ROBOTICS=OFF \
  -DCMAKE_DISABLE_FIND_PACKAGE_ompl=ON \
  >"$work/core-configure.log" 2>&1 || { cat "$work/core-configure.log"; exit 1; }
cmake --build "$work/core-build" -j "$(nproc)" >"$work/core-build.log" 2>&1 || { tail -50 "$work/core-build.log"; exit 1; }
cmake --install "$work/core-build" --prefix "$work/core" >"$work/install-core.log"
if ls "$work/core/include/cspz" | grep -E '^(collision_census|planner|robot|sampler|scene|srdf|urdf_meshes)\.h$'; then
  echo "the core package installs robotics headers" >&2
  exit 1
fi
PKG_CONFIG_LIBDIR=$work/empty-pkgconfig PKG_CONFIG_PATH= consume "$work/core" OFF core
log "package test passed"
