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
