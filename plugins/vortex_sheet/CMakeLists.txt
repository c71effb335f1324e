# vortex_sheet: the 2-D inertial vortex sheet with surface tension (paper Sec. 2.2-2.4, 7.3).
strand_add_model(vortex_sheet SOURCES model.cpp birkhoff_rott.cpp TESTS test_vortex_sheet.cpp)
# The Birkhoff-Rott sum is parallel over target points (OpenMP threads, OMP_NUM_THREADS
# limits them) and vectorised over sources (OpenMP simd).
find_package(OpenMP REQUIRED COMPONENTS CXX)
target_link_libraries(strand_vortex_sheet_obj PUBLIC OpenMP::OpenMP_CXX)
target_link_libraries(strand_vortex_sheet PRIVATE OpenMP::OpenMP_CXX)
# The benchmark (share/bench) includes birkhoff_rott.hpp and model.hpp.
target_include_directories(strand_vortex_sheet_obj PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
