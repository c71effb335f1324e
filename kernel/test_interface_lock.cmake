# The interface lock check (share/cmake/StrandInterface.cmake, MODE=check) on a copy of the
# headers: it passes for the lock it wrote, fails telling to bump STRAND_ABI_VERSION when a
# header changes or is added and the version does not, and fails telling to update the lock when the version
# was bumped but the lock was not. Inputs: INCLUDE_DIR, SCRIPT, WORK (a scratch folder).
file(REMOVE_RECURSE "${WORK}")
file(COPY "${INCLUDE_DIR}/" DESTINATION "${WORK}/strand")
set(lock "${WORK}/interface.lock")

function(check expect_pass expected_message)
  execute_process(COMMAND ${CMAKE_COMMAND} -DMODE=check -DINCLUDE_DIR=${WORK}/strand -DLOCK=${lock} -P ${SCRIPT}
                  RESULT_VARIABLE failed OUTPUT_VARIABLE out ERROR_VARIABLE out)
  string(REGEX REPLACE "[ \n]+" " " out "${out}")  # CMake wraps messages
  if(expect_pass AND failed)
    message(FATAL_ERROR "the check fails for a lock it matches: ${out}")
  endif()
  if(NOT expect_pass AND NOT failed)
    message(FATAL_ERROR "the check passes, expected a failure saying '${expected_message}'")
  endif()
  if(NOT out MATCHES "${expected_message}")
    message(FATAL_ERROR "expected '${expected_message}' in: ${out}")
  endif()
endfunction()

execute_process(COMMAND ${CMAKE_COMMAND} -DMODE=update -DINCLUDE_DIR=${WORK}/strand -DLOCK=${lock} -P ${SCRIPT}
                COMMAND_ERROR_IS_FATAL ANY OUTPUT_QUIET)
check(TRUE "matches")

file(APPEND "${WORK}/strand/plugin/model.hpp" "// an interface change\n")
check(FALSE "bump STRAND_ABI_VERSION in kernel/include/strand/plugin/plugin.hpp, then update .*strand_update_interface_lock")

file(READ "${WORK}/strand/plugin/plugin.hpp" plugin)
string(REGEX MATCH "#define STRAND_ABI_VERSION ([0-9]+)" line "${plugin}")
math(EXPR bumped "${CMAKE_MATCH_1} + 1")
string(REPLACE "${line}" "#define STRAND_ABI_VERSION ${bumped}" plugin "${plugin}")
file(WRITE "${WORK}/strand/plugin/plugin.hpp" "${plugin}")
check(FALSE "the headers are version ${bumped} .*update the lock with")

execute_process(COMMAND ${CMAKE_COMMAND} -DMODE=update -DINCLUDE_DIR=${WORK}/strand -DLOCK=${lock} -P ${SCRIPT}
                COMMAND_ERROR_IS_FATAL ANY OUTPUT_QUIET)
check(TRUE "matches")

file(WRITE "${WORK}/strand/extra.hpp" "// a new header\n")
check(FALSE "bump STRAND_ABI_VERSION")
file(REMOVE_RECURSE "${WORK}")
