# Structured QP solver (OCP-QP, Riccati-based interior point) for MPC-Curv. Header-only
# templates on the stage dimensions; only the status names are compiled here.
target_sources(pitwall_solver PRIVATE
  ocp_qp_status.cpp
)
