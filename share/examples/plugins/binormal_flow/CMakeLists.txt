# binormal_flow, built against an installed strand: cmake -S . -B build -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(binormal_flow CXX)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)  # optimised unless asked otherwise
endif()
include(CTest)
find_package(strand REQUIRED)
strand_add_model(binormal_flow SOURCES model.cpp TESTS test_binormal_flow.cpp)
