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

# Large seeds (issue 24), made here rather than tracked (about 1 MB each): the scenario reader gets 100000 nested
# arrays and objects and 1-MB strings (a value, a key, an unterminated one), merge a part with a 1-MB field and a
# part of 15000 rows (about 1 MB) whose checksum is wrong. generated/<target>/ is a seed folder of the replays and of
# tests/fuzz/run-fuzz.sh.
set(hvs_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
string(REPEAT "[" 100000 deep)
file(WRITE ${hvs_gen}/scenario/deep-arrays.json "${deep}")
string(REPEAT "{\"a\":" 100000 deep)
file(WRITE ${hvs_gen}/scenario/deep-objects.json "${deep}")
string(REPEAT "x" 1000000 long)
file(WRITE ${hvs_gen}/scenario/long-value.json "{\"depth\": \"${long}\"}")
file(WRITE ${hvs_gen}/scenario/long-key.json "{\"${long}\": 1}")
file(WRITE ${hvs_gen}/scenario/long-unterminated.json "{\"description\": \"${long}")
set(hvs_head "# hvs-sweep 1; runs 40000; laws D,Ki; radii_mm 1; angles_deg 0.5; poses 20000; seeds 1; seed 1\n")
set(hvs_csv_header "run,shell,radius_mm,angle_deg,pose,seed,law,status,iterations,t_err_mm,r_err_deg,e_px,")
string(APPEND hvs_csv_header "peak_v_mps,peak_w_dps,rank6_s,saturated_iterations\n")
file(WRITE ${hvs_gen}/sweep_merge/long-field "${hvs_head}# shard 1/2\n${hvs_csv_header}0,0,1,0.5,0,0,D,converged,9,${long}\n")
set(rows "")
foreach(k RANGE 0 14999)
  math(EXPR run "2 * ${k}")
  string(APPEND rows "${run},0,1,0.5,${k},0,D,converged,1500,0.5,0.05,0.08,0.01,0.5,60,0\n")
endforeach()
file(WRITE ${hvs_gen}/sweep_merge/long-part
     "${hvs_head}# shard 1/2\n${hvs_csv_header}${rows}# end of shard 1/2: 15000 rows, fnv1a64 0000000000000000\n")

foreach(t IN LISTS hvs_fuzz_targets)
  if(HALLEYVS_FUZZ)
    set(exe fuzz_${t})
    add_executable(${exe} fuzz_${t}.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe fuzz_replay_${t})
    add_executable(${exe} fuzz_${t}.cpp replay_main.cpp)
    set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    if(EXISTS ${hvs_gen}/${t})
      list(APPEND seeds ${hvs_gen}/${t})
    endif()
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
