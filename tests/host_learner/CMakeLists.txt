# Tests of host_learner (one file per source file it specifies; STYLE.md §5).
# Unit tests (gradient checks included) carry the label `unit`, the learning tests `learning`.
# Only this folder: `ctest --test-dir <build>/tests/host_learner` 
set(sac_unit_tests
  adam
  checkpoint
  crc32
  heap_tuning
  linear
  mlp
  policy_mailbox
  policy_snapshot
  relu
  replay_buffer
  rng
  sac_agent
  sac_config
  sac_learner
  squashed_gaussian
  threads
)
foreach(name ${sac_unit_tests})
  mtrf_add_gtest(sac_${name}_tests SOURCES ${name}_test.cpp LIBS mtrf::sac GTest::gmock yaml-cpp
                 LABELS unit)
  target_include_directories(sac_${name}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()

mtrf_add_gtest(sac_learning_tests SOURCES sac_learning_test.cpp LIBS mtrf::sac
               LABELS learning TIMEOUT 300)
target_include_directories(sac_learning_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Random network distillation, the perturbation task's novelty reward (mtrf::host).
mtrf_add_gtest(rnd_tests SOURCES rnd_test.cpp LIBS mtrf::host mtrf::sac GTest::gmock LABELS unit)
target_include_directories(rnd_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Training (issue 7): run folder, schedule of the methods, metrics, where a transition is stored.
foreach(name run_folder schedule run_metrics policies)
  mtrf_add_gtest(host_${name}_tests SOURCES ${name}_test.cpp LIBS mtrf::host yaml-cpp LABELS unit)
endforeach()
# The host's fault policy (checked against the CAN protocol's motor bits).
mtrf_add_gtest(host_fault_policy_tests SOURCES fault_policy_test.cpp LIBS mtrf::host mtrf::hw
               LABELS unit)

# scripts/plot-run (gnuplot run plots) on the synthetic runs in fixtures/plot_run/.
add_test(NAME plot_run_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plot_run_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_run_test PROPERTIES LABELS unit TIMEOUT 120)

# Task families pipe, lightbulb, basketball (src/host/family/<name>_family.cpp, issue 7).
foreach(name pipe lightbulb basketball)
  mtrf_add_gtest(host_${name}_family_tests SOURCES ${name}_family_test.cpp LIBS mtrf::host
                 LABELS unit)
endforeach()

# Task graph, family registry, valve and pincer families, CSV state tables (issue 7).
foreach(name task_graph valve_family pincer_arm_family pincer_family state_table)
  mtrf_add_gtest(host_${name}_tests SOURCES ${name}_test.cpp
                 LIBS mtrf::host mtrf::robot_description GTest::gmock LABELS unit)
endforeach()
# The graph / reward subcommands, run through the built host_learner binary.
mtrf_add_gtest(host_tools_tests SOURCES tools_test.cpp LIBS GTest::gmock LABELS unit)
add_dependencies(host_tools_tests host_learner)

# The robot link's report of the measured state when a run stops in FAULT (issue 9).
mtrf_add_gtest(host_robot_env_tests SOURCES robot_env_test.cpp
               LIBS mtrf::host mtrf::robot_description mtrf::robot_bindings GTest::gmock
               LABELS unit)

# Evaluation (issue 7): the start-state archive and the evaluator's statistics.
foreach(name state_archive evaluator)
  mtrf_add_gtest(host_${name}_tests SOURCES ${name}_test.cpp LIBS mtrf::host LABELS unit)
endforeach()
