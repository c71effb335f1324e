# One benchmark per model; each prints figures (no timing assertions: the machines are shared).
foreach(model curvature2d curvature3d vortex_sheet kirchhoff klein_majda)
  if(TARGET strand_${model}_obj)
    add_executable(bench_${model} bench_${model}.cpp)
    target_link_libraries(bench_${model} PRIVATE strand_${model}_obj)
  endif()
endforeach()
# The kernel's self-contact force (strand/contact.hpp): cell list against the direct O(N^2) loop.
add_executable(bench_contact bench_contact.cpp)
target_link_libraries(bench_contact PRIVATE strand::kernel)
