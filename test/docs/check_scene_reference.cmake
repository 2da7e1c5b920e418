# Fails when PAGE (docs/scene-reference.md) is not what MPS_RUN --scene-reference prints now.
# cmake -DMPS_RUN=... -DPAGE=... -DOUT=... -P check_scene_reference.cmake
execute_process(COMMAND ${MPS_RUN} --scene-reference OUTPUT_FILE ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mps_run --scene-reference failed (exit ${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT} ${PAGE} RESULT_VARIABLE differ)
if(NOT differ EQUAL 0)
  message(FATAL_ERROR "${PAGE} is stale (the key tables changed): regenerate it with\n"
                      "  build/devel/lib/mps_sim/mps_run --scene-reference > docs/scene-reference.md\n"
                      "(the new page: ${OUT})")
endif()
