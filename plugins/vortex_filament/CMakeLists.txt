# vortex_filament: thin-core vortex filaments under the full Biot-Savart law (README.md here).
strand_add_model(vortex_filament SOURCES model.cpp biot_savart.cpp treecode.cpp TESTS test_vortex_filament.cpp)
# The direct sum threads over target points (a fixed order per target: bit-identical results for
# any OMP_NUM_THREADS); without OpenMP the pragma is ignored and it runs serially.
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(strand_vortex_filament_obj PUBLIC OpenMP::OpenMP_CXX)
  target_link_libraries(strand_vortex_filament PRIVATE OpenMP::OpenMP_CXX)
endif()
if(TARGET test_vortex_filament)
  # The restart test runs the runner as a child process.
  target_compile_definitions(test_vortex_filament PRIVATE STRAND_RUNNER="$<TARGET_FILE:runner>")
  add_dependencies(test_vortex_filament runner)
endif()
