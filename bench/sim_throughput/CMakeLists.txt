add_executable(mtrf_bench_sim_throughput sim_throughput_bench.cpp)
target_compile_definitions(mtrf_bench_sim_throughput PRIVATE MTRF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(mtrf_bench_sim_throughput PRIVATE mtrf::rt_controller mtrf::sim_bridge mtrf::options)
