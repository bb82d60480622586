# bench/sac_update: SAC update rate and batch-1 inference latency of mtrf::sac (JSON lines), and
# compare_pytorch.py, which runs it beside the same update in PyTorch. Built, not run by ctest.
add_executable(bench_sac_update sac_update_bench.cpp)
target_link_libraries(bench_sac_update PRIVATE mtrf::sac CLI11::CLI11 mtrf::options)
