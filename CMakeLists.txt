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
find_package(OpenEXR CONFIG)

# ---------------------------------------------------------------- library
set(TSB_LIB_SOURCES
  src/lib/status.c
  src/lib/angles.c
  src/lib/geometry.c
  src/lib/paper_geometry.c
  src/lib/masking.c
  src/lib/fresnel.c
  src/lib/facets.c
  src/lib/material.c
  src/lib/materials.c
  src/lib/model.c
  src/lib/long_double.c
  src/lib/merl.c
  src/lib/safe_file.c
)

add_library(tsbrdf_objects OBJECT ${TSB_LIB_SOURCES})
set_target_properties(tsbrdf_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(tsbrdf_objects PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/lib)
target_compile_options(tsbrdf_objects PRIVATE ${TSB_WARNINGS})
target_compile_definitions(tsbrdf_objects PRIVATE _POSIX_C_SOURCE=200809L)
if(OpenMP_C_FOUND)
  target_link_libraries(tsbrdf_objects PUBLIC OpenMP::OpenMP_C)
endif()

add_library(tsbrdf SHARED $<TARGET_OBJECTS:tsbrdf_objects>)
add_library(tsbrdf_static STATIC $<TARGET_OBJECTS:tsbrdf_objects>)
set_target_properties(tsbrdf_static PROPERTIES OUTPUT_NAME tsbrdf)
set_target_properties(tsbrdf PROPERTIES VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
foreach(t tsbrdf tsbrdf_static)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PRIVATE m)
  if(OpenMP_C_FOUND)
    target_link_libraries(${t} PRIVATE OpenMP::OpenMP_C)
  endif()
endforeach()
add_library(tsbrdf::tsbrdf ALIAS tsbrdf)
add_library(tsbrdf::tsbrdf_static ALIAS tsbrdf_static)

# ---------------------------------------------------------------- program
file(GLOB TSB_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.c)
add_executable(tsbrdf_cli ${TSB_CLI_SOURCES})
set_target_properties(tsbrdf_cli PROPERTIES OUTPUT_NAME tsbrdf)
target_compile_options(tsbrdf_cli PRIVATE ${TSB_WARNINGS})
target_compile_definitions(tsbrdf_cli PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(tsbrdf_cli PRIVATE tsbrdf_static m)
if(OpenMP_C_FOUND)
  target_link_libraries(tsbrdf_cli PRIVATE OpenMP::OpenMP_C)
endif()

install(TARGETS tsbrdf tsbrdf_static tsbrdf_cli
  EXPORT tsbrdfTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES include/tsbrdf.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# ---------------------------------------------------------------- tests
if(TSB_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
