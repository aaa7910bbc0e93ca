# pytest under ctest (label python), each test file one ctest entry, on the package in the build tree
# (PYTHONPATH=build/python) and, for python.install, on the installed one. Included only when the module is built:
# not without pybind11, nor in sanitized or fuzz builds (see the top-level CMakeLists.txt).

# The C++ side of test_laws.py: every law's result on seeded states, computed by the library.
add_executable(law_reference law_reference.cpp)
target_link_libraries(law_reference PRIVATE halleyvs::halleyvs nlohmann_json::nlohmann_json halleyvs_warnings)

set(hvs_py_env
  PYTHONPATH=${HALLEYVS_PYTHON_BUILD_DIR}
  PYTHONDONTWRITEBYTECODE=1
  HVS_DATA_DIR=${PROJECT_SOURCE_DIR}/data
  HVS_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  HVS_VISP_IMAGES_DIR=${HALLEYVS_VISP_IMAGES_DIR}
  HVS_LAW_REFERENCE=$<TARGET_FILE:law_reference>
  HVS_SERVO=$<$<TARGET_EXISTS:hvs-servo>:$<TARGET_FILE:hvs-servo>>
  HVS_SWEEP=$<$<TARGET_EXISTS:hvs-sweep>:$<TARGET_FILE:hvs-sweep>>)

# -p no:cacheprovider: pytest writes nothing into the source tree.
foreach(topic features laws errors servo reach_task pose simulation examples dot_tracker edges)
  add_test(NAME python.${topic}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${topic}.py
            --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp_${topic})
  set_tests_properties(python.${topic} PROPERTIES LABELS python ENVIRONMENT "${hvs_py_env}" TIMEOUT 600)
endforeach()

# The installed package, imported from a private prefix (as tests/consumer.cmake does for the C++ package).
add_test(NAME python.install
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install
          -DPYTHON=${Python3_EXECUTABLE} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install.cmake)
set_tests_properties(python.install PROPERTIES LABELS "python;install" TIMEOUT 600)

# The documented commands that run in seconds, rerun against the numbers their pages quote (tests/docs_commands.py).
if(TARGET hvs-fig2)
  add_test(NAME docs.commands
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/docs_commands.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/docs_commands)
  set_tests_properties(docs.commands PROPERTIES LABELS "python;docs" TIMEOUT 600)
endif()
