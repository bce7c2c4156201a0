# Package tests (ctest label "package"): octaray as an outside project uses it.
#   package.find_package      cmake --install this build into a prefix, then a
#                             consumer (find_package/) finds and links it
#   package.add_subdirectory  a consumer (add_subdirectory/) that adds this
#                             source tree and builds the libraries again
# Each configures, builds (-j2, Ninja where present) and runs the consumer's
# program (tests/package/find_package/main.cpp) in a fresh folder.
#
# Not registered under OCTARAY_SANITIZE or OCTARAY_FUZZ: those static
# libraries carry ASan/UBSan (and fuzzer) instrumentation, and a consumer that
# does not pass the same -fsanitize link flags cannot link them.
if(OCTARAY_SANITIZE OR OCTARAY_FUZZ)
  return()
endif()

set(driver -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCONFIG=$<CONFIG>
           -DCXX=${CMAKE_CXX_COMPILER} -DCC=${CMAKE_C_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
if(OCTARAY_INSTALL)
  add_test(NAME package.find_package
           COMMAND ${CMAKE_COMMAND} -DMODE=find_package -DWORK=${CMAKE_CURRENT_BINARY_DIR}/find_package ${driver})
  set_tests_properties(package.find_package PROPERTIES LABELS package TIMEOUT 600)
endif()
# Builds the four libraries from scratch: 3-5 minutes on 2 cores.
add_test(NAME package.add_subdirectory
         COMMAND ${CMAKE_COMMAND} -DMODE=add_subdirectory -DWORK=${CMAKE_CURRENT_BINARY_DIR}/add_subdirectory ${driver})
set_tests_properties(package.add_subdirectory PROPERTIES LABELS package TIMEOUT 1200)
