add_executable(pelletdem main.cpp bench.cpp)
target_link_libraries(pelletdem PRIVATE pelletdem::core spdlog::spdlog CLI11::CLI11)
set_target_properties(pelletdem PROPERTIES BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")
pelletdem_target_warnings(pelletdem)
