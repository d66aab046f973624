# Fails when the seed corpus in the tree differs from what fuzz_seed_corpus writes.
#   cmake -DGENERATOR=exe -DOUT=dir -DTREE=dir -P seed_corpus_check.cmake
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${GENERATOR} ${OUT} RESULT_VARIABLE code)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "fuzz_seed_corpus exited with ${code}")
endif()
file(GLOB_RECURSE written RELATIVE ${OUT} ${OUT}/*)
file(GLOB_RECURSE kept RELATIVE ${TREE} ${TREE}/*)
list(SORT written)
list(SORT kept)
if(NOT written STREQUAL kept)
  message(FATAL_ERROR "seed corpus files differ: written ${written}, in the tree ${kept}; "
                      "rewrite with: fuzz_seed_corpus test/fuzz/corpus")
endif()
foreach(name IN LISTS written)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/${name} ${TREE}/${name}
                  RESULT_VARIABLE differs)
  if(differs)
    message(FATAL_ERROR "seed corpus file ${name} is out of date; rewrite with: fuzz_seed_corpus test/fuzz/corpus")
  endif()
endforeach()
