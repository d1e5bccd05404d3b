# One cmocka program per library module, plus the program's own tests.
# cmocka 1.1.5 ships no imported target: use pkg-config, else its variables.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(CMOCKA QUIET IMPORTED_TARGET cmocka)
endif()
if(TARGET PkgConfig::CMOCKA)
  set(TSB_CMOCKA PkgConfig::CMOCKA)
else()
  find_package(cmocka CONFIG REQUIRED)
  include_directories(${CMOCKA_INCLUDE_DIR})
  set(TSB_CMOCKA ${CMOCKA_LIBRARIES})
endif()

# Under TSB_SANITIZE every test (and the program it runs, which inherits
# the environment) stops at the first report, with a stack trace and exit
# status 99, which no CLI test accepts; leaks are reports too (there are no
# suppressions: libgomp and OpenEXR report none).
set(TSB_TEST_ENV "CMOCKA_MESSAGE_OUTPUT=stdout")
if(TSB_SANITIZE)
  list(APPEND TSB_TEST_ENV
    "ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:exitcode=99"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:exitcode=99")
endif()

# tests/core, tests/io and tests/tool mirror the layers of src/; the
# helpers they share stay in tests/.
function(tsb_test name src)
  add_executable(${name} ${src} ${ARGN})
  target_compile_options(${name} PRIVATE ${TSB_WARNINGS})
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L
    TSB_CLI_PATH="$<TARGET_FILE:tsbrdf_cli>"
    TSB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TSB_HAVE_OPENMP=$<BOOL:${OpenMP_C_FOUND}>)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # OpenEXRCore too: the EXR tests write and read files of their own with
  # OpenEXR's C API (its imported target makes its headers system headers).
  target_link_libraries(${name} PRIVATE tsbrdf_internal OpenEXR::OpenEXRCore
    ${TSB_CMOCKA} m)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${TSB_TEST_ENV}")
endfunction()

file(GLOB _tsb_tests RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
  test_*.c core/test_*.c io/test_*.c tool/test_*.c)
foreach(_t IN LISTS _tsb_tests)
  get_filename_component(_n ${_t} NAME_WE)
  tsb_test(${_n} ${_t})
endforeach()

# test_sample runs its 360 chi-square cases of 10^6 samples on OpenMP
# threads (seeded per case: the same results for any thread count); the
# library it tests stays without OpenMP's compile flags.
if(OpenMP_C_FOUND)
  target_link_libraries(test_sample PRIVATE OpenMP::OpenMP_C)
endif()

# The fuzz targets' functions, run on the seed corpus and on every crash the
# fuzzers found (tests/fuzz/regressions), in every build.
target_sources(test_fuzz_regressions PRIVATE fuzz/fuzz_merl_read.c
  fuzz/fuzz_info.c fuzz/fuzz_numbers.c fuzz/fuzz_file.c
  ${PROJECT_SOURCE_DIR}/src/tool/numbers.c ${PROJECT_SOURCE_DIR}/src/tool/diag.c)
target_compile_definitions(test_fuzz_regressions PRIVATE TSB_FUZZ_NO_ENTRY)
target_include_directories(test_fuzz_regressions PRIVATE
  ${PROJECT_SOURCE_DIR}/src/tool)
if(TSB_FUZZ)
  add_subdirectory(fuzz)
endif()

