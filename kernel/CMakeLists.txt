# Every src/*.cpp and src/<group>/*.cpp is part of the kernel (run.h5's two sources are chosen below).
file(GLOB STRAND_KERNEL_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cpp")
# strand::commit(): the source tree's git commit, stamped at every build (StrandCommit.cmake).
set(STRAND_COMMIT_SOURCE "${CMAKE_CURRENT_BINARY_DIR}/generated/commit.cpp")
add_custom_target(strand_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${STRAND_COMMIT_SOURCE}
          -P ${CMAKE_SOURCE_DIR}/share/cmake/StrandCommit.cmake
  BYPRODUCTS ${STRAND_COMMIT_SOURCE}
  COMMENT "stamping the git commit")
# STRAND_INTERFACE_HASH: the public headers' hash (share/cmake/StrandInterface.cmake), compiled
# into the kernel and, through strand/plugin/plugin.hpp, into every plugin; regenerated when a header
# changes. kernel/interface.lock holds the version and hash of the last deliberate change.
file(GLOB_RECURSE STRAND_INTERFACE_HEADERS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/strand/*")
set(STRAND_INTERFACE_SCRIPT "${CMAKE_SOURCE_DIR}/share/cmake/StrandInterface.cmake")
set(STRAND_INTERFACE_HEADER "${CMAKE_CURRENT_BINARY_DIR}/generated/include/strand/interface_hash.hpp")
add_custom_command(OUTPUT ${STRAND_INTERFACE_HEADER}
  COMMAND ${CMAKE_COMMAND} -DMODE=header -DINCLUDE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/include/strand
          -DOUT=${STRAND_INTERFACE_HEADER} -P ${STRAND_INTERFACE_SCRIPT}
  DEPENDS ${STRAND_INTERFACE_HEADERS} ${STRAND_INTERFACE_SCRIPT}
  COMMENT "hashing the strand interface headers")
add_custom_target(strand_update_interface_lock
  COMMAND ${CMAKE_COMMAND} -DMODE=update -DINCLUDE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/include/strand
          -DLOCK=${CMAKE_CURRENT_SOURCE_DIR}/interface.lock -P ${STRAND_INTERFACE_SCRIPT}
  COMMENT "writing kernel/interface.lock")
# run.h5 through HDF5 when the build has it (STRAND_HDF5), else a stub that is never reached.
if(STRAND_WITH_HDF5)
  set(STRAND_RUN_FILE_SOURCE src/run/hdf5/run_file.cpp)
else()
  set(STRAND_RUN_FILE_SOURCE src/run/hdf5/no_run_file.cpp)
endif()
add_library(strand_kernel SHARED ${STRAND_KERNEL_SOURCES} ${STRAND_COMMIT_SOURCE} ${STRAND_RUN_FILE_SOURCE}
  ${STRAND_INTERFACE_HEADER})
add_dependencies(strand_kernel strand_commit)
if(STRAND_WITH_HDF5)
  target_link_libraries(strand_kernel PRIVATE HDF5::HDF5 ${HDF5_HL_LIBRARIES})  # HL: the dimension scales
endif()
add_library(strand::kernel ALIAS strand_kernel)
target_include_directories(strand_kernel PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(strand_kernel
  PUBLIC Eigen3::Eigen fmt::fmt spdlog::spdlog
  PRIVATE tomlplusplus::tomlplusplus muparser::muparser nlohmann_json::nlohmann_json PkgConfig::FFTW3 ZLIB::ZLIB Threads::Threads
          ${CMAKE_DL_LIBS})  # Threads: the output folder's writer thread
target_compile_definitions(strand_kernel PRIVATE
  STRAND_PLUGIN_SUBDIR="${STRAND_PLUGIN_SUBDIR}"
  STRAND_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${STRAND_PLUGIN_SUBDIR}"
  STRAND_SOURCE_CONFIG_DIR="${CMAKE_SOURCE_DIR}/share/configs"
  STRAND_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_FULL_DATADIR}/strand/configs")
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
# Out-of-tree plugins include strand/plugin/plugin.hpp from the install: the same hash as this kernel's.
install(FILES ${STRAND_INTERFACE_HEADER} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/strand)

if(STRAND_BUILD_TESTS)
  add_test(NAME "the interface headers are those of kernel/interface.lock, or STRAND_ABI_VERSION was bumped"
           COMMAND ${CMAKE_COMMAND} -DMODE=check -DINCLUDE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/include/strand
                   -DLOCK=${CMAKE_CURRENT_SOURCE_DIR}/interface.lock -P ${STRAND_INTERFACE_SCRIPT})
  add_test(NAME "the interface lock check fails for a changed header with the same version, and for a stale lock"
           COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/include/strand
                   -DSCRIPT=${STRAND_INTERFACE_SCRIPT} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/interface_lock_test
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/test_interface_lock.cmake)
  set_tests_properties("the interface headers are those of kernel/interface.lock, or STRAND_ABI_VERSION was bumped"
    "the interface lock check fails for a changed header with the same version, and for a stale lock"
    PROPERTIES LABELS abi)
  add_test(NAME "no kernel file includes a header of a higher group (core io spectral plugin time geometry forces run)"
           COMMAND ${CMAKE_COMMAND} -DKERNEL=${CMAKE_CURRENT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
  add_test(NAME "the layering check refuses a lower group including a higher one, naming both"
           COMMAND ${CMAKE_COMMAND} -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/layering_test -P ${CMAKE_CURRENT_SOURCE_DIR}/test_layering.cmake)
endif()

# strand::test_support: doctest's main and strand/testing.hpp (the stiff-symbol check), what a
# plugin's suite links; installed with its own export set, which find_package(strand) loads
# when doctest is found.
if(STRAND_BUILD_TESTS)
  add_library(strand_test_support STATIC test_support/doctest_main.cpp test_support/testing.cpp)
  add_library(strand::test_support ALIAS strand_test_support)
  target_include_directories(strand_test_support PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/test_support/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(strand_test_support PUBLIC strand_kernel doctest::doctest)
  set_target_properties(strand_test_support PROPERTIES EXPORT_NAME test_support)
  install(TARGETS strand_test_support EXPORT strandTestSupportTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT strandTestSupportTargets NAMESPACE strand:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/strand)
  install(DIRECTORY test_support/include/strand DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
