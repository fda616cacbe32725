# C ABI tests, built as a separate consumer of an installed liranet:
#   cmake -S tests/c -B build/ctest -DCMAKE_PREFIX_PATH=<prefix> [-DLIRANET_SANITIZE=ON]
#   cmake --build build/ctest && ctest --test-dir build/ctest
cmake_minimum_required(VERSION 3.16)
project(liranet_c_tests LANGUAGES C CXX)
enable_testing()

find_package(liranet 0.1 CONFIG REQUIRED)
find_package(Threads REQUIRED)
option(LIRANET_SANITIZE "Build the tests with AddressSanitizer and UBSan" OFF)

set(_warn -Wall -Wextra -Werror -pedantic)
set(_san)
if(LIRANET_SANITIZE)
  set(_san -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
endif()

# The header alone, as C99 and as C++17.
add_executable(header_c99 header_c99.c)
set_target_properties(header_c99 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(header_c99 PRIVATE ${_warn})
target_link_libraries(header_c99 PRIVATE liranet::liranet)
add_executable(header_cxx17 header_cxx17.cpp)
set_target_properties(header_cxx17 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(header_cxx17 PRIVATE ${_warn})
target_link_libraries(header_cxx17 PRIVATE liranet::liranet)
add_test(NAME header_c99 COMMAND header_c99)
add_test(NAME header_cxx17 COMMAND header_cxx17)

add_executable(test_errors test_errors.c)
set_target_properties(test_errors PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_compile_options(test_errors PRIVATE ${_warn} ${_san})
target_link_options(test_errors PRIVATE ${_san})
target_link_libraries(test_errors PRIVATE liranet::liranet m)

add_executable(test_threads test_threads.c)
set_target_properties(test_threads PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(test_threads PRIVATE ${_warn} ${_san})
target_link_options(test_threads PRIVATE ${_san})
target_link_libraries(test_threads PRIVATE liranet::liranet Threads::Threads m)
add_test(NAME threads COMMAND test_threads)

# Degraded operation (issue 11, point 3), the log callback (point 4), corrupt weights (point 9):
# one ctest per case, read from each file's case table.
add_executable(test_degraded test_degraded.c)
set_target_properties(test_degraded PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_compile_options(test_degraded PRIVATE ${_warn} ${_san})
target_link_options(test_degraded PRIVATE ${_san})
target_link_libraries(test_degraded PRIVATE liranet::liranet m)
add_executable(test_log test_log.c)
set_target_properties(test_log PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(test_log PRIVATE ${_warn} ${_san})
target_link_options(test_log PRIVATE ${_san})
target_link_libraries(test_log PRIVATE liranet::liranet Threads::Threads m)
add_executable(test_weights test_weights.c)
set_target_properties(test_weights PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_compile_options(test_weights PRIVATE ${_warn} ${_san})
target_link_options(test_weights PRIVATE ${_san})
target_link_libraries(test_weights PRIVATE liranet::liranet m)
foreach(_t degraded log)
  file(STRINGS test_${_t}.c _cases REGEX "^    \\{\"[a-z0-9_]+\", test_")
  foreach(_line IN LISTS _cases)
    string(REGEX REPLACE "^    \\{\"([a-z0-9_]+)\".*" "\\1" _name "${_line}")
    add_test(NAME "${_t}.${_name}" COMMAND test_${_t} "${_name}")
  endforeach()
endforeach()
file(STRINGS test_weights.c _cases REGEX "^    \\{\"[a-z0-9_]+\", test_[a-z0-9_]+, [01]\\}")
foreach(_line IN LISTS _cases)
  string(REGEX REPLACE "^    \\{\"([a-z0-9_]+)\".*, ([01])\\}.*" "\\1;\\2" _nm "${_line}")
  list(GET _nm 0 _name)
  list(GET _nm 1 _needs)
  if(_needs STREQUAL "0")
    add_test(NAME "weights.${_name}" COMMAND test_weights "${_name}")
  elseif(LIRANET_MODEL)
    # Edits of a real weights file (their checks come before the config comparison, so any
    # liranet model file serves).
    add_test(NAME "weights.${_name}" COMMAND test_weights "${_name}" "${LIRANET_MODEL}")
  endif()
endforeach()

# The installed package's layout: versioned SONAME and links, stripped library, CONFIG.md and
# the valgrind suppressions shipped.
find_program(LIRANET_OBJDUMP NAMES objdump)
if(LIRANET_OBJDUMP)
  get_filename_component(_liranet_prefix "${liranet_INCLUDE_DIR}/.." ABSOLUTE)
  add_test(NAME package.layout COMMAND ${CMAKE_COMMAND} -DPREFIX=${_liranet_prefix} -DVERSION=${liranet_VERSION}
    -DOBJDUMP=${LIRANET_OBJDUMP} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_package.cmake)
endif()

# The plain overtaking scene of issue 9 through the C ABI (scenes written by
# `liranet simulate --scripted …`; scripts/test.sh passes their folder and the shipped model).
add_executable(test_overtake test_overtake.c)
set_target_properties(test_overtake PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_compile_options(test_overtake PRIVATE ${_warn} ${_san})
target_link_options(test_overtake PRIVATE ${_san})
target_link_libraries(test_overtake PRIVATE liranet::liranet m)
set(LIRANET_SCENES "" CACHE PATH "Folder with the scripted scenes overtake-left, overtake-right, empty")
set(LIRANET_MODEL "" CACHE FILEPATH "Weights file the overtaking tests run")
if(LIRANET_SCENES AND LIRANET_MODEL)
  # Script constants (tools/src/sim/scripted.rs): the car starts 20 m ahead of the ego at
  # x = -80 m and drives at 8 m/s, in the inner lane (y = -1.75 m, left of the ego) or the outer
  # one (y = -5.25 m, right of the ego).
  add_test(NAME overtake.left COMMAND test_overtake ${LIRANET_SCENES}/overtake-left ${LIRANET_MODEL} car -80 -1.75 8)
  add_test(NAME overtake.right COMMAND test_overtake ${LIRANET_SCENES}/overtake-right ${LIRANET_MODEL} car -80 -5.25 8)
  add_test(NAME overtake.empty_road COMMAND test_overtake ${LIRANET_SCENES}/empty ${LIRANET_MODEL} empty)
endif()

# The flight recorder (issue 11, points 1 and 2): a scene pushed from several threads, recorded,
# replayed bit for bit by `liranet replay`; and a recording cut at 1000 offsets.
add_executable(test_recording test_recording.c)
set_target_properties(test_recording PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(test_recording PRIVATE ${_warn} ${_san})
target_link_options(test_recording PRIVATE ${_san})
target_link_libraries(test_recording PRIVATE liranet::liranet Threads::Threads m)
set(LIRANET_CLI "" CACHE FILEPATH "The liranet command-line tool (target/release/liranet)")
if(LIRANET_SCENES AND LIRANET_MODEL AND LIRANET_CLI)
  add_test(NAME recording.replay_bit_exact COMMAND test_recording replay ${LIRANET_SCENES}/overtake-left ${LIRANET_MODEL} ${LIRANET_CLI} ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME recording.truncated_1000 COMMAND test_recording truncated ${LIRANET_SCENES}/overtake-left ${LIRANET_MODEL} ${LIRANET_CLI} ${CMAKE_CURRENT_BINARY_DIR})
endif()

# The soak (issue 11, point 7): a real-time stream through the C ABI for minutes to an hour, so
# it is a target only — not built by default, not a ctest. scripts/soak.sh builds and runs it
# (without sanitizers, which would change both memory and latency), with
# -DLIRANET_SOAK_RECORDING=ON when the installed header has liranet_context_start_recording.
option(LIRANET_SOAK_RECORDING "Build the soak with a rotating recording (needs the recording API)" OFF)
add_executable(soak EXCLUDE_FROM_ALL soak.c)
set_target_properties(soak PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(soak PRIVATE ${_warn})
target_link_libraries(soak PRIVATE liranet::liranet Threads::Threads m)
if(LIRANET_SOAK_RECORDING)
  target_compile_definitions(soak PRIVATE SOAK_WITH_RECORDING)
endif()
# The soak's allocation tracer (glibc only: an LD_PRELOAD library over glibc's __libc_* entry
# points), built with the soak.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_library(lr_alloc_trace SHARED EXCLUDE_FROM_ALL alloc_trace.c)
  set_target_properties(lr_alloc_trace PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS ON)
  target_compile_options(lr_alloc_trace PRIVATE -Wall -Wextra -Werror -O2)
  target_link_libraries(lr_alloc_trace PRIVATE ${CMAKE_DL_LIBS} Threads::Threads)
endif()

# One ctest per bad-input case, read from the case table in test_errors.c.
file(STRINGS test_errors.c _cases REGEX "^    \\{\"[a-z0-9_]+\", test_")
foreach(_line IN LISTS _cases)
  string(REGEX REPLACE "^    \\{\"([a-z0-9_]+)\".*" "\\1" _name "${_line}")
  add_test(NAME "errors.${_name}" COMMAND test_errors "${_name}")
endforeach()
list(LENGTH _cases _n)
message(STATUS "liranet C ABI error cases: ${_n}")

if(LIRANET_SANITIZE)
  # LeakSanitizer included: the library must not leak across create/push/inputs/destroy.
  get_property(_all_tests DIRECTORY PROPERTY TESTS)
  set_property(TEST ${_all_tests} PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1")
endif()
