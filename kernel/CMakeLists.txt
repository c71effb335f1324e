# Every src/*.cpp is part of the kernel.
file(GLOB STRAND_KERNEL_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
# strand::commit(): the source tree's git commit, stamped at every build (StrandCommit.cmake).
set(STRAND_COMMIT_SOURCE "${CMAKE_CURRENT_BINARY_DIR}/generated/commit.cpp")
add_custom_target(strand_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${STRAND_COMMIT_SOURCE}
          -P ${CMAKE_SOURCE_DIR}/share/cmake/StrandCommit.cmake
  BYPRODUCTS ${STRAND_COMMIT_SOURCE}
  COMMENT "stamping the git commit")
# run.h5 through HDF5 when the build has it (STRAND_HDF5), else a stub that is never reached.
if(STRAND_WITH_HDF5)
  set(STRAND_RUN_FILE_SOURCE src/hdf5/run_file.cpp)
else()
  set(STRAND_RUN_FILE_SOURCE src/hdf5/no_run_file.cpp)
endif()
add_library(strand_kernel SHARED ${STRAND_KERNEL_SOURCES} ${STRAND_COMMIT_SOURCE} ${STRAND_RUN_FILE_SOURCE})
add_dependencies(strand_kernel strand_commit)
if(STRAND_WITH_HDF5)
  target_link_libraries(strand_kernel PRIVATE HDF5::HDF5)
endif()
add_library(strand::kernel ALIAS strand_kernel)
target_include_directories(strand_kernel PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(strand_kernel
  PUBLIC Eigen3::Eigen fmt::fmt spdlog::spdlog
  PRIVATE tomlplusplus::tomlplusplus muparser::muparser nlohmann_json::nlohmann_json PkgConfig::FFTW3 ${CMAKE_DL_LIBS})
target_compile_definitions(strand_kernel PRIVATE
  STRAND_PLUGIN_SUBDIR="${STRAND_PLUGIN_SUBDIR}"
  STRAND_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${STRAND_PLUGIN_SUBDIR}")
set_target_properties(strand_kernel PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
if(STRAND_SANITIZE)
  # Code that links the kernel (an out-of-tree plugin) must use the same sanitizers: Eigen's
  # allocation differs under ASan, so a mixed build frees Eigen arrays with the wrong routine.
  target_compile_options(strand_kernel INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(strand_kernel INTERFACE -fsanitize=address,undefined)
endif()
set_target_properties(strand_kernel PROPERTIES EXPORT_NAME kernel)
install(TARGETS strand_kernel EXPORT strandTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT strandTargets NAMESPACE strand:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/strand)
install(DIRECTORY include/strand DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
