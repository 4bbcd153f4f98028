# sources of solver/vehicle
target_sources(pitwall_solver PRIVATE
  corridor.cpp
  default_vehicle.cpp
  model_kind.cpp
  nearest_key.cpp
  plant_fields.cpp
  vehicle_error.cpp
  vehicle_json.cpp
  vehicle_schema.cpp
  vehicle_validation.cpp)
