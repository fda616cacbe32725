# Builds libliranet with cargo and installs it as a CMake package (liranet::liranet,
# liranet::liranet_static) with a version file, plus a pkg-config file.
#
#   cmake -S cmake -B build/liranet -DCMAKE_INSTALL_PREFIX=/opt/liranet
#   cmake --build build/liranet
#   cmake --install build/liranet
#
# Consumers: find_package(liranet CONFIG REQUIRED) and target_link_libraries(app PRIVATE liranet::liranet).
cmake_minimum_required(VERSION 3.16)

get_filename_component(LIRANET_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
file(READ "${LIRANET_ROOT}/Cargo.toml" _cargo_toml)
string(REGEX MATCH "\\[workspace\\.package\\][^[]*version = \"([0-9]+\\.[0-9]+\\.[0-9]+)\"" _m "${_cargo_toml}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "could not read the version from Cargo.toml")
endif()
project(liranet VERSION ${CMAKE_MATCH_1} LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(LIRANET_CARGO "cargo" CACHE STRING "cargo executable")
set(LIRANET_TARGET_DIR "${LIRANET_ROOT}/target" CACHE PATH "cargo target directory")
set(_libdir "${LIRANET_TARGET_DIR}/release")

# One release build of one feature set: the same one `cargo test --release --workspace` uses.
# `--all-targets` matters: it activates the dev-dependencies exactly as the tests do, so cargo
# resolves the same features and reuses the test build instead of compiling burn a second time.
add_custom_target(liranet_cargo ALL
  COMMAND ${LIRANET_CARGO} build --release --workspace --all-targets --target-dir "${LIRANET_TARGET_DIR}"
  WORKING_DIRECTORY "${LIRANET_ROOT}"
  COMMENT "cargo build --release (libliranet)"
  USES_TERMINAL)

# Native libraries the static archive needs (from `rustc --print native-static-libs`).
set(LIRANET_STATIC_DEPS "Threads::Threads;dl;m;rt;util;gcc_s")

install(FILES "${_libdir}/libliranet.so" DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(FILES "${_libdir}/libliranet.a" DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(FILES "${LIRANET_ROOT}/include/liranet.h" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")

configure_package_config_file(
  "${CMAKE_CURRENT_SOURCE_DIR}/liranetConfig.cmake.in"
  "${CMAKE_CURRENT_BINARY_DIR}/liranetConfig.cmake"
  INSTALL_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/liranet"
  PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file(
  "${CMAKE_CURRENT_BINARY_DIR}/liranetConfigVersion.cmake"
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)
install(FILES
  "${CMAKE_CURRENT_BINARY_DIR}/liranetConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/liranetConfigVersion.cmake"
  DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/liranet")

configure_file("${CMAKE_CURRENT_SOURCE_DIR}/liranet.pc.in" "${CMAKE_CURRENT_BINARY_DIR}/liranet.pc" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/liranet.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
