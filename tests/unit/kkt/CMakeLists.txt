target_sources(pitwall_unit_tests PRIVATE
  block_chain_kkt_test.cpp
  bordered_kkt_test.cpp
  dense_front_test.cpp
  ma27_bridge_test.cpp
  random_lto_kkt.cpp
)
