# Cross-compiling libcsg for 64-bit ARM Linux with Debian's cross toolchain, running what it
# builds under qemu-user (scripts/test-arm.sh installs both and uses this file):
#   cmake -S . -B build-arm -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake
# The libraries come from Debian's arm64 multiarch packages (zlib1g-dev:arm64, libgtest-dev:arm64);
# the header-only ones (Eigen, nlohmann-json) are the build machine's.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
# Test discovery and ctest run the ARM binaries through qemu, with the cross C library's loader.
find_program(CSG_QEMU_AARCH64 NAMES qemu-aarch64 qemu-aarch64-static REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR "${CSG_QEMU_AARCH64};-L;/usr/aarch64-linux-gnu")
# Programs of the build machine; libraries and headers from the arm64 multiarch folders first,
# then the build machine's /usr for arch-independent packages.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# Static programs: under Debian 12's qemu-user (7.2) a dynamically linked AArch64 program hangs in
# its first pthread_create (a static one does not), and the model's tests start threads.
set(CMAKE_EXE_LINKER_FLAGS_INIT "-static")
# The platform files reset CMAKE_FIND_LIBRARY_SUFFIXES after this file, so ask FindZLIB (CMake >=
# 3.24) for the archive by name; GoogleTest's arm64 package has archives only.
set(ZLIB_USE_STATIC_LIBS ON)
