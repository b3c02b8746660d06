add_subdirectory(pelletdem)
