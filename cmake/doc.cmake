# `cmake --build build --target doc`: the API reference, Doxygen HTML from the comments of the public headers, in
# build/doc/html/index.html. Any Doxygen warning (an undocumented public name, a bad command) fails the target.
find_package(Doxygen)
if(DOXYGEN_FOUND)
  set(DOXYGEN_PROJECT_NAME "halleyvs")
  set(DOXYGEN_PROJECT_NUMBER "${PROJECT_VERSION}")
  set(DOXYGEN_PROJECT_BRIEF "${PROJECT_DESCRIPTION}")
  set(DOXYGEN_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/doc")
  set(DOXYGEN_STRIP_FROM_PATH "${PROJECT_SOURCE_DIR}/include" "${PROJECT_BINARY_DIR}/include")
  set(DOXYGEN_STRIP_FROM_INC_PATH "${PROJECT_SOURCE_DIR}/include" "${PROJECT_BINARY_DIR}/include")
  set(DOXYGEN_GENERATE_LATEX NO)
  set(DOXYGEN_QUIET YES)
  set(DOXYGEN_WARN_IF_UNDOCUMENTED YES)
  set(DOXYGEN_WARN_NO_PARAMDOC NO)
  set(DOXYGEN_WARN_AS_ERROR FAIL_ON_WARNINGS) # all warnings listed, then a non-zero exit
  set(DOXYGEN_EXTRACT_STATIC YES)
  set(DOXYGEN_SORT_MEMBER_DOCS NO)            # members in the order of the header
  doxygen_add_docs(doc "${PROJECT_SOURCE_DIR}/include/halleyvs" "${PROJECT_BINARY_DIR}/include/halleyvs/version.h"
                   COMMENT "Doxygen HTML of the public headers in ${PROJECT_BINARY_DIR}/doc/html")
endif()
