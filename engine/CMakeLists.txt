# The engine: one static library per module so each can be built and tested on
# its own. Nothing here links GL, GLFW or ImGui.

file(GLOB SINEW_COMMON_SOURCES CONFIGURE_DEPENDS common/*.cpp)
add_library(sinew_common STATIC ${SINEW_COMMON_SOURCES})
target_include_directories(sinew_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sinew_common PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

file(GLOB SINEW_MESH_SOURCES CONFIGURE_DEPENDS mesh/*.cpp)
add_library(sinew_mesh STATIC ${SINEW_MESH_SOURCES})
target_link_libraries(sinew_mesh PUBLIC sinew_common PRIVATE assimp::assimp sinew::tetgen)
# CGAL (the alpha wrap) is in one translation unit, mesh/wrap.cpp: its headers take about a
# minute to compile, and GCC needs -frounding-math for CGAL's interval arithmetic there
target_link_libraries(sinew_mesh PRIVATE sinew::cgal)
set_source_files_properties(mesh/wrap.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-frounding-math>")

file(GLOB SINEW_SPEC_SOURCES CONFIGURE_DEPENDS spec/*.cpp)
add_library(sinew_spec STATIC ${SINEW_SPEC_SOURCES})
target_link_libraries(sinew_spec PUBLIC sinew_common nlohmann_json::nlohmann_json)

# the simulation and optimization modules, one target each, linked in the order data
# flows (scripts/check_includes.sh fails CI on an include that runs backwards)
file(GLOB SINEW_MODEL_SOURCES CONFIGURE_DEPENDS model/*.cpp)
add_library(sinew_model STATIC ${SINEW_MODEL_SOURCES})
target_link_libraries(sinew_model PUBLIC sinew_common sinew_mesh sinew_spec)

file(GLOB SINEW_ENERGY_SOURCES CONFIGURE_DEPENDS energy/*.cpp)
add_library(sinew_energy STATIC ${SINEW_ENERGY_SOURCES})
target_link_libraries(sinew_energy PUBLIC sinew_model)

file(GLOB SINEW_SIM_SOURCES CONFIGURE_DEPENDS sim/*.cpp)
add_library(sinew_sim STATIC ${SINEW_SIM_SOURCES})
target_link_libraries(sinew_sim PUBLIC sinew_energy sinew::cholmod Threads::Threads)

file(GLOB SINEW_CONTROL_SOURCES CONFIGURE_DEPENDS control/*.cpp)
add_library(sinew_control STATIC ${SINEW_CONTROL_SOURCES})
target_link_libraries(sinew_control PUBLIC sinew_energy)

file(GLOB SINEW_DIFF_SOURCES CONFIGURE_DEPENDS diff/*.cpp)
add_library(sinew_diff STATIC ${SINEW_DIFF_SOURCES})
target_link_libraries(sinew_diff PUBLIC sinew_sim sinew_control)

file(GLOB SINEW_OPT_SOURCES CONFIGURE_DEPENDS opt/*.cpp)
add_library(sinew_opt STATIC ${SINEW_OPT_SOURCES})
target_link_libraries(sinew_opt PUBLIC sinew_diff)

# everything from the model to the optimizer, for targets that use all of it
add_library(sinew_physics INTERFACE)
target_link_libraries(sinew_physics INTERFACE sinew_opt sinew_diff sinew_control sinew_sim sinew_energy sinew_model)

# calibration: markers, tracking files, the parameter fit (parameter sensitivities of whole rollouts)
file(GLOB SINEW_CALIB_SOURCES CONFIGURE_DEPENDS calib/*.cpp)
add_library(sinew_calib STATIC ${SINEW_CALIB_SOURCES})
target_link_libraries(sinew_calib PUBLIC sinew_diff PRIVATE nlohmann_json::nlohmann_json)

# file formats shared by the command line and the editor (controls, trajectories, ParaView animations)
file(GLOB SINEW_IO_SOURCES CONFIGURE_DEPENDS io/*.cpp)
add_library(sinew_io STATIC ${SINEW_IO_SOURCES})
target_link_libraries(sinew_io PUBLIC sinew_opt PRIVATE nlohmann_json::nlohmann_json)

# background jobs the editor runs (optimization): requests in, immutable snapshots out
file(GLOB SINEW_JOB_SOURCES CONFIGURE_DEPENDS job/*.cpp)
add_library(sinew_job STATIC ${SINEW_JOB_SOURCES})
target_link_libraries(sinew_job PUBLIC sinew_io sinew_calib)

# sweeps: sweep files, designs, the sweep folder, tasks as local processes or a Slurm job array, the table
file(GLOB SINEW_SWEEP_SOURCES CONFIGURE_DEPENDS sweep/*.cpp)
add_library(sinew_sweep STATIC ${SINEW_SWEEP_SOURCES})
target_link_libraries(sinew_sweep PUBLIC sinew_job sinew_io sinew_spec nlohmann_json::nlohmann_json)

# motors: serial port, RoboClaw packet serial, contraction -> encoder mapping,
# playback and the session the editor drives (reads result files through io)
file(GLOB SINEW_MOTORS_SOURCES CONFIGURE_DEPENDS motors/*.cpp)
add_library(sinew_motors STATIC ${SINEW_MOTORS_SOURCES})
target_link_libraries(sinew_motors PUBLIC sinew_common sinew_spec sinew_io Threads::Threads PRIVATE nlohmann_json::nlohmann_json)

add_library(sinew_engine INTERFACE)
target_link_libraries(sinew_engine INTERFACE sinew_sweep sinew_job sinew_calib sinew_motors sinew_io sinew_physics sinew_mesh sinew_spec sinew_common)
