# Vehicle computer: 64-bit Arm Linux (Debian's gcc-aarch64-linux-gnu cross toolchain).
# Tests run on the build host through qemu-user with the cross sysroot.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(RDV_TRIPLE aarch64-linux-gnu)
set(CMAKE_C_COMPILER   ${RDV_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${RDV_TRIPLE}-g++)

set(RDV_SYSROOT /usr/${RDV_TRIPLE})
set(CMAKE_FIND_ROOT_PATH ${RDV_SYSROOT} /usr/lib/${RDV_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# CTest runs every test binary through qemu with the cross sysroot.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64;-L;${RDV_SYSROOT})

# Debian's multiarch arm64 CppUTest (libcpputest-dev:arm64) ships its .pc here.
set(RDV_PKG_CONFIG_LIBDIR /usr/lib/${RDV_TRIPLE}/pkgconfig)
