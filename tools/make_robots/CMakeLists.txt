# Generates the shipped robots (assets/meshes/*, robots/*.json) from their
# design below; rerun after changing the design: sinew-make-robots <repo root>
add_executable(sinew-make-robots main.cpp)
target_link_libraries(sinew-make-robots PRIVATE sinew_engine)
