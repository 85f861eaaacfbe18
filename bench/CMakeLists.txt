# Benchmarks (Google Benchmark). Timings are never asserted in tests; compare ratios
# taken side by side in one run.
find_package(benchmark REQUIRED)
add_executable(element_kernels_bench element_kernels_bench.cpp)
target_link_libraries(element_kernels_bench PRIVATE shotdyn::models benchmark::benchmark shotdyn_warnings)
