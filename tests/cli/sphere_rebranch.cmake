# `octaray build tree.svo`: rebranches a saved tree. The file it writes is the
# file a build at that branching writes, byte for byte; a DAG of it holds
# the solid voxels cli_test_tool counts independently (cmake -P).
#   -DOCTARAY=exe -DTOOL=exe -DDIR=work directory
include(${CMAKE_CURRENT_LIST_DIR}/run.cmake)

set(depth 6)
run(${TOOL} sphere-count ${depth})
string(STRIP "${out}" expected)

run(${OCTARAY} build sphere --depth ${depth} -o "${DIR}/rebranch_b8.svo")
foreach(branching 64 512)
  file(REMOVE "${DIR}/rebranched_b${branching}.svo" "${DIR}/limited.svo")
  run(${OCTARAY} build "${DIR}/rebranch_b8.svo" --branching ${branching} -o "${DIR}/rebranched_b${branching}.svo" --json)
  string(JSON built_branching GET "${out}" build branching)
  string(JSON samples GET "${out}" stats sample_calls)
  if(NOT built_branching EQUAL branching OR NOT samples EQUAL 0)
    message(FATAL_ERROR "rebranch to ${branching}: branching ${built_branching}, ${samples} samples:\n${out}")
  endif()
  run(${OCTARAY} build sphere --depth ${depth} --branching ${branching} -o "${DIR}/built_b${branching}.svo")
  file(SHA256 "${DIR}/rebranched_b${branching}.svo" rebranched)
  file(SHA256 "${DIR}/built_b${branching}.svo" built)
  if(NOT rebranched STREQUAL built)
    message(FATAL_ERROR "rebranched_b${branching}.svo differs from built_b${branching}.svo")
  endif()
endforeach()

run(${OCTARAY} build "${DIR}/rebranched_b64.svo" --branching 512 --dag -o "${DIR}/rebranched_dag.svo")
if(NOT out MATCHES "rebranched from branching 64")
  message(FATAL_ERROR "the table does not say what it rebranched:\n${out}")
endif()
run(${OCTARAY} info "${DIR}/rebranched_dag.svo" --json)
string(JSON solid GET "${out}" solid_voxels)
string(JSON got GET "${out}" branching)
if(NOT solid EQUAL expected OR NOT got EQUAL 512)
  message(FATAL_ERROR "info --json: solid ${solid} (want ${expected}), branching ${got} (want 512)\n${out}")
endif()
# --dag alone keeps the tree's branching.
run(${OCTARAY} build "${DIR}/rebranched_b64.svo" --dag -o "${DIR}/rebranched_b64_dag.svo" --json)
string(JSON kept GET "${out}" build branching)
if(NOT kept EQUAL 64)
  message(FATAL_ERROR "--dag without --branching made branching ${kept}, not the tree's 64:\n${out}")
endif()
# Its memory limit, like the builder's.
run(${OCTARAY} build sphere --depth 9 -o "${DIR}/rebranch_d9.svo")
execute_process(COMMAND ${OCTARAY} build "${DIR}/rebranch_d9.svo" --branching 512 --max-memory 1 -o "${DIR}/limited.svo"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "memory passed its limit of 1.0 MiB.*--max-memory MIB sets it" OR EXISTS "${DIR}/limited.svo")
  message(FATAL_ERROR "--max-memory 1: exit ${rc}\n${out}${err}")
endif()
message("sphere depth ${depth}: rebranched files equal the built ones; the DAG holds ${solid} solid voxels")
