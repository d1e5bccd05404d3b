cmake_minimum_required(VERSION 3.16)

# The version lives in include/tsbrdf.h; read it from there.
file(STRINGS include/tsbrdf.h _tsb_ver REGEX "^#define TSB_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(_l IN LISTS _tsb_ver)
  if(_l MATCHES "TSB_VERSION_(MAJOR|MINOR|PATCH) ([0-9]+)")
    set(TSB_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
  endif()
endforeach()

project(tsbrdf VERSION ${TSB_MAJOR}.${TSB_MINOR}.${TSB_PATCH} LANGUAGES C)

option(TSB_WERROR "Treat warnings as errors" OFF)
option(TSB_TESTS "Build the test suite" ON)
option(TSB_OPENMP "Use OpenMP when the compiler has it" ON)
option(TSB_SANITIZE "Build everything with AddressSanitizer and UBSan" OFF)
option(TSB_FUZZ "Build the libFuzzer targets (clang; implies TSB_SANITIZE)" OFF)
option(TSB_EXAMPLES "Build the examples (examples/)" ON)

# Sanitizers apply to every target (library, program, tests), so they are
# set before any target is made. Any report stops the program: a test that
# triggers one fails. TSB_FUZZ also instruments the library for libFuzzer's
# coverage; tests/fuzz links the fuzzer's main.
if(TSB_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TSB_FUZZ needs clang (libFuzzer): -DCMAKE_C_COMPILER=clang")
  endif()
  set(TSB_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(TSB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

set(TSB_WARNINGS -Wall -Wextra -pedantic)
if(TSB_WERROR)
  list(APPEND TSB_WARNINGS -Werror)
endif()

include(GNUInstallDirs)

if(TSB_OPENMP)
  find_package(OpenMP COMPONENTS C)
endif()
# OpenEXR's C API (OpenEXRCore) writes the lobe images and reads any EXR.
find_package(OpenEXR CONFIG REQUIRED)

# ---------------------------------------------------------------- library
# Three layers (docs/architecture.md): src/core, the model alone (no I/O, no
# OpenEXR, no OpenMP); src/io, the files; src/tool, the program.
set(TSB_CORE_SOURCES
  src/core/status.c
  src/core/angles.c
  src/core/pair.c
  src/core/facets.c
  src/core/fresnel.c
  src/core/fresnel_table.c
  src/core/masking.c
  src/core/model.c
  src/core/material.c
  src/core/presets.c
  src/core/albedo.c
  src/core/sample.c
  src/core/batch.c
)
# The paper's path compiled a second time in long double (src/core/real.h),
# with the reference evaluation that uses it: checking aids, internal.
set(TSB_CORE_LD_SOURCES
  src/core/angles.c
  src/core/pair.c
  src/core/facets.c
  src/core/fresnel.c
  src/core/masking.c
  src/core/reference.c
)
set(TSB_IO_SOURCES
  src/io/atomic_file.c
  src/io/input.c
  src/io/numbers.c
  src/io/work.c
  src/io/merl.c
  src/io/rgl_bsdf.c
  src/io/exr_pixels.c
  src/io/exr_lobes.c
)
# The file inspector behind `tsbrdf info`: the program's, not the library's.
set(TSB_INSPECT_SOURCES src/io/inspect.c)

# Every object is built with hidden visibility: the shared library exports
# the functions tsbrdf.h marks TSB_API and nothing else (tests/api_exports.sh).
function(tsb_objects name)
  add_library(${name} OBJECT ${ARGN})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON
    C_VISIBILITY_PRESET hidden)
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/core ${CMAKE_CURRENT_SOURCE_DIR}/src/io)
  target_compile_options(${name} PRIVATE ${TSB_WARNINGS})
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L)
endfunction()
tsb_objects(tsbrdf_core ${TSB_CORE_SOURCES})
# The batch evaluator's loops are for the vectorizer: OpenMP's simd
# directives alone (no threads: src/core has no OpenMP runtime; alpha and
# exp are inline polynomials, no libmvec), no errno or FP-trap side
# effects to keep the loops scalar (they only let sqrt be an instruction
# and selects replace branches), and a * b + c fused where the processor
# has FMA (its kernel forms for AVX2 and AVX-512 do: one rounding fewer,
# inside the fast path's error bound).
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/core/batch.c PROPERTIES
    COMPILE_OPTIONS "-fopenmp-simd;-fno-math-errno;-fno-trapping-math;-ffp-contract=fast"
    COMPILE_DEFINITIONS TSB_OPENMP_SIMD=1)
endif()
tsb_objects(tsbrdf_core_ld ${TSB_CORE_LD_SOURCES})
target_compile_definitions(tsbrdf_core_ld PRIVATE TSB_REAL_LD=1)
tsb_objects(tsbrdf_io ${TSB_IO_SOURCES})
tsb_objects(tsbrdf_inspect ${TSB_INSPECT_SOURCES})
if(OpenMP_C_FOUND)
  target_link_libraries(tsbrdf_io PUBLIC OpenMP::OpenMP_C)
endif()
# The imported target marks OpenEXR's headers as system headers (they use
# C11 anonymous unions, which -pedantic would flag in our C99).
target_link_libraries(tsbrdf_io PRIVATE OpenEXR::OpenEXRCore)
target_link_libraries(tsbrdf_inspect PRIVATE OpenEXR::OpenEXRCore)

set(TSB_PUBLIC_OBJECTS $<TARGET_OBJECTS:tsbrdf_core> $<TARGET_OBJECTS:tsbrdf_io>)
add_library(tsbrdf SHARED ${TSB_PUBLIC_OBJECTS})
add_library(tsbrdf_static STATIC ${TSB_PUBLIC_OBJECTS})
set_target_properties(tsbrdf_static PROPERTIES OUTPUT_NAME tsbrdf)
# Before 1.0 a minor version may change the ABI (0.2.0 made tsb_model
# larger), so the soname carries it: libtsbrdf.so.0.2.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(TSB_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(TSB_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
set_target_properties(tsbrdf PROPERTIES VERSION ${PROJECT_VERSION}
  SOVERSION ${TSB_SOVERSION}
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/tsbrdf.map)
target_link_options(tsbrdf PRIVATE
  "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/tsbrdf.map")
# The internal library: the public objects, the long double reference and
# the inspector, with the internal headers (src/core, src/io). The program
# and the tests link it; it is never installed.
add_library(tsbrdf_internal STATIC ${TSB_PUBLIC_OBJECTS}
  $<TARGET_OBJECTS:tsbrdf_core_ld> $<TARGET_OBJECTS:tsbrdf_inspect>)
target_include_directories(tsbrdf_internal PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src/core ${CMAKE_CURRENT_SOURCE_DIR}/src/io)
foreach(t tsbrdf tsbrdf_static tsbrdf_internal)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PRIVATE OpenEXR::OpenEXRCore m)
  if(OpenMP_C_FOUND)
    target_link_libraries(${t} PRIVATE OpenMP::OpenMP_C)
  endif()
