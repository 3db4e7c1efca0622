find_package(GTest REQUIRED)
include(GoogleTest)

# one executable per engine module; each test file mirrors a source file
function(sinew_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SINEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

file(GLOB MESH_TESTS CONFIGURE_DEPENDS engine/mesh/*.cpp)
if(MESH_TESTS)
  sinew_test(test_mesh SOURCES ${MESH_TESTS} LIBS sinew_mesh)
endif()
file(GLOB SPEC_TESTS CONFIGURE_DEPENDS engine/spec/*.cpp engine/common/*.cpp)
if(SPEC_TESTS)
  sinew_test(test_spec SOURCES ${SPEC_TESTS} LIBS sinew_spec)
endif()
file(GLOB PHYSICS_TESTS CONFIGURE_DEPENDS engine/model/*.cpp engine/energy/*.cpp engine/sim/*.cpp engine/diff/*.cpp engine/robots/*.cpp engine/control/*.cpp engine/opt/*.cpp engine/job/*.cpp)
if(PHYSICS_TESTS)
  sinew_test(test_physics SOURCES ${PHYSICS_TESTS} LIBS sinew_engine)
endif()
# calibration: tracking files, parameter sensitivities of rollouts, the fit on synthetic data
file(GLOB CALIB_TESTS CONFIGURE_DEPENDS engine/calib/*.cpp)
if(CALIB_TESTS)
  sinew_test(test_calib SOURCES ${CALIB_TESTS} LIBS sinew_engine)
endif()
file(GLOB IO_TESTS CONFIGURE_DEPENDS engine/io/*.cpp)
if(IO_TESTS)
  sinew_test(test_io SOURCES ${IO_TESTS} LIBS sinew_engine nlohmann_json::nlohmann_json)
endif()

# sweeps: sweep files, the folder, the supervisor and the local pool with stand-in processes
file(GLOB SWEEP_TESTS CONFIGURE_DEPENDS engine/sweep/*.cpp)
if(SWEEP_TESTS)
  add_executable(sweep_test_supervisor engine/sweep/tools/supervisor_main.cpp)
  target_link_libraries(sweep_test_supervisor PRIVATE sinew_sweep)
  sinew_test(test_sweep SOURCES ${SWEEP_TESTS} LIBS sinew_sweep)
  add_dependencies(test_sweep sweep_test_supervisor)
  target_compile_definitions(test_sweep PRIVATE SWEEP_TEST_SUPERVISOR="$<TARGET_FILE:sweep_test_supervisor>")
endif()

# a RoboClaw emulated on a pseudo-terminal (test_motors, test_cli and sinew_bench --only motors)
add_library(sinew_roboclaw_emulator STATIC engine/motors/emulator/roboclaw_emulator.cpp)
target_include_directories(sinew_roboclaw_emulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/engine/motors)
target_link_libraries(sinew_roboclaw_emulator PUBLIC sinew_motors Threads::Threads util)

# the command line: runs the built sinew binary
file(GLOB CLI_TESTS CONFIGURE_DEPENDS app/*.cpp)
if(CLI_TESTS AND TARGET sinew)
  sinew_test(test_cli SOURCES ${CLI_TESTS} LIBS sinew_engine sinew_roboclaw_emulator nlohmann_json::nlohmann_json)
  add_dependencies(test_cli sinew)
  target_compile_definitions(test_cli PRIVATE SINEW_BINARY="$<TARGET_FILE:sinew>")
endif()

file(GLOB MOTOR_TESTS CONFIGURE_DEPENDS engine/motors/*.cpp)
if(MOTOR_TESTS)
  sinew_test(test_motors SOURCES ${MOTOR_TESTS} LIBS sinew_motors sinew_roboclaw_emulator)
endif()

# the editor: a GUI test that drives the real editor under Xvfb with xdotool, and a
# self-test that opens and closes every panel (both need a display, made by Xvfb)
if(TARGET sinew_ui)
  # the document model of the editor needs no display
  sinew_test(test_ui_document SOURCES ui/document_test.cpp ui/concurrent_edit_test.cpp ui/renderer_test.cpp ui/editor_state_test.cpp ui/viewport_test.cpp
             ui/number_entry_test.cpp ui/panel_layout_test.cpp
             ui/services_test.cpp ui/settings_test.cpp
             LIBS sinew_ui)
endif()
if(TARGET sinew_ui AND TARGET sinew)
  add_executable(test_ui ui/editor_gui_test.cpp)
  target_link_libraries(test_ui PRIVATE sinew_engine nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_ui PRIVATE SINEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SINEW_BINARY="$<TARGET_FILE:sinew>"
                                             SINEW_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(test_ui sinew)
  # one ctest entry a scenario (editor_gui.<Scenario>), each with its own time limit. A
  # scenario's waits fail when the editor stops making progress (editor_gui_test.cpp wait_for),
  # so this limit is only the backstop for a hang: RouteACableDrawAPathOptimizeAndSave took
  # 110 s in CI and 759 s beside a second CI run (load 6-8, 2026-12-22)
  set(gui_timeout 1800)
  set(gui_environment "SINEW_GUI_TEST=1")
  if(SINEW_SANITIZE)
    # the GUI scenarios wait on rollouts (gait discovery, Gauss-Newton) that run about
    # 4-6x slower under ASan + UBSan: their waits and the test's time limit stretch with them
    # (the four scenarios took 1,870 s under the sanitizers on 2 cores, 312 s in Release)
    target_compile_definitions(test_ui PRIVATE SINEW_TEST_TIME_SCALE=6)
    set(gui_timeout 3600)
    # Mesa's driver (swrast_dri.so, dlopened and closed again by libGL) leaks 112 bytes
    # that LeakSanitizer can only attribute to an "unknown module" once it is unloaded,
    # so no suppression can name it: the processes that load a GL driver run without
    # leak checking (every memory-error check stays on; the editor's own code is
    # leak-checked in test_ui_document)
    set(gui_environment "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  gtest_discover_tests(test_ui TEST_PREFIX "editor_gui." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT ${gui_timeout} LABELS gui RUN_SERIAL TRUE ENVIRONMENT "${gui_environment}")
  add_test(NAME editor_self_test
           COMMAND xvfb-run -a -s "-screen 0 1280x800x24" $<TARGET_FILE:sinew> --self-test
                   --config-dir ${CMAKE_CURRENT_BINARY_DIR}/self_test_config ${PROJECT_SOURCE_DIR}/robots/puppy.json)
  set_tests_properties(editor_self_test PROPERTIES TIMEOUT 120 LABELS gui PASS_REGULAR_EXPRESSION "self-test: passed")
  if(SINEW_SANITIZE)
    set_tests_properties(editor_self_test PROPERTIES ENVIRONMENT "${gui_environment}")
  endif()
endif()
