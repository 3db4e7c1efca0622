file(GLOB SINEW_BENCH_SOURCES CONFIGURE_DEPENDS *.cpp)
if(SINEW_BENCH_SOURCES)
  add_executable(sinew_bench ${SINEW_BENCH_SOURCES})
  target_link_libraries(sinew_bench PRIVATE sinew_engine)
  # the default --robots directory is the source tree's robots/
  target_compile_definitions(sinew_bench PRIVATE SINEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # --only motors plays against the test suite's RoboClaw emulator
  # --only sweep runs the sinew binary
  if(TARGET sinew)
    target_compile_definitions(sinew_bench PRIVATE SINEW_BENCH_SINEW="$<TARGET_FILE:sinew>")
  endif()
  if(TARGET sinew_roboclaw_emulator)
    target_link_libraries(sinew_bench PRIVATE sinew_roboclaw_emulator)
    target_compile_definitions(sinew_bench PRIVATE SINEW_BENCH_HAS_EMULATOR)
  endif()
  if(SINEW_BUILD_TESTS)
    # a smoke run, not a timing test: it only has to build and succeed
    add_test(NAME bench_smoke COMMAND sinew_bench --quick --only beams)
    set_tests_properties(bench_smoke PROPERTIES TIMEOUT 300)
  endif()
endif()
