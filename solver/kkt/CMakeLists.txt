target_sources(pitwall_solver PRIVATE
  block_chain_kkt.cpp
  bordered_kkt.cpp
  dense_front.cpp
  lto_kkt_layout.cpp
  ma27_bridge.cpp
)
