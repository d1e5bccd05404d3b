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

function(tsb_test name)
  add_executable(${name} ${name}.c ${ARGN})
  target_compile_options(${name} PRIVATE ${TSB_WARNINGS})
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L
    TSB_CLI_PATH="$<TARGET_FILE:tsbrdf_cli>"
    TSB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/src/lib)
  target_link_libraries(${name} PRIVATE tsbrdf_static ${TSB_CMOCKA} m)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
endfunction()

file(GLOB _tsb_tests RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS test_*.c)
foreach(_t IN LISTS _tsb_tests)
  get_filename_component(_n ${_t} NAME_WE)
  tsb_test(${_n})
endforeach()

# The benchmark is a program, not a test: it measures and asserts nothing.

# The public header alone, strict C99: compiling is the test; running it too.
add_executable(header_alone header_alone.c)
set_target_properties(header_alone PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_compile_options(header_alone PRIVATE -std=c99 -pedantic -Wall -Wextra -Werror)
target_link_libraries(header_alone PRIVATE tsbrdf)
add_test(NAME header_alone COMMAND header_alone)
