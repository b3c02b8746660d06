add_subdirectory(bond/timoshenko_beam)
add_subdirectory(contact/hertz_mindlin)
add_subdirectory(geometry/plane)
add_subdirectory(packing/lattice)
