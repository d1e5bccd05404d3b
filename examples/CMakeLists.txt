# The examples are programs a user reads; each is built, and run by a test
# where its output can be checked.
add_executable(render_loop render_loop.c)
target_compile_options(render_loop PRIVATE ${TSB_WARNINGS})
target_link_libraries(render_loop PRIVATE tsbrdf_static m)
if(TSB_TESTS)
  add_test(NAME example_render_loop
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_render_loop.sh $<TARGET_FILE:render_loop>)
endif()
