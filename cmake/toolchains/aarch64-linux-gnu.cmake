# Cross build for 64-bit Arm companion computers running Debian 12 arm64 (Raspberry Pi
# OS bookworm 64-bit, or a Debian 12 image on another board) with Debian 12's cross
# compiler and multiarch libraries:
#   dpkg --add-architecture arm64
#   apt install crossbuild-essential-arm64 libfastrtps-dev:arm64 libyaml-cpp-dev:arm64 ...
#   cmake -S . -B build/arm64 -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake
# docker/Dockerfile.arm64 does all of it in a container (the arm64 development packages
# replace the host's amd64 ones, so do not install them on a workstation).
# fastddsgen runs on the build machine (it is Java); everything linked is arm64.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# Multiarch: with CMAKE_LIBRARY_ARCHITECTURE set, find_library and find_package look in
# /usr/lib/aarch64-linux-gnu (and its cmake/ packages) and never in the build machine's
# /usr/lib/x86_64-linux-gnu; headers of architecture-independent packages (Eigen,
# CLI11) stay in /usr/include. No sysroot: Debian's multiarch is the sysroot.

# Tests built here run under qemu-user (scripts/test-arm64 runs the services that way).
find_program(UAVRELAY_QEMU_AARCH64 qemu-aarch64-static)
if(UAVRELAY_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${UAVRELAY_QEMU_AARCH64})
endif()
