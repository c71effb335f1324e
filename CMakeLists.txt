cmake_minimum_required(VERSION 3.25)
project(strand VERSION 0.1.0 LANGUAGES CXX)

# One build for the kernel, every model plugin, the runner and all test suites.
option(STRAND_BUILD_TESTS "Build the doctest suites and register them with CTest" ON)
option(STRAND_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STRAND_BUILD_BENCHMARKS "Build the benchmarks" ON)
# The Python module, on when pybind11 is found. Not with the sanitizers: an ASan-instrumented
# extension loads only into a python3 started with the ASan runtime preloaded, which then
# reports CPython's own allocations; the C++ under the module is the kernel and the plugins,
# which the sanitizer build's doctest suites exercise.
if(NOT STRAND_SANITIZE)
  # Debian's python3 (its dist-packages has numpy and is where cmake --install puts the module),
  # not a pyenv or venv python that comes first on PATH.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
endif()
option(STRAND_PYTHON "Build the strand Python module (pybind11)" ${pybind11_FOUND})

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The build tree mirrors the install tree: bin/runner finds ../lib/strand/plugins in both.
include(GNUInstallDirs)
set(STRAND_PLUGIN_SUBDIR "${CMAKE_INSTALL_LIBDIR}/strand/plugins")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(STRAND_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}/${STRAND_PLUGIN_SUBDIR}")
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

add_compile_options(-Wall -Wextra -Wpedantic)
if(STRAND_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(muparser REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

if(STRAND_BUILD_TESTS)
  find_package(doctest REQUIRED)
  include(CTest)
  include(doctest)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/share/cmake")
include(StrandModel)

add_subdirectory(kernel)
add_subdirectory(runner)
set(STRAND_PLUGINS "" CACHE STRING "Models to build, e.g. curvature2d;vortex_sheet (empty: every folder in plugins/)")
file(GLOB STRAND_PLUGIN_DIRS LIST_DIRECTORIES true "${CMAKE_SOURCE_DIR}/plugins/*")
foreach(dir IN LISTS STRAND_PLUGIN_DIRS)
  get_filename_component(plugin "${dir}" NAME)
  if(EXISTS "${dir}/CMakeLists.txt" AND (NOT STRAND_PLUGINS OR plugin IN_LIST STRAND_PLUGINS))
    add_subdirectory("${dir}")
  endif()
endforeach()
if(STRAND_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(STRAND_BUILD_BENCHMARKS)
  add_subdirectory(share/bench)
endif()
if(STRAND_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "STRAND_PYTHON needs pybind11 (Debian: pybind11-dev python3-pybind11)")
  endif()
  add_subdirectory(runner/python)
endif()

install(DIRECTORY share/configs share/plot DESTINATION ${CMAKE_INSTALL_DATADIR}/strand)
install(FILES share/cmake/StrandModel.cmake share/cmake/strandConfig.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/strand)
