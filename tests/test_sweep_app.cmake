# ctest driver of hvs-sweep: a small sweep gives the same CSV with 1 and 2 threads and as 3 merged shards
# (byte for byte), the summary and plots are written, progress goes to stderr, and merge refuses a missing
# part, an overlap, parts of another --shards, a truncated part and a part of another sweep (exit 2, one line,
# nothing written); a small sweep of the centered circle runs and
# gives the same CSV with 1 and 2 threads. Arguments: -DSWEEP= -DWORK= -DDATA= (the data folder) [-DPLOT=ON]
cmake_minimum_required(VERSION 3.16)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(small --laws D,Ki --radii-mm 1,5 --angles-deg 0.5 --poses 2 --seeds 2 --max-iterations 260 --seed 5 --no-plot)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_err "${err}" PARENT_SCOPE)
  message("${out}")
endfunction()
function(same a b)
  file(READ ${a} ta)
  file(READ ${b} tb)
  if(NOT ta STREQUAL tb)
    message(FATAL_ERROR "${a} and ${b} differ")
  endif()
endfunction()

run(${SWEEP} --help)
run(${SWEEP} ${small} --threads 1 --output ${WORK}/one.csv)
if(NOT last_err MATCHES "hvs-sweep: 16 / 16 runs")
  message(FATAL_ERROR "no final progress line on stderr: ${last_err}")
endif()
run(${SWEEP} ${small} --threads 2 --output ${WORK}/two.csv)
same(${WORK}/one.csv ${WORK}/two.csv)
same(${WORK}/one-summary.csv ${WORK}/two-summary.csv)
foreach(i 1 2 3)
  run(${SWEEP} ${small} --threads 2 --shard ${i}/3 --output ${WORK}/part${i}.csv)
endforeach()
set(plot --no-plot)
if(PLOT)
  set(plot)
endif()
run(${SWEEP} merge ${WORK}/part3.csv ${WORK}/part1.csv ${WORK}/part2.csv --output ${WORK}/merged.csv ${plot})
same(${WORK}/one.csv ${WORK}/merged.csv)
same(${WORK}/one-summary.csv ${WORK}/merged-summary.csv)
if(PLOT)
  foreach(f merged-rate.png merged-errors.png)
    if(NOT EXISTS ${WORK}/${f})
      message(FATAL_ERROR "merge did not write ${f}")
    endif()
  endforeach()
endif()
file(STRINGS ${WORK}/one.csv lines)
list(LENGTH lines n)
if(NOT n EQUAL 18) # metadata, header, 2 shells x 2 poses x 2 seeds x 2 laws
  message(FATAL_ERROR "one.csv: expected 18 lines, got ${n}")
endif()

# Refusals: exit 2, one line on stderr naming the problem, no output file.
function(refuse expect)
  execute_process(COMMAND ${SWEEP} merge ${ARGN} --output ${WORK}/refused.csv --no-plot
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(STRIP "${err}" line)
  if(NOT rc EQUAL 2 OR line MATCHES "\n" OR NOT line MATCHES "${expect}" OR EXISTS ${WORK}/refused.csv)
    message(FATAL_ERROR "merge ${ARGN}: expected exit 2 and one line matching '${expect}', got ${rc}:\n${err}")
  endif()
  message("ok: ${line}")
endfunction()
refuse("missing shard 2/3" ${WORK}/part1.csv ${WORK}/part3.csv)
refuse("overlap: .*part2.csv and .*part2.csv are both shard 2/3" ${WORK}/part1.csv ${WORK}/part2.csv
       ${WORK}/part2.csv ${WORK}/part3.csv)
refuse("one.csv: not a shard file" ${WORK}/one.csv)
refuse("none.csv: cannot read the file" ${WORK}/none.csv)
# --shards: the parts must be parts of the job array's size; a corrupt (truncated) part; a part of another sweep.
refuse("part1.csv: shard 1/3, but --shards is 4 \\(the size of the job array\\)" ${WORK}/part1.csv ${WORK}/part2.csv
       ${WORK}/part3.csv --shards 4)
refuse("--shards: must be an integer in .1, 1000000., got 0" ${WORK}/part1.csv --shards 0)
file(READ ${WORK}/part2.csv text)
string(LENGTH "${text}" n)
math(EXPR n "${n} - 40")
string(SUBSTRING "${text}" 0 ${n} text)
file(WRITE ${WORK}/cut2.csv "${text}")
refuse("cut2.csv: the last line has no newline \\(a truncated file\\?\\)" ${WORK}/part1.csv ${WORK}/cut2.csv
       ${WORK}/part3.csv)
string(REGEX REPLACE "\n[^\n]*$" "\n" text "${text}")
file(WRITE ${WORK}/short2.csv "${text}")
refuse("short2.csv: no last line '# end of shard 2/3: [.][.][.]' after the rows: the part was not completed"
       ${WORK}/part1.csv ${WORK}/short2.csv ${WORK}/part3.csv)
string(REGEX REPLACE "\n[^\n]*\n$" "\n" text "${text}")
file(WRITE ${WORK}/shorter2.csv "${text}")
refuse("shorter2.csv: line [0-9]+: run [0-9]+ is missing, the file ends after [0-9]+ rows of the shard's [0-9]+ "
       ${WORK}/part1.csv ${WORK}/shorter2.csv ${WORK}/part3.csv)
# A part whose rows were changed (issue 24): a law name edited, a final error edited.
file(READ ${WORK}/part2.csv text)
string(REPLACE ",Ki," ",C," edited "${text}")
file(WRITE ${WORK}/edited2.csv "${edited}")
refuse("edited2.csv: line [0-9]+: run [0-9]+ has law Ki in this sweep, the row says 'C' \\(the row is not this sweep's\\)"
       ${WORK}/part1.csv ${WORK}/edited2.csv ${WORK}/part3.csv)
string(REGEX REPLACE "(\n[0-9]+,[0-9]+,[^,]*,[^,]*,[0-9]+,[0-9]+,[A-Za-z]+,[a-z-]+,[0-9]+,)[^,]*" "\\1123.25" edited
       "${text}")
file(WRITE ${WORK}/altered2.csv "${edited}")
refuse("altered2.csv: line [0-9]+: '# end of shard 2/3: .*': the part was changed after hvs-sweep wrote it"
       ${WORK}/part1.csv ${WORK}/altered2.csv ${WORK}/part3.csv)
set(other --laws D,Ki --radii-mm 1,5 --angles-deg 0.5 --poses 2 --seeds 2 --max-iterations 260 --seed 6 --no-plot)
run(${SWEEP} ${other} --threads 2 --shard 2/3 --output ${WORK}/other2.csv)
refuse("other2.csv: a different sweep from .*part1.csv" ${WORK}/part1.csv ${WORK}/other2.csv ${WORK}/part3.csv)

# The circle target (numerical L and H at every iteration): a small sweep, deterministic across threads.
set(circle --scenario ${DATA}/centered-circle.json --laws C,Ki,KiDLS --radii-mm 2 --angles-deg 0.5 --poses 2
    --max-iterations 60 --seed 5 --no-plot)
run(${SWEEP} ${circle} --threads 1 --output ${WORK}/circle1.csv)
run(${SWEEP} ${circle} --threads 2 --output ${WORK}/circle2.csv)
same(${WORK}/circle1.csv ${WORK}/circle2.csv)
file(STRINGS ${WORK}/circle1.csv rows)
list(LENGTH rows n)
if(NOT n EQUAL 8) # the "# hvs-sweep" line, the header, 3 laws x 2 poses
  message(FATAL_ERROR "circle sweep: expected 8 lines, got ${n}")
endif()
