# Fixture for the corrupt-file tests (cmake -P): a valid sphere .svo and
# damaged copies of it, made by cli_test_tool.   -DOCTARAY=exe -DTOOL=exe -DDIR=dir
foreach(step "${OCTARAY};build;sphere;--depth;5;-o;${DIR}/valid.svo" "${TOOL};corrupt;${DIR}/valid.svo;${DIR}")
  execute_process(COMMAND ${step} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step}: exit ${rc}\n${out}${err}")
  endif()
endforeach()
