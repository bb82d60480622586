# hw tests: one file per hw/src file it specifies (STYLE.md §5). All stop by themselves within
# seconds; two-process ShmBus tests fork and bound every wait.
mtrf_add_gtest(hw_codec_test SOURCES codec_test.cpp LIBS mtrf::hw LABELS unit TIMEOUT 30)
mtrf_add_gtest(hw_layout_test SOURCES layout_test.cpp LIBS mtrf::hw LABELS unit TIMEOUT 30)
mtrf_add_gtest(hw_budget_test SOURCES budget_test.cpp LIBS mtrf::hw LABELS unit TIMEOUT 30)
mtrf_add_gtest(hw_loopback_bus_test SOURCES loopback_bus_test.cpp LIBS mtrf::hw LABELS unit
               TIMEOUT 30)
mtrf_add_gtest(hw_shm_bus_test SOURCES shm_bus_test.cpp LIBS mtrf::hw LABELS integration
               TIMEOUT 60)
mtrf_add_gtest(hw_socketcan_bus_test SOURCES socketcan_bus_test.cpp LIBS mtrf::hw LABELS integration
               TIMEOUT 30)
mtrf_add_gtest(hw_capture_test SOURCES capture_test.cpp LIBS mtrf::hw LABELS unit TIMEOUT 30)
mtrf_add_gtest(hw_capture_tap_test SOURCES capture_tap_test.cpp LIBS mtrf::hw LABELS unit
               TIMEOUT 30)
mtrf_add_gtest(hw_open_bus_test SOURCES open_bus_test.cpp LIBS mtrf::hw LABELS unit TIMEOUT 30)
# Overrides global operator new/malloc: its own executable.
mtrf_add_gtest(hw_rt_allocation_test SOURCES rt_allocation_test.cpp LIBS mtrf::hw LABELS unit
               TIMEOUT 60)
