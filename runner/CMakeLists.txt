add_executable(runner main.cpp progress.cpp scan_dt.cpp)
target_link_libraries(runner PRIVATE strand::kernel CLI11::CLI11)
add_dependencies(runner strand_kernel)
install(TARGETS runner RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
