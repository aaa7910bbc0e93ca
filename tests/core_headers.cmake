# ctest driver: every header of the core (include/halleyvs/*.h) includes neither a simulation header
# (<halleyvs/simulation/...>) nor nlohmann-json, and the simulation's headers are all under simulation/.
# Argument: -DINCLUDE_DIR=<source>/include/halleyvs
file(GLOB core_headers ${INCLUDE_DIR}/*.h)
list(LENGTH core_headers n)
if(n LESS 10)
  message(FATAL_ERROR "expected the core's headers in ${INCLUDE_DIR}, found ${n}")
endif()
foreach(h IN LISTS core_headers)
  file(STRINGS ${h} lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS lines)
    if(line MATCHES "halleyvs/simulation/|nlohmann")
      message(FATAL_ERROR "${h}: the core includes the simulation: ${line}")
    endif()
  endforeach()
endforeach()
message("${n} core headers, none includes the simulation or nlohmann-json")
