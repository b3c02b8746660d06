# An out-of-tree pelletdem plugin: copy this folder, rename the model, build against an
# installed pelletdem (cmake -DCMAKE_PREFIX_PATH=<pelletdem prefix>) and `cmake --install`
# it: pelletdem_add_plugin installs the library into DESTINATION (here the prefix itself;
# the default is <prefix>/lib/pelletdem/plugins), a directory to list in PELLETDEM_PLUGIN_PATH.
cmake_minimum_required(VERSION 3.25)
project(pelletdem_linear_brittle LANGUAGES CXX)
find_package(pelletdem 0.1 REQUIRED)
pelletdem_add_plugin(NAME linear_brittle
  SOURCES linear_brittle.cpp
  SCHEMAS ${CMAKE_CURRENT_SOURCE_DIR}/linear_brittle.schema.json
  DESTINATION .)
