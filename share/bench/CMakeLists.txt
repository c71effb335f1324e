# One benchmark per model; each prints figures (no timing assertions: the machines are shared).
foreach(model curvature2d curvature3d vortex_sheet kirchhoff klein_majda vortex_filament)
  if(TARGET strand_${model}_obj)
    add_executable(bench_${model} bench_${model}.cpp)
    target_link_libraries(bench_${model} PRIVATE strand_${model}_obj)
  endif()
endforeach()
# The kernel's self-contact force (strand/forces/contact.hpp): cell list against the direct O(N^2) loop.
add_executable(bench_contact bench_contact.cpp)
target_link_libraries(bench_contact PRIVATE strand::kernel)
# The spectral grid's FFTW plans: the heuristic's against the compiled wisdom's; --wisdom makes
# kernel/src/spectral/fft_wisdom.inc.
add_executable(bench_fft bench_fft.cpp)
target_link_libraries(bench_fft PRIVATE strand::kernel PkgConfig::FFTW3)
# Work-precision of the schemes on fig06, fig12 and fig09 (loads the plugins by name).
add_executable(bench_work_precision bench_work_precision.cpp)
target_link_libraries(bench_work_precision PRIVATE strand::kernel)
target_compile_definitions(bench_work_precision PRIVATE STRAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The output's size and cost (a rod snapshot; the pair with dense snapshots), through the runner.
add_executable(bench_output bench_output.cpp)
target_link_libraries(bench_output PRIVATE fmt::fmt)
target_compile_definitions(bench_output PRIVATE STRAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}" STRAND_RUNNER="$<TARGET_FILE:runner>")
add_dependencies(bench_output runner)
# The set-up's stages against N (the models' default experiments, loaded by name).
add_executable(bench_setup bench_setup.cpp)
target_link_libraries(bench_setup PRIVATE strand::kernel)
# The wall time to one accuracy against N, the intrinsic method against the explicit Cartesian
# reference at its largest stable step (found by runner scan-dt).
add_executable(bench_time_to_accuracy bench_time_to_accuracy.cpp)
target_link_libraries(bench_time_to_accuracy PRIVATE strand::kernel nlohmann_json::nlohmann_json)
target_compile_definitions(bench_time_to_accuracy PRIVATE STRAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_time_to_accuracy runner)
if(STRAND_BUILD_TESTS)
  add_test(NAME "bench_time_to_accuracy measures fig12 and the twisted ring at their smallest N"
           COMMAND bench_time_to_accuracy --repeat 1 --max-n 128 fig12 twisted_ring)
  set_tests_properties("bench_time_to_accuracy measures fig12 and the twisted ring at their smallest N"
                       PROPERTIES LABELS "slow;bench")
endif()
