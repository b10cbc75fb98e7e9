# Shared by the command-line tests (tests/cli_*.cmake): each runs as
#   cmake -DBREACH=<exe> -DWORK=<folder> -P cli_<topic>.cmake
# in a fresh folder of its own, and checks exit statuses, one JSON object on stdout and clear
# messages on stderr.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(CASE ${CMAKE_CURRENT_LIST_DIR}/../data/cases/roro-demo/case.toml)
set(T01 ${CMAKE_CURRENT_LIST_DIR}/data/wamit-test01/test01.gdf)
set(CYL ${T01})

function(expect_status expected)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected)
    message(FATAL_ERROR "expected exit ${expected}, got ${rc}: ${ARGN}\nstdout: ${out}\nstderr: ${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
  set(last_err "${err}" PARENT_SCOPE)
endfunction()

# Fails unless `needle` occurs in `text` (a message names what it must say).
function(expect_text text needle)
  string(FIND "${text}" "${needle}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "expected '${needle}' in: ${text}")
  endif()
endfunction()
