# Fuzz targets (one .cpp each, LLVMFuzzerTestOneInput), their seed corpora (corpus/<target>/) and dictionaries
# (<target>.dict).
#  - HALLEYVS_FUZZ=ON (clang, its own build folder; see tests/run.sh --fuzz): fuzz_<target>, linked with libFuzzer.
#  - Otherwise (the ctest suite): fuzz_replay_<target>, the same target with replay_main.cpp, and the ctest
#    fuzz.replay.<target> that runs it over the whole corpus (under ASan and UBSan in the sanitized build).
set(hvs_fuzz_targets scenario sweep_merge)
if(HALLEYVS_FUZZ OR HALLEYVS_BUILD_APPS)
  list(APPEND hvs_fuzz_targets servo_options fig2_options sweep_options)
endif()
set(HVS_FUZZ_TARGETS ${hvs_fuzz_targets} PARENT_SCOPE)

foreach(t IN LISTS hvs_fuzz_targets)
  if(HALLEYVS_FUZZ)
    set(exe fuzz_${t})
    add_executable(${exe} fuzz_${t}.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe fuzz_replay_${t})
    add_executable(${exe} fuzz_${t}.cpp replay_main.cpp)
    set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    if(t STREQUAL "scenario")
      list(APPEND seeds ${PROJECT_SOURCE_DIR}/data) # every file in data/ is a seed of the scenario reader
    endif()
    add_test(NAME fuzz.replay.${t} COMMAND ${exe} ${seeds} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(fuzz.replay.${t} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
  target_link_libraries(${exe} PRIVATE halleyvs::halleyvs halleyvs_warnings)
  if(t MATCHES "_options$")
    target_link_libraries(${exe} PRIVATE CLI11::CLI11)
  endif()
endforeach()
