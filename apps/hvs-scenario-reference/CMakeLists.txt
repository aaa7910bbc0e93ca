add_executable(hvs-scenario-reference main.cpp)
target_link_libraries(hvs-scenario-reference PRIVATE halleyvs::halleyvs halleyvs_warnings)
# Regenerates data/scenario.schema.json and docs/scenario.md from the table of keys (tests compare them).
add_custom_target(scenario-reference
  COMMAND hvs-scenario-reference schema ${PROJECT_SOURCE_DIR}/data/scenario.schema.json
  COMMAND hvs-scenario-reference page ${PROJECT_SOURCE_DIR}/docs/scenario.md
  COMMENT "Writing data/scenario.schema.json and docs/scenario.md from the table of scenario keys")
