# A separate consumer project: builds the demos against an installed liranet.
#   cmake -S examples_c -B build/examples -DCMAKE_PREFIX_PATH=/opt/liranet
cmake_minimum_required(VERSION 3.16)
project(liranet_examples LANGUAGES C CXX)

find_package(liranet 0.1 CONFIG REQUIRED)
find_package(Eigen3 3.3 CONFIG REQUIRED)

add_executable(demo_c demo.c)
set_target_properties(demo_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_compile_options(demo_c PRIVATE -Wall -Wextra -Werror -pedantic)
target_link_libraries(demo_c PRIVATE liranet::liranet m)

add_executable(demo_eigen demo_eigen.cpp)
set_target_properties(demo_eigen PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_compile_options(demo_eigen PRIVATE -Wall -Wextra -Werror -pedantic)
target_link_libraries(demo_eigen PRIVATE liranet::liranet Eigen3::Eigen)

# The same C demo linked statically, to prove the static target's link interface is complete.
add_executable(demo_c_static demo.c)
set_target_properties(demo_c_static PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_link_libraries(demo_c_static PRIVATE liranet::liranet_static m)

