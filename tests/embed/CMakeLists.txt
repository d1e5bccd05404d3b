# A project outside tsbrdf that uses an installed libtsbrdf:
#   cmake -S tests/embed -B build-embed -DCMAKE_PREFIX_PATH=/usr/local
#   cmake --build build-embed
cmake_minimum_required(VERSION 3.16)
project(tsbrdf_consumer LANGUAGES C)
set(CMAKE_C_STANDARD 99)

find_package(tsbrdf CONFIG REQUIRED)

add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE tsbrdf::tsbrdf)

# The same against the static library: its link interface brings
# OpenEXR::OpenEXRCore (and OpenMP) along, found by tsbrdfConfig.cmake.
add_executable(consumer_static consumer.c)
target_link_libraries(consumer_static PRIVATE tsbrdf::tsbrdf_static)
