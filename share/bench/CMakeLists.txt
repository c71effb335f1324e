# One benchmark per model; each prints figures (no timing assertions: the machines are shared).
foreach(model curvature2d curvature3d vortex_sheet)
  if(TARGET strand_${model}_obj)
    add_executable(bench_${model} bench_${model}.cpp)
    target_link_libraries(bench_${model} PRIVATE strand_${model}_obj)
  endif()
endforeach()
