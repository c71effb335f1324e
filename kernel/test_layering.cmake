# check_layering.cmake must fail, naming the file and both groups, for a tree in which a lower
# group includes a higher one, and pass for the same tree without that include.
file(REMOVE_RECURSE "${WORK}")
file(WRITE "${WORK}/include/strand/io/reader.hpp" "#pragma once\n#include \"strand/state.hpp\"\n")
file(WRITE "${WORK}/src/run/driver.cpp" "#include \"strand/io/reader.hpp\"\n")
execute_process(COMMAND ${CMAKE_COMMAND} -DKERNEL=${WORK} -P ${SCRIPT} RESULT_VARIABLE ok_result
                OUTPUT_VARIABLE ok_out ERROR_VARIABLE ok_err)
if(NOT ok_result EQUAL 0)
  message(FATAL_ERROR "a layered tree was refused:\n${ok_out}${ok_err}")
endif()
file(WRITE "${WORK}/src/spectral/grid.cpp" "#include \"strand/run/simulation.hpp\"\n")
execute_process(COMMAND ${CMAKE_COMMAND} -DKERNEL=${WORK} -P ${SCRIPT} RESULT_VARIABLE bad_result
                OUTPUT_VARIABLE bad_out ERROR_VARIABLE bad_err)
if(bad_result EQUAL 0)
  message(FATAL_ERROR "src/spectral/grid.cpp including strand/run/simulation.hpp passed the layering check")
endif()
if(NOT bad_err MATCHES "src/spectral/grid.cpp \\(spectral\\) includes strand/run/simulation.hpp \\(run\\)")
  message(FATAL_ERROR "the refusal does not name the file and both groups:\n${bad_err}")
endif()
file(REMOVE_RECURSE "${WORK}")
