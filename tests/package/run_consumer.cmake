# One package test (tests/package/CMakeLists.txt): configures, builds and runs
# a consumer project outside the octaray tree, from scratch each time.
#   cmake -DMODE=find_package|add_subdirectory -DSOURCE_DIR=<octaray source>
#         -DBUILD_DIR=<octaray build> -DCONFIG=<build type> -DWORK=<scratch dir>
#         -DCXX=<C++ compiler> -DCC=<C compiler> -P run_consumer.cmake
# find_package first installs BUILD_DIR into WORK/prefix with cmake --install.
include(${CMAKE_CURRENT_LIST_DIR}/../cli/run.cmake)

set(install_config)
if(CONFIG)
  set(install_config --config ${CONFIG})
else()
  set(CONFIG Release)  # the consumer's own build type
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

set(configure -S ${SOURCE_DIR}/tests/package/${MODE} -B ${WORK}/build
              -DCMAKE_BUILD_TYPE=${CONFIG} -DCMAKE_CXX_COMPILER=${CXX})
find_program(ninja NAMES ninja ninja-build)
if(ninja)
  list(APPEND configure -G Ninja -DCMAKE_MAKE_PROGRAM=${ninja})
endif()
if(MODE STREQUAL "find_package")
  run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK}/prefix ${install_config})
  # Only the prefix: no package registry, so a stray build tree cannot stand in.
  list(APPEND configure -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
elseif(MODE STREQUAL "add_subdirectory")
  list(APPEND configure -DOCTARAY_SOURCE_DIR=${SOURCE_DIR} -DCMAKE_C_COMPILER=${CC})  # octaray enables C
else()
  message(FATAL_ERROR "MODE must be find_package or add_subdirectory, not '${MODE}'")
endif()

run(${CMAKE_COMMAND} ${configure})
if(MODE STREQUAL "find_package")
  string(FIND "${out}" " from ${WORK}/prefix/" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "octaray was not found in ${WORK}/prefix:\n${out}")
  endif()
endif()
run(${CMAKE_COMMAND} --build ${WORK}/build --parallel 2)
run(${WORK}/build/package_consumer ${WORK}/consumer.png)
message("${out}")
if(NOT EXISTS ${WORK}/consumer.png)
  message(FATAL_ERROR "package_consumer did not write ${WORK}/consumer.png")
endif()
