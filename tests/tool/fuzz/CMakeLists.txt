# libFuzzer targets of the tool's readers (RPR_LIBFUZZER, clang only): README.md beside this file.
find_package(nlohmann_json 3 REQUIRED)
foreach(target model_json csv)
  add_executable(rpr_fuzz_${target} fuzz_${target}.cpp)
  target_include_directories(rpr_fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(rpr_fuzz_${target} PRIVATE rpr::rpr nlohmann_json::nlohmann_json)
  target_compile_options(rpr_fuzz_${target} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined)
  target_link_options(rpr_fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
