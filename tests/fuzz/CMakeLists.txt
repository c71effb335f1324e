# libFuzzer targets for what reads untrusted bytes (share/docs/verification.md, "Fuzzing"): built with -DSTRAND_FUZZ=ON
# and clang; tests/fuzz/run.sh runs them.
foreach(target config formula set checkpoint plugin)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE strand::kernel)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_checkpoint PRIVATE ZLIB::ZLIB)  # (it mends the header's crc32)
