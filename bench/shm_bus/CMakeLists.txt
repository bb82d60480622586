# Two-process ShmBus figures (JSON lines): lockstep round-trip latency, full-cycle rate and
# free-running throughput. Built, not run by ctest: build-hw/bench/shm_bus/mtrf_bench_shm_bus
add_executable(mtrf_bench_shm_bus shm_bus_bench.cpp)
target_link_libraries(mtrf_bench_shm_bus PRIVATE mtrf::hw mtrf::options)
