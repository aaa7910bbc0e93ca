# ctest driver of python.install: install the build tree into a private prefix, then import halleyvs from
# PREFIX/lib/python3/dist-packages with PYTHONPATH (the README's line) and run one law and one short run there.
# Arguments: -DBUILD_DIR= -DWORK_DIR= -DPYTHON= -DSOURCE_DIR=
file(REMOVE_RECURSE ${WORK_DIR})
set(site ${WORK_DIR}/prefix/lib/python3/dist-packages)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed (${rc}): ${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} PYTHONDONTWRITEBYTECODE=1
                        ${PYTHON} ${SOURCE_DIR}/installed_check.py ${site}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed package failed (${rc})")
endif()
