add_subdirectory(track)
add_subdirectory(vehicle)
add_subdirectory(model)
add_subdirectory(lto)
