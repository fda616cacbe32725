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

# The installed shared library: libliranet.so.<version> (SONAME libliranet.so.<major>, set by
# build.rs) stripped of debug info and local symbols, with the libliranet.so.<major> and
# libliranet.so links. LIRANET_SPLIT_DEBUG=ON also installs the debug info beside it
# (libliranet.so.<version>.debug, linked by .gnu_debuglink). The static archive is installed
# with its debug info stripped.
option(LIRANET_SPLIT_DEBUG "Install the shared library's debug info as a separate .debug file" OFF)
find_program(LIRANET_OBJCOPY NAMES objcopy)
if(NOT LIRANET_OBJCOPY)
  message(FATAL_ERROR "objcopy (binutils) is needed to strip the installed library")
endif()
set(LIRANET_SOVERSION ${PROJECT_VERSION_MAJOR})
set(_so_real "libliranet.so.${PROJECT_VERSION}")
set(_so_major "libliranet.so.${LIRANET_SOVERSION}")
set(_strip_cmds COMMAND ${LIRANET_OBJCOPY} --strip-unneeded "${_libdir}/libliranet.so" "${CMAKE_CURRENT_BINARY_DIR}/${_so_real}")
if(LIRANET_SPLIT_DEBUG)
  set(_strip_cmds
    COMMAND ${LIRANET_OBJCOPY} --only-keep-debug "${_libdir}/libliranet.so" "${CMAKE_CURRENT_BINARY_DIR}/${_so_real}.debug"
    ${_strip_cmds}
    COMMAND ${LIRANET_OBJCOPY} --add-gnu-debuglink=${_so_real}.debug "${CMAKE_CURRENT_BINARY_DIR}/${_so_real}")
endif()
add_custom_target(liranet_strip ALL
  ${_strip_cmds}
  COMMAND ${LIRANET_OBJCOPY} --strip-debug "${_libdir}/libliranet.a" "${CMAKE_CURRENT_BINARY_DIR}/libliranet.a"
  COMMAND ${CMAKE_COMMAND} -E create_symlink "${_so_real}" "${CMAKE_CURRENT_BINARY_DIR}/${_so_major}"
  COMMAND ${CMAKE_COMMAND} -E create_symlink "${_so_major}" "${CMAKE_CURRENT_BINARY_DIR}/libliranet.so"
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
  COMMENT "stripping libliranet for installation")
add_dependencies(liranet_strip liranet_cargo)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/${_so_real}" DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/${_so_major}" "${CMAKE_CURRENT_BINARY_DIR}/libliranet.so" DESTINATION "${CMAKE_INSTALL_LIBDIR}")
if(LIRANET_SPLIT_DEBUG)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/${_so_real}.debug" DESTINATION "${CMAKE_INSTALL_LIBDIR}")
endif()
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/libliranet.a" DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(FILES "${LIRANET_ROOT}/include/liranet.h" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
# The config reference and a valgrind suppression file for the library's process-lifetime globals
# (valgrind --suppressions=<prefix>/share/liranet/liranet.supp).
install(FILES "${LIRANET_ROOT}/docs/CONFIG.md" "${LIRANET_ROOT}/docs/RECORDING.md" DESTINATION "${CMAKE_INSTALL_DOCDIR}")
install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/liranet.supp" DESTINATION "${CMAKE_INSTALL_DATADIR}/liranet")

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
