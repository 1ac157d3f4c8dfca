# Micro-benchmarks (Google Benchmark). Run: build/bench/noisevsl_bench, build/bench/noisevsl_run_bench
find_package(benchmark REQUIRED)
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
list(FILTER srcs EXCLUDE REGEX "/run_bench\\.cc$")
if(srcs)
  add_executable(noisevsl_bench ${srcs})
  target_link_libraries(noisevsl_bench PRIVATE noisevsl_core benchmark::benchmark benchmark::benchmark_main)
endif()
# Receiver sample and stability tracker (experiment layer, in noisevsl_sumo).
if(NOISEVSL_WITH_SUMO)
  add_executable(noisevsl_run_bench run_bench.cc)
  target_link_libraries(noisevsl_run_bench PRIVATE noisevsl_sumo benchmark::benchmark benchmark::benchmark_main)
endif()