# The benchmark is a program, not a test: it measures and asserts nothing.
# lobes_engine times the EXR lobes' evaluation alone, for
# tests/bench/lobes_speed.sh.
add_executable(lobes_engine bench/lobes_engine.c)
target_compile_options(lobes_engine PRIVATE ${TSB_WARNINGS})
target_compile_definitions(lobes_engine PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(lobes_engine PRIVATE tsbrdf_internal m)
if(OpenMP_C_FOUND)
  target_link_libraries(lobes_engine PRIVATE OpenMP::OpenMP_C)
endif()

# The public header alone, strict C99: compiling is the test; running it too.
add_executable(header_alone header_alone.c)
set_target_properties(header_alone PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_compile_options(header_alone PRIVATE -std=c99 -pedantic -Wall -Wextra -Werror)
target_link_libraries(header_alone PRIVATE tsbrdf)
add_test(NAME header_alone COMMAND header_alone)
set_tests_properties(header_alone PROPERTIES ENVIRONMENT "${TSB_TEST_ENV}")

# Install this build into a temporary prefix and build tests/embed/consumer.c
# against it with pkg-config and with find_package; each must print what the
# installed `tsbrdf eval` prints (tests/embed/run.sh).
set(_tsb_pkg_config pkg-config)
if(PKG_CONFIG_EXECUTABLE)
  set(_tsb_pkg_config ${PKG_CONFIG_EXECUTABLE})
endif()
add_test(NAME install_embed
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/embed/run.sh ${PROJECT_BINARY_DIR}
    ${CMAKE_C_COMPILER} ${_tsb_pkg_config} ${CMAKE_COMMAND} $<CONFIG>)
set_tests_properties(install_embed PROPERTIES TIMEOUT 120)

# A libtsbrdf.a built with the sanitizers links only into programs built
# with the same -fsanitize flags, which install_embed's consumers are not:
# that test runs in the other builds.
if(TSB_SANITIZE AND TEST install_embed)
  set_tests_properties(install_embed PROPERTIES DISABLED TRUE)
endif()

# The shared library exports the API and nothing else.
add_test(NAME api_exports COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/api_exports.sh
  $<TARGET_FILE:tsbrdf> ${PROJECT_SOURCE_DIR}/include/tsbrdf.h)

# The program's outputs, byte for byte, against checksums of an earlier
# build (tests/tool/same_outputs.sh says which and when to renew them).
add_test(NAME same_outputs COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tool/same_outputs.sh
  $<TARGET_FILE:tsbrdf_cli> ${CMAKE_CURRENT_SOURCE_DIR}/tool/same_outputs.sums)
set_tests_properties(same_outputs PROPERTIES TIMEOUT 300)

# RGL .bsdf files in Mitsuba 3 (tests/io/rgl_mitsuba.py): rgl_bake writes
# the files and the analytic values; the script installs mitsuba into a
# venv under the build tree (kept for the next run) and reports SKIPPED
# (77) where it cannot.
add_executable(rgl_bake io/rgl_bake.c)
target_compile_options(rgl_bake PRIVATE ${TSB_WARNINGS})
target_compile_definitions(rgl_bake PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(rgl_bake PRIVATE tsbrdf_internal m)
if(OpenMP_C_FOUND)
  target_link_libraries(rgl_bake PRIVATE OpenMP::OpenMP_C)
endif()
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME rgl_mitsuba
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/io/rgl_mitsuba.py
      $<TARGET_FILE:rgl_bake> ${PROJECT_BINARY_DIR})
  set_tests_properties(rgl_mitsuba PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
    ENVIRONMENT "${TSB_TEST_ENV}")
endif()

# batch_speed: tsb_eval, tsb_eval_n and tsb_sample_dir per second on one
# thread (a program, not a test; docs/performance.md).
add_executable(batch_speed bench/batch_speed.c)
target_compile_options(batch_speed PRIVATE ${TSB_WARNINGS})
target_compile_definitions(batch_speed PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(batch_speed PRIVATE tsbrdf_internal m)

# prototype_speed: tsb_eval_n and tsb_eval_soa beside issue 12's prototype,
# re-made (a program, not a test; docs/performance.md). Its prototype is
# vectorized with glibc's libmvec, which glibc declares under -ffast-math:
# this file alone is built so, and only where libmvec is found.
find_library(TSB_LIBMVEC mvec)
if(TSB_LIBMVEC AND CMAKE_C_COMPILER_ID STREQUAL "GNU")
  add_executable(prototype_speed bench/prototype_speed.c)
  target_compile_options(prototype_speed PRIVATE ${TSB_WARNINGS} -ffast-math -fopenmp-simd)
  target_compile_definitions(prototype_speed PRIVATE _POSIX_C_SOURCE=200809L)
  target_include_directories(prototype_speed PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(prototype_speed PRIVATE tsbrdf ${TSB_LIBMVEC} m)
endif()

# ab_speed: two builds of the library side by side in one process, by
# dlopen (a program, not a test; docs/performance.md). The test runs it on
# a few pairs with this build as both A and B, so that it keeps working.
add_executable(ab_speed bench/ab_speed.c)
target_compile_options(ab_speed PRIVATE ${TSB_WARNINGS})
target_compile_definitions(ab_speed PRIVATE _POSIX_C_SOURCE=200809L)
target_include_directories(ab_speed PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(ab_speed PRIVATE ${CMAKE_DL_LIBS} m)
add_test(NAME ab_speed_runs
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/bench/ab_speed_check.sh
    $<TARGET_FILE:ab_speed> $<TARGET_FILE:tsbrdf>)