endforeach()
add_library(tsbrdf::tsbrdf ALIAS tsbrdf)
add_library(tsbrdf::tsbrdf_static ALIAS tsbrdf_static)

# ---------------------------------------------------------------- program
file(GLOB_RECURSE TSB_TOOL_SOURCES CONFIGURE_DEPENDS src/tool/*.c)
add_executable(tsbrdf_cli ${TSB_TOOL_SOURCES})
set_target_properties(tsbrdf_cli PROPERTIES OUTPUT_NAME tsbrdf)
target_include_directories(tsbrdf_cli PRIVATE src/tool src/tool/bench src/tool/plot)
target_compile_options(tsbrdf_cli PRIVATE ${TSB_WARNINGS})
target_compile_definitions(tsbrdf_cli PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(tsbrdf_cli PRIVATE tsbrdf_internal m)
if(OpenMP_C_FOUND)
  target_link_libraries(tsbrdf_cli PRIVATE OpenMP::OpenMP_C)
endif()

# ---------------------------------------------------------------- install
# Everything lands relative to the prefix, so `cmake --install build
# --prefix DIR` works for any DIR. The program links the static library, so
# it needs no rpath to find libtsbrdf.
install(TARGETS tsbrdf tsbrdf_static
  EXPORT tsbrdfTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS tsbrdf_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/tsbrdf.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(_sec 1 3)
  file(GLOB _tsb_man CONFIGURE_DEPENDS man/*.${_sec})
  if(_tsb_man)
    install(FILES ${_tsb_man} DESTINATION ${CMAKE_INSTALL_MANDIR}/man${_sec})
  endif()
endforeach()

# pkg-config: the prefix is found from the .pc file's own place, so the
# installed tree can be moved. Static linking (--static) adds libm, OpenMP
# and, through Requires.private, OpenEXR (Debian's module name; its libs
# include OpenEXRCore).
file(RELATIVE_PATH _tsb_pc_up "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" _tsb_pc_up "${_tsb_pc_up}")
set(TSB_PC_PREFIX "\${pcfiledir}/${_tsb_pc_up}")
foreach(_d LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${_d}}")
    set(TSB_PC_${_d} "${CMAKE_INSTALL_${_d}}")
  else()
    set(TSB_PC_${_d} "\${prefix}/${CMAKE_INSTALL_${_d}}")
  endif()
endforeach()
set(TSB_PC_LIBS_PRIVATE "-lm")
if(OpenMP_C_FOUND)
  string(APPEND TSB_PC_LIBS_PRIVATE " ${OpenMP_C_FLAGS}")
endif()
configure_file(src/tsbrdf.pc.in tsbrdf.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tsbrdf.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# CMake package: find_package(tsbrdf) gives tsbrdf::tsbrdf (shared) and
# tsbrdf::tsbrdf_static.
include(CMakePackageConfigHelpers)
set(TSB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tsbrdf)
set(TSB_HAVE_OPENMP 0)
if(OpenMP_C_FOUND)
  set(TSB_HAVE_OPENMP 1)
endif()
install(EXPORT tsbrdfTargets NAMESPACE tsbrdf:: DESTINATION ${TSB_CMAKE_DIR})
configure_package_config_file(src/cmake/tsbrdfConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tsbrdfConfig.cmake
  INSTALL_DESTINATION ${TSB_CMAKE_DIR})
# as the soname: before 1.0 a package of another minor version does not do
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(TSB_COMPATIBILITY SameMinorVersion)
else()
  set(TSB_COMPATIBILITY SameMajorVersion)
endif()
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/tsbrdfConfigVersion.cmake
  COMPATIBILITY ${TSB_COMPATIBILITY})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tsbrdfConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/tsbrdfConfigVersion.cmake
  DESTINATION ${TSB_CMAKE_DIR})

# ---------------------------------------------------------------- tests
if(TSB_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TSB_EXAMPLES)
  add_subdirectory(examples)
endif()
