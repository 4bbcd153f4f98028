add_subdirectory(regress)
add_subdirectory(cli)
add_subdirectory(car)
