# find_package(strand) for a model plugin built outside strand's source tree:
#
#   cmake_minimum_required(VERSION 3.25)
#   project(my_flow CXX)
#   find_package(strand REQUIRED)              # -DCMAKE_PREFIX_PATH=<strand's install prefix>
#   strand_add_model(my_flow SOURCES model.cpp TESTS test_my_flow.cpp)
#
# With doctest installed, strand::test_support (doctest's main and strand/testing.hpp) is
# imported too and strand_add_model builds and registers the TESTS (include(CTest) first).
#
# The plugin lands in <build>/lib/strand/plugins; point STRAND_PLUGIN_PATH there (or install it
# into <prefix>/lib/strand/plugins) and `runner --model my_flow` finds it.
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 NO_MODULE)
find_dependency(fmt)
find_dependency(spdlog)
include("${CMAKE_CURRENT_LIST_DIR}/strandTargets.cmake")
if(EXISTS "${CMAKE_CURRENT_LIST_DIR}/strandTestSupportTargets.cmake")
  find_package(doctest QUIET)
  if(doctest_FOUND)
    include("${CMAKE_CURRENT_LIST_DIR}/strandTestSupportTargets.cmake")
    include(doctest)  # doctest_discover_tests
  endif()
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)
if(NOT DEFINED STRAND_PLUGIN_SUBDIR)
  set(STRAND_PLUGIN_SUBDIR "${CMAKE_INSTALL_LIBDIR}/strand/plugins")
endif()
if(NOT DEFINED STRAND_PLUGIN_OUTPUT_DIR)
  set(STRAND_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}/${STRAND_PLUGIN_SUBDIR}")
endif()
include("${CMAKE_CURRENT_LIST_DIR}/StrandModel.cmake")
