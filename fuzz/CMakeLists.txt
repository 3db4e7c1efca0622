# libFuzzer targets (clang only; configured by -DSINEW_FUZZ=ON, see fuzz/run.sh).
# The engine libraries they need are built with the same sanitizers and coverage.
function(sinew_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

sinew_fuzzer(fuzz_robot sinew_spec)
sinew_fuzzer(fuzz_mesh_import sinew_mesh)
sinew_fuzzer(fuzz_surface sinew_mesh)
sinew_fuzzer(fuzz_medit sinew_mesh)
sinew_fuzzer(fuzz_controls sinew_io)

add_custom_target(fuzzers DEPENDS fuzz_robot fuzz_mesh_import fuzz_surface fuzz_medit fuzz_controls)
