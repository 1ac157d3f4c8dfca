# Micro-benchmarks (Google Benchmark). Run: build/bench/noisevsl_bench
find_package(benchmark REQUIRED)
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
if(srcs)
  add_executable(noisevsl_bench ${srcs})
  target_link_libraries(noisevsl_bench PRIVATE noisevsl_core benchmark::benchmark benchmark::benchmark_main)
endif()
