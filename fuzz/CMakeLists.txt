# Fuzz targets: one LLVMFuzzerTestOneInput per reader of outside input. In the everyday build
# each links replay_main.cpp and `make test` runs it over its corpus and seeded mutations of it
# (ctest label `fuzz`); with AERIE_LIBFUZZER (clang, `make fuzz`) each links libFuzzer instead.
option(AERIE_LIBFUZZER "link the fuzz targets with libFuzzer (clang; see make fuzz)" OFF)

if(NOT AERIE_LIBFUZZER)
  add_library(aerie_fuzz_replay STATIC replay_main.cpp)
  target_link_libraries(aerie_fuzz_replay PRIVATE CLI11::CLI11 aerie_warnings)
endif()
add_custom_target(aerie_fuzz)

# aerie_fuzz_target(NAME LIBS...): NAME_fuzz from NAME_fuzz.cpp, corpus in corpus/NAME.
function(aerie_fuzz_target name)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE ${ARGN} aerie_warnings)
  target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name}_fuzz PRIVATE AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(aerie_fuzz ${name}_fuzz)
  if(AERIE_LIBFUZZER)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  else()
    target_link_libraries(${name}_fuzz PRIVATE aerie_fuzz_replay)
    add_test(NAME fuzz.${name}
             COMMAND ${name}_fuzz ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} --mutations 2000
                     --seed 1 --crash-file ${CMAKE_CURRENT_BINARY_DIR}/${name}.crash)
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
endfunction()

aerie_fuzz_target(lcm_messages aerie_protocol)
aerie_fuzz_target(rtcm_framer aerie_protocol)
aerie_fuzz_target(ntrip_answer aerie_groundstation)
aerie_fuzz_target(arena_geojson aerie_coverage)
aerie_fuzz_target(arena_yaml aerie_coverage)
aerie_fuzz_target(agent_params aerie_agent)
aerie_fuzz_target(fleet_config aerie_groundstation)
aerie_fuzz_target(scenario aerie_sim)
aerie_fuzz_target(http_request aerie_web)
