add_executable(mtrf_bench_training_throughput training_throughput_bench.cpp)
target_compile_definitions(mtrf_bench_training_throughput PRIVATE
  MTRF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MTRF_SIM_BRIDGE="$<TARGET_FILE:sim_bridge>"
  MTRF_RT_CONTROLLER="$<TARGET_FILE:rt_controller>")
target_link_libraries(mtrf_bench_training_throughput PRIVATE mtrf::host mtrf::host_in_process mtrf::sac
  mtrf::robot_description mtrf::robot_bindings yaml-cpp CLI11::CLI11 mtrf::options)
add_dependencies(mtrf_bench_training_throughput sim_bridge rt_controller)
