# Component target: see README.md in this folder.
add_library(mtrf_hw
  src/budget.cpp
  src/bus.cpp
  src/capture.cpp
  src/capture_tap.cpp
  src/codec.cpp
  src/frame.cpp
  src/frame_ring.cpp
  src/layout.cpp
  src/loopback_bus.cpp
  src/open_bus.cpp
  src/protocol.cpp
  src/reference_layout.cpp
  src/shm_bus.cpp
  src/socketcan_bus.cpp
)
add_library(mtrf::hw ALIAS mtrf_hw)
target_include_directories(mtrf_hw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# shm_open/mmap (librt is part of glibc >= 2.34, kept for older systems) and pthread robust mutexes.
target_link_libraries(mtrf_hw PUBLIC Threads::Threads PRIVATE mtrf::options rt)

add_executable(mtrf_can_budget tools/can_budget.cpp)
target_link_libraries(mtrf_can_budget PRIVATE mtrf::hw mtrf::options)
