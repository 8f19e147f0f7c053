# Fuzz targets for every reader. With -DVKG_FUZZ=ON (clang; tools/fuzz.sh) each is a
# libFuzzer binary fuzz_<name>; in every build each also replays its stored inputs
# (tests/corpus/<name>/: seeds and every input that once found a bug) as the ctest entry
# fuzz_replay_<name>.
set(fuzz_targets npy:vkg_io npz:vkg_io model:vkg_body motion:vkg_body audio:vkg_audio
    safetensors:vkg_io checkpoint:vkg_gesture openpose:vkg_fitting speaker:vkg_speaker)
foreach(entry ${fuzz_targets})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 lib)
  add_executable(fuzz_replay_${name} fuzz_${name}.cpp replay_main.cpp)
  vkg_target_defaults(fuzz_replay_${name})
  target_link_libraries(fuzz_replay_${name} PRIVATE ${lib})
  add_test(NAME fuzz_replay_${name}
           COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/../corpus/${name})
  if(VKG_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    vkg_target_defaults(fuzz_${name})
    target_link_libraries(fuzz_${name} PRIVATE ${lib})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
