# The strand Python package: the extension module (pybind11) strand/_strand.cpython-*.so beside
# the package's pure-Python files (runner/python/src/strand/, copied by the top CMakeLists.txt), in
# build/python/strand/ in the build tree, <prefix>/${STRAND_PYTHON_INSTALL_DIR}/strand once
# installed.
pybind11_add_module(strand_python MODULE NO_EXTRAS module.cpp)
target_link_libraries(strand_python PRIVATE strand::kernel tomlplusplus::tomlplusplus)
set_target_properties(strand_python PROPERTIES OUTPUT_NAME _strand LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/python/strand")
add_dependencies(strand_python strand_kernel)

# Where Debian's python3 looks under the prefix: /usr/lib/python3/dist-packages for /usr, and
# <prefix>/lib/python3.X/dist-packages otherwise (on sys.path for /usr/local; for another
# prefix, PYTHONPATH names it).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(default_dir "lib/python3/dist-packages")
else()
  set(default_dir "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages")
endif()
set(STRAND_PYTHON_INSTALL_DIR "${default_dir}" CACHE STRING "Install folder of the Python module, relative to the prefix")
file(RELATIVE_PATH to_lib "/${STRAND_PYTHON_INSTALL_DIR}/strand" "/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(strand_python PROPERTIES INSTALL_RPATH "$ORIGIN/${to_lib}")
install(TARGETS strand_python LIBRARY DESTINATION "${STRAND_PYTHON_INSTALL_DIR}/strand")
install(FILES ${STRAND_PYTHON_PACKAGE_FILES} DESTINATION "${STRAND_PYTHON_INSTALL_DIR}/strand")

if(STRAND_BUILD_TESTS)
  # The pytest suite against the build tree (and the runner, for the bit-identical comparison).
  add_test(NAME "python: the pytest suite of the strand module (runner/python/test_strand.py)"
           COMMAND "${Python_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/test_strand.py")
  set_tests_properties("python: the pytest suite of the strand module (runner/python/test_strand.py)" PROPERTIES
    LABELS python
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;STRAND_RUNNER=$<TARGET_FILE:runner>;STRAND_SOURCE_DIR=${CMAKE_SOURCE_DIR};STRAND_FIXTURE_DIR=${CMAKE_BINARY_DIR}/tests/fixtures")
  add_test(NAME "python: the installed module imports from the prefix and runs the installed plugins"
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh" "${CMAKE_BINARY_DIR}" "${STRAND_PYTHON_INSTALL_DIR}"
                   "${Python_EXECUTABLE}")
  set_tests_properties("python: the installed module imports from the prefix and runs the installed plugins" PROPERTIES
    LABELS "python;install")
  # The examples, each writing its run and its figure (in the run's figures/) into the build tree.
  foreach(example curve_shortening parameter_scan twisted_ring vortex_pair vortex_sheet)
    add_test(NAME "python: share/examples/${example}.py runs and writes its figure into its run's figures/"
             COMMAND sh -c "\"$0\" \"$1\" --output \"$2\" && test -s \"$2/$3/figures/$3.png\""
                     "${Python_EXECUTABLE}" "${CMAKE_SOURCE_DIR}/share/examples/${example}.py" "${CMAKE_BINARY_DIR}/examples" ${example})
    set_tests_properties("python: share/examples/${example}.py runs and writes its figure into its run's figures/" PROPERTIES
      LABELS "python;examples" ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
  endforeach()
endif()
