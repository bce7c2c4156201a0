# Builds the sphere scene with the CLI, then checks `octaray info` against a
# solid-voxel count computed independently by cli_test_tool (cmake -P).
#   -DOCTARAY=exe -DTOOL=exe -DDEPTH=N -DBRANCHING=8|64|512 -DDAG=ON|OFF -DOUT=file.svo
include(${CMAKE_CURRENT_LIST_DIR}/run.cmake)

run(${TOOL} sphere-count ${DEPTH})
string(STRIP "${out}" expected)

set(dag_flag "")
if(DAG)
  set(dag_flag --dag)
endif()
file(REMOVE "${OUT}")
run(${OCTARAY} build sphere --depth ${DEPTH} --branching ${BRANCHING} ${dag_flag} -o "${OUT}" --json)
string(JSON built_nodes GET "${out}" stats nodes)
string(JSON built_branching GET "${out}" build branching)
if(NOT EXISTS "${OUT}" OR NOT built_branching EQUAL BRANCHING)
  message(FATAL_ERROR "build did not write a branching-${BRANCHING} file:\n${out}")
endif()

run(${OCTARAY} build sphere --depth ${DEPTH} --branching ${BRANCHING} ${dag_flag} -o "${OUT}")
foreach(row "nodes +${built_nodes}\n" "sample\\(\\) calls +[0-9]+" "peak RSS +[0-9]+" "level +voxel edge +nodes +solid leaves")
  if(NOT out MATCHES "${row}")
    message(FATAL_ERROR "build table lacks '${row}':\n${out}")
  endif()
endforeach()

run(${OCTARAY} info "${OUT}")
if(NOT out MATCHES "solid voxels +${expected} ")
  message(FATAL_ERROR "expected ${expected} solid voxels:\n${out}")
endif()

run(${OCTARAY} info "${OUT}" --json)
string(JSON solid GET "${out}" solid_voxels)
string(JSON nodes GET "${out}" node_count)
string(JSON depth GET "${out}" depth)
if(NOT solid EQUAL expected OR NOT nodes EQUAL built_nodes OR NOT depth EQUAL DEPTH)
  message(FATAL_ERROR "info --json: solid ${solid} (want ${expected}), nodes ${nodes} (want ${built_nodes}), "
                      "depth ${depth} (want ${DEPTH})\n${out}")
endif()
message("sphere depth ${DEPTH} branching ${BRANCHING} dag ${DAG}: ${solid} solid voxels, ${nodes} nodes")
