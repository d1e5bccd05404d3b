# libFuzzer targets (TSB_FUZZ, clang): each reader under test is linked with
# the fuzzer's main; the library itself is built with coverage and the
# sanitizers by the top-level CMakeLists.txt. tests/fuzz/run.sh builds and
# runs them. The same target functions also run, without libFuzzer, in the
# normal suite (tests/test_fuzz_regressions.c).
function(tsb_fuzz name)
  add_executable(${name} ${name}.c fuzz_file.c ${ARGN})
  target_compile_options(${name} PRIVATE ${TSB_WARNINGS} -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src/tool)
  target_link_libraries(${name} PRIVATE tsbrdf_internal m)
endfunction()

tsb_fuzz(fuzz_merl_read)
tsb_fuzz(fuzz_info)
tsb_fuzz(fuzz_numbers ${PROJECT_SOURCE_DIR}/src/tool/numbers.c
  ${PROJECT_SOURCE_DIR}/src/tool/diag.c)

# Makes the EXR seeds of corpus/info (see exr_seeds.c).
add_executable(exr_seeds exr_seeds.c)
target_compile_options(exr_seeds PRIVATE ${TSB_WARNINGS})
target_link_libraries(exr_seeds PRIVATE OpenEXR::OpenEXRCore)
