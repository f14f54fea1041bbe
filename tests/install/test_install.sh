#!/usr/bin/env bash
# Installs a build to a temporary prefix and uses it as a downstream project would:
# find_package(ebcs) builds the C++ example (installed in share/ebcs/examples) and it prints a
# cage for obj3 in the parallel jaw; pkg-config --cflags --libs ebcs compiles and links a tiny
# program; the installed executables, configs, data and docs are where docs/install.md says.
# Usage: test_install.sh BUILD_DIR SOURCE_DIR [samples=5000]
set -euo pipefail
build=$1 src=$2 samples=${3:-5000}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ebcs-install-test-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
fail() { echo "test_install: FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }

for f in bin/ebcs-synthesize bin/ebcs-sample bin/ebcs-triangulate bin/ebcs-filtration \
         bin/ebcs-persistence bin/ebcs-gripper bin/ebcs-sweep \
         include/ebcs/common/geometry/shape.h include/ebcs/stages/sample/sample_stage.h \
         lib/libebcs_geometry.a lib/libebcs_io.a lib/libebcs_stage_persistence.a \
         lib/cmake/ebcs/ebcsConfig.cmake lib/cmake/ebcs/ebcsConfigVersion.cmake \
         lib/cmake/ebcs/ebcsTargets.cmake lib/pkgconfig/ebcs.pc \
         share/ebcs/configs/default-example.toml share/ebcs/data/parts/obj3.wkt \
         share/ebcs/examples/CMakeLists.txt share/ebcs/examples/synthesize_cage.cpp \
         share/ebcs/sweep share/doc/ebcs/README.md share/doc/ebcs/install.md; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
[ ! -e "$prefix/include/ebcs/common/util/cli.h" ] || fail "cli.h (CLI11) is installed"
for f in stages/sample/sampling_options.h pipelines/python pipelines/sweep pipelines/render; do
  [ ! -e "$prefix/include/ebcs/$f" ] || fail "not a library header, but installed: include/ebcs/$f"
done
"$prefix/bin/ebcs-synthesize" --help >/dev/null || fail "installed ebcs-synthesize --help"

# find_package(ebcs): the example as a downstream project, against the prefix only.
cmake -S "$prefix/share/ebcs/examples" -B "$tmp/example" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release >"$tmp/configure.log" 2>&1 || { cat "$tmp/configure.log"; fail "configure the example"; }
cmake --build "$tmp/example" -j2 >"$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; fail "build the example"; }
out=$("$tmp/example/ebcs_example_synthesize_cage" "$src/data/parts/obj3.wkt" \
      "$src/data/grippers/parallel_jaw_fig5.wkt" "$samples") || fail "the example exited $?"
echo "$out"
echo "$out" | grep -Eq "^samples $samples, tetrahedra [0-9]+, direction 90 deg, H2 pairs [0-9]+, cages [1-9]" \
  || fail "the example's first line"
echo "$out" | grep -Eq '^best cage: x -?[0-9.]+ y -?[0-9.]+ theta [0-9.]+ escape energy ([0-9.]+|inf)$' \
  || fail "the example printed no cage"

# A consumer whose project() enables only CXX (FindHDF5 needs C: ebcsConfig.cmake enables it).
mkdir -p "$tmp/cxxonly"
cat >"$tmp/cxxonly/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.16)
project(downstream CXX)
find_package(ebcs REQUIRED)
add_executable(tiny tiny.cpp)
target_link_libraries(tiny PRIVATE ebcs::io)
CMAKE
cat >"$tmp/cxxonly/tiny.cpp" <<'CPP'
#include <cstdio>
#include "common/util/sha256.h"
int main() { std::printf("%s\n", ebcs::sha256_hex("abc").c_str()); }
CPP
cmake -S "$tmp/cxxonly" -B "$tmp/cxxonly/build" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release >"$tmp/cxxonly.log" 2>&1 || { cat "$tmp/cxxonly.log"; fail "configure a CXX-only consumer"; }
cmake --build "$tmp/cxxonly/build" >>"$tmp/cxxonly.log" 2>&1 || { cat "$tmp/cxxonly.log"; fail "build a CXX-only consumer"; }
[ "$("$tmp/cxxonly/build/tiny")" = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad" ] \
  || fail "the CXX-only consumer's program"

# pkg-config: flags that compile and link a program on the library.
export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
flags=$(pkg-config --cflags --libs ebcs) || fail "pkg-config --cflags --libs ebcs"
echo "pkg-config: $flags"
cat >"$tmp/tiny.cpp" <<'CPP'
#include <cstdio>
#include "common/util/sha256.h"
int main() { std::printf("%s\n", ebcs::sha256_hex("abc").c_str()); }
CPP
# shellcheck disable=SC2086
c++ -O1 "$tmp/tiny.cpp" -o "$tmp/tiny" $flags || fail "compile with pkg-config's flags"
[ "$("$tmp/tiny")" = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad" ] \
  || fail "the pkg-config program"
echo "test_install: OK"
