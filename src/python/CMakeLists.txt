# The Python package halleyvs: the compiled module halleyvs._halleyvs (pybind11) and the package's Python files.
# In the build tree it is assembled in ${PROJECT_BINARY_DIR}/python/halleyvs (PYTHONPATH=build/python); installed,
# in PREFIX/lib/python3/dist-packages/halleyvs, where Debian's python3 finds packages under a prefix.
set(HALLEYVS_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "PYTHONPATH of the package in the build tree")
set(HALLEYVS_PYTHON_INSTALL_DIR lib/python3/dist-packages)

# NO_EXTRAS: no LTO and no stripping (a shorter link on a shared 2-core machine; the module only converts arrays).
pybind11_add_module(halleyvs_python MODULE NO_EXTRAS
  module.cpp
  convert.cpp
  features.cpp
  laws.cpp
  servo.cpp
  reach_task.cpp
  pose.cpp
  simulation.cpp
  dot_tracker.cpp
)
# The core (features, laws, Servo, ReachTask, pose filter, bound) and the simulation (Scenario, run_servo, run_sweep).
target_link_libraries(halleyvs_python PRIVATE halleyvs::core halleyvs::simulation halleyvs_warnings)
# The installed module finds the installed library: from lib/python3/dist-packages/halleyvs to the library folder.
file(RELATIVE_PATH hvs_py_to_lib /prefix/${HALLEYVS_PYTHON_INSTALL_DIR}/halleyvs /prefix/${CMAKE_INSTALL_LIBDIR})
set_target_properties(halleyvs_python PROPERTIES
  OUTPUT_NAME _halleyvs
  LIBRARY_OUTPUT_DIRECTORY ${HALLEYVS_PYTHON_BUILD_DIR}/halleyvs
  INSTALL_RPATH "$ORIGIN/${hvs_py_to_lib}")

set(hvs_py_files halleyvs/__init__.py)
foreach(f IN LISTS hvs_py_files)
  configure_file(${f} ${HALLEYVS_PYTHON_BUILD_DIR}/${f} COPYONLY)
endforeach()

install(TARGETS halleyvs_python LIBRARY DESTINATION ${HALLEYVS_PYTHON_INSTALL_DIR}/halleyvs)
install(FILES ${hvs_py_files} DESTINATION ${HALLEYVS_PYTHON_INSTALL_DIR}/halleyvs)
