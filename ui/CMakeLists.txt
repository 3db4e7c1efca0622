# The editor: Dear ImGui panels, the OpenGL viewport and the tools over the
# engine. Only built when GLFW, OpenGL and imgui are found (scripts/setup.sh
# installs them); the engine and headless mode never need them.
file(GLOB SINEW_UI_SOURCES CONFIGURE_DEPENDS *.cpp panels/*.cpp services/*.cpp)
add_library(sinew_ui STATIC ${SINEW_UI_SOURCES})
target_include_directories(sinew_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(sinew_ui PRIVATE GL_GLEXT_PROTOTYPES SINEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sinew_ui PUBLIC sinew_engine PRIVATE PkgConfig::IMGUI glfw OpenGL::GL nlohmann_json::nlohmann_json)
