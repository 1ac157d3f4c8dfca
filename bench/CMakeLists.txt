# Micro-benchmarks (Google Benchmark). Run: build/bench/noisevsl_bench, build/bench/noisevsl_run_bench;
# build/bench/noisevsl_libsumo_floor is the libsumo floor of bench/overhead.sh.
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
  target_link_libraries(noisevsl_run_bench PRIVATE noisevsl_core benchmark::benchmark benchmark::benchmark_main)
  # The libsumo floor of bench/overhead.sh: libsumo stepping alone.
  find_package(SUMO REQUIRED PATHS /usr/share/sumo/cmake NO_DEFAULT_PATH)
  add_executable(noisevsl_libsumo_floor libsumo_floor.cc)
  target_link_libraries(noisevsl_libsumo_floor PRIVATE noisevsl_options SUMO::libsumocpp)
endif()
