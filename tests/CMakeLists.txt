add_library(strand_test_main STATIC test_main.cpp)
add_library(strand::test_main ALIAS strand_test_main)
target_link_libraries(strand_test_main PUBLIC doctest::doctest strand::kernel)

# strand_add_test(<name> SOURCES...): a kernel or runner suite, labelled by its TEST_SUITE names.
# Its scratch folders go to this build tree's tmp/ (TMPDIR), not /tmp, where the fixed folder
# names of another build's suite running at the same time would collide with them.
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/tmp")
function(strand_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE strand::test_main)
  doctest_discover_tests(${name} ADD_LABELS 1 PROPERTIES ENVIRONMENT "TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endfunction()

strand_add_test(test_kernel test_spectral.cpp test_schemes.cpp test_controller.cpp test_curve.cpp test_config.cpp test_frame2d.cpp test_output.cpp test_periodic_solver.cpp test_filament_skeleton.cpp test_simulation.cpp test_contact.cpp test_forces.cpp)
target_link_libraries(test_kernel PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)  # test_output reads run.json and .vtp back
strand_add_test(test_runner test_loader.cpp test_corpus.cpp test_end_to_end.cpp test_sweep.cpp test_reliability.cpp
  test_scan_dt.cpp test_checkpoint.cpp test_run_request.cpp)
target_compile_definitions(test_runner PRIVATE
  STRAND_RUNNER="$<TARGET_FILE:runner>" STRAND_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  STRAND_PLUGIN_DIR="${STRAND_PLUGIN_OUTPUT_DIR}")
if(STRAND_WITH_MPI)  # the sweep test then runs on 3 MPI ranks too
  target_compile_definitions(test_runner PRIVATE STRAND_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(test_runner runner strand_curvature2d strand_curvature3d strand_vortex_sheet strand_kirchhoff strand_klein_majda strand_vortex_filament)

# Libraries that are deliberately broken plugins, for the loader's failure modes.
add_library(broken_no_entry MODULE fixtures/no_entry.cpp)
add_library(broken_wrong_abi MODULE fixtures/wrong_abi.cpp)
target_link_libraries(broken_wrong_abi PRIVATE strand::kernel)
set_target_properties(broken_no_entry broken_wrong_abi PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY
  "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
add_dependencies(test_runner broken_no_entry broken_wrong_abi)
# A working model compiled with a fake interface hash (the loader's exit 4, one line).
add_library(strand_wrong_interface MODULE fixtures/wrong_interface.cpp)
target_link_libraries(strand_wrong_interface PRIVATE strand::kernel)
target_compile_definitions(strand_wrong_interface PRIVATE STRAND_MODEL_NAME="wrong_interface")
set_target_properties(strand_wrong_interface PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY
  "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
add_dependencies(test_runner strand_wrong_interface)
# A working model whose rhs throws a std::logic_error mid-run (the runner's exit 5), built by
# hand as strand_add_model would: its name and its embedded default TOML defined here.
add_library(strand_throws_midrun MODULE fixtures/throws_midrun.cpp)
target_link_libraries(strand_throws_midrun PRIVATE strand::kernel)
target_compile_definitions(strand_throws_midrun PRIVATE STRAND_MODEL_NAME="throws_midrun")
set_target_properties(strand_throws_midrun PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY
  "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
add_dependencies(test_runner strand_throws_midrun)
# A working model whose every right-hand side takes 0.3 s (a second stop signal mid-step).
add_library(strand_slow_steps MODULE fixtures/slow_steps.cpp)
target_link_libraries(strand_slow_steps PRIVATE strand::kernel)
target_compile_definitions(strand_slow_steps PRIVATE STRAND_MODEL_NAME="slow_steps")
set_target_properties(strand_slow_steps PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY
  "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
add_dependencies(test_runner strand_slow_steps)
target_compile_definitions(test_runner PRIVATE STRAND_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixtures")
strand_add_test(test_frame3d test_frame3d.cpp)

# The example plugins of share/docs/plugins.md built against the installed kernel (find_package(strand)), each
# one's suite run, and run by the installed runner: what a plugin author outside this repository does.
set(STRAND_EXAMPLES "${CMAKE_SOURCE_DIR}/share/examples/plugins")
function(strand_add_install_test example)  # [a config for its scan-dt]
  set(name "${example} builds against the installed strand, passes its suite, runs and has dt_max independent of N")
  add_test(NAME "${name}" COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree/check.sh" "${CMAKE_BINARY_DIR}"
                                  "${STRAND_EXAMPLES}/${example}" ${ARGN})
  set_tests_properties("${name}" PROPERTIES LABELS install)
endfunction()
strand_add_install_test(power_flow)
# The helix keeps its fields constant: binormal_flow's scan-dt runs on a curve whose every mode moves.
strand_add_install_test(binormal_flow "${STRAND_EXAMPLES}/binormal_flow/saddle.toml")

# The Python tools (share/, plugins/): product code, so under test like the rest.
find_program(STRAND_PYTHON3 /usr/bin/python3 REQUIRED)
add_test(NAME "pyflakes finds nothing in any .py file of the repository"
         COMMAND bash -c "files=$(find . -name '*.py' -not -path './build*' -not -path './.git/*') && [ -n \"$files\" ] && \
${STRAND_PYTHON3} -m pyflakes $files"
         WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}")
# With the Python module built, plot_stability.py (which needs it) is run too; with HDF5, plot2d.py on a run.h5.
add_test(NAME "every plot script writes its figures of tiny runs, labelled axes, titled by run name, with --help"
         COMMAND ${STRAND_PYTHON3} "${CMAKE_SOURCE_DIR}/share/plot/test_plots.py" "$<TARGET_FILE:runner>"
                 "${CMAKE_CURRENT_BINARY_DIR}/plots" $<$<BOOL:${STRAND_PYTHON}>:--module>
                 $<$<BOOL:${STRAND_WITH_HDF5}>:--hdf5>)
set_tests_properties("every plot script writes its figures of tiny runs, labelled axes, titled by run name, with --help"
  PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
# ParaView renders the rod from its snapshots.pvd (share/plot/paraview_rod.py under pvbatch,
# off-screen in xvfb): run where Debian's paraview and xvfb are installed (CI installs them).
find_program(STRAND_PVBATCH pvbatch)
find_program(STRAND_XVFB_RUN xvfb-run)
if(STRAND_PVBATCH AND STRAND_XVFB_RUN)
  add_test(NAME "ParaView opens the rod's snapshots.pvd and renders a tube coloured by twist with a stripe along N1"
           COMMAND ${STRAND_PYTHON3} "${CMAKE_SOURCE_DIR}/share/plot/test_paraview_rod.py" "$<TARGET_FILE:runner>"
                   "${CMAKE_CURRENT_BINARY_DIR}/paraview")
  set_tests_properties("ParaView opens the rod's snapshots.pvd and renders a tube coloured by twist with a stripe along N1"
    PROPERTIES LABELS "paraview;python")
endif()
add_test(NAME "reproduce.py --quick runs section sec73 (a NameError once broke it) without a failure"
         COMMAND ${STRAND_PYTHON3} "${CMAKE_SOURCE_DIR}/share/reproduce.py" --quick --only sec73 --runner
                 "$<TARGET_FILE:runner>" --report "${CMAKE_CURRENT_BINARY_DIR}/reproduce/report"
                 --work "${CMAKE_CURRENT_BINARY_DIR}/reproduce/work")
if(STRAND_PYTHON)
  add_test(NAME "fig12_stability.py --quick: the old stiff split makes SBDF4 grow the Nyquist mode, the kernel's does not"
           COMMAND ${STRAND_PYTHON3} "${CMAKE_SOURCE_DIR}/share/repro/fig12_stability.py" --quick)
  set_tests_properties("fig12_stability.py --quick: the old stiff split makes SBDF4 grow the Nyquist mode, the kernel's does not"
    PROPERTIES LABELS python ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;OMP_NUM_THREADS=1")
endif()
if(STRAND_WITH_HDF5)
  foreach(check IN ITEMS hdf5_every_step xarray_labels same_numbers restart_appends)
    add_test(NAME "strand.load and run.h5: ${check}"
             COMMAND ${STRAND_PYTHON3} "${CMAKE_SOURCE_DIR}/runner/python/test_run_h5.py" "$<TARGET_FILE:runner>"
                     "${CMAKE_CURRENT_BINARY_DIR}/run_h5" ${check})
    set_tests_properties("strand.load and run.h5: ${check}" PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
add_test(NAME "the twisted ring's linear theory has Michell's threshold and the runner's growth rates to 1e-3"
         COMMAND ${STRAND_PYTHON3} "${CMAKE_SOURCE_DIR}/share/repro/test_michell.py" "$<TARGET_FILE:runner>"
                 "${CMAKE_CURRENT_BINARY_DIR}/michell")
add_test(NAME "the rod's growth rates of modes 2, 3, 4 about the twisted ring are the linearisation's to 1 %"
         COMMAND ${STRAND_PYTHON3} "${CMAKE_SOURCE_DIR}/share/repro/rod_onset.py" --check --runner
                 "$<TARGET_FILE:runner>" --work "${CMAKE_CURRENT_BINARY_DIR}/rod_onset")
add_test(NAME "Figs. 15 and 16 keep 6 grid spacings, finish at rest, and the smooth mollifier's energy closes at order 2"
         COMMAND ${STRAND_PYTHON3} "${CMAKE_SOURCE_DIR}/share/repro/test_rod_runs.py" "$<TARGET_FILE:runner>"
                 "${CMAKE_CURRENT_BINARY_DIR}/rod_runs")
set_tests_properties("Figs. 15 and 16 keep 6 grid spacings, finish at rest, and the smooth mollifier's energy closes at order 2"
  PROPERTIES LABELS "python;slow")
add_test(NAME "the committed report: one commit stamp on every Markdown file under share/report, no machine path, no stale FFTW claim, every section and variant, the paper and a verdict in every table"
         COMMAND ${STRAND_PYTHON3} "${CMAKE_SOURCE_DIR}/share/repro/test_report.py")
add_test(NAME "sec75's end-state measures: crossings in projection 0, 1, 3 of a circle, a figure eight, a trefoil; the rule's words"
         COMMAND ${STRAND_PYTHON3} "${CMAKE_SOURCE_DIR}/share/repro/test_end_state.py")
set_tests_properties("sec75's end-state measures: crossings in projection 0, 1, 3 of a circle, a figure eight, a trefoil; the rule's words"
  PROPERTIES LABELS python ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
add_test(NAME "share/run.sh's demo is resolved: twice its N changes no diagnostic by 1e-6"
         COMMAND ${STRAND_PYTHON3} "${CMAKE_SOURCE_DIR}/share/check_demo.py" "$<TARGET_FILE:runner>"
                 "${CMAKE_CURRENT_BINARY_DIR}/demo")
add_test(NAME "README.md and share/docs: every relative link resolves, every measured block has its benchmark, the commands run"
         COMMAND ${STRAND_PYTHON3} "${CMAKE_SOURCE_DIR}/share/docs/check_docs.py" "${CMAKE_BINARY_DIR}"
                 "${CMAKE_CURRENT_BINARY_DIR}/docs")
add_test(NAME "compare_builds.py finds no change between a runner and itself"
         COMMAND ${STRAND_PYTHON3} "${CMAKE_SOURCE_DIR}/share/repro/compare_builds.py" --old "$<TARGET_FILE:runner>"
                 --new "$<TARGET_FILE:runner>" --only "^(circle|two_circles)$" --quick)
set_tests_properties("compare_builds.py finds no change between a runner and itself"
  PROPERTIES PASS_REGULAR_EXPRESSION "\\| two_circles \\| 0/0 .*largest change over all runs: 0\\.00e\\+00")
set_tests_properties("pyflakes finds nothing in any .py file of the repository"
  "every plot script writes its figures of tiny runs, labelled axes, titled by run name, with --help"
  "reproduce.py --quick runs section sec73 (a NameError once broke it) without a failure"
  "the twisted ring's linear theory has Michell's threshold and the runner's growth rates to 1e-3"
  "the rod's growth rates of modes 2, 3, 4 about the twisted ring are the linearisation's to 1 %"
  "the committed report: one commit stamp on every Markdown file under share/report, no machine path, no stale FFTW claim, every section and variant, the paper and a verdict in every table"
  "share/run.sh's demo is resolved: twice its N changes no diagnostic by 1e-6"
  "README.md and share/docs: every relative link resolves, every measured block has its benchmark, the commands run"
  "compare_builds.py finds no change between a runner and itself" PROPERTIES LABELS python
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
