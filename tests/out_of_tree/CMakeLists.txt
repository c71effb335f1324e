# A model plugin built against an installed strand (tests/CMakeLists.txt drives it).
cmake_minimum_required(VERSION 3.25)
project(cubic_flow CXX)
find_package(strand REQUIRED)
strand_add_model(cubic_flow SOURCES model.cpp)
