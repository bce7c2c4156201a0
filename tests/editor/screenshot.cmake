# Runs octaray-editor under Xvfb as a scripted run and checks its screenshot.
#   -DXVFB_RUN= -DEDITOR= -DCHECK= -DSCENE= -DOUT= -DWIDTH= -DHEIGHT= -DFRAMES=
file(REMOVE ${OUT})
execute_process(
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x800x24"
          ${EDITOR} ${SCENE} --frames ${FRAMES} --screenshot ${OUT} --width ${WIDTH} --height ${HEIGHT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "editor: ${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "octaray-editor exited with ${rc}")
endif()
if(NOT EXISTS ${OUT})
  message(FATAL_ERROR "no screenshot at ${OUT}")
endif()
execute_process(COMMAND ${CHECK} ${OUT} ${WIDTH} ${HEIGHT} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "check: ${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the screenshot does not show the scene")
endif()
