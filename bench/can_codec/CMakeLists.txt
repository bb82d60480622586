# Google Benchmark of the joint-protocol codec for a full 23-joint cycle (reference layout).
# Built, not run by ctest: build-hw/bench/can_codec/mtrf_bench_can_codec
add_executable(mtrf_bench_can_codec can_codec_bench.cpp)
target_link_libraries(mtrf_bench_can_codec PRIVATE mtrf::hw benchmark::benchmark mtrf::options)
