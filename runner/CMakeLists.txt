add_executable(runner main.cpp progress.cpp scan_dt.cpp sweep.cpp sweep_children.cpp sweep_grid.cpp sweep_ranks.cpp
                      sweep_results.cpp sweep_resume.cpp)
target_link_libraries(runner PRIVATE strand::kernel CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(runner strand_kernel)
install(TARGETS runner RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(STRAND_WITH_MPI)
  target_link_libraries(runner PRIVATE MPI::MPI_CXX)
  target_compile_definitions(runner PRIVATE STRAND_MPI)
endif()
