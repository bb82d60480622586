# Trajectory limiter figures (JSON lines): µs per 23-joint update_rt() with an unchanged target,
# a new target every call from rest, and a new target every call from a moving state.
# Built, not run by ctest: <build>/bench/limiter/mtrf_bench_limiter [--samples N]
add_executable(mtrf_bench_limiter limiter_bench.cpp)
target_include_directories(mtrf_bench_limiter PRIVATE ${PROJECT_SOURCE_DIR}/rt_controller/include)
target_link_libraries(mtrf_bench_limiter PRIVATE mtrf::options)
