# irpos_yaml: table-driven YAML config reading (unknown keys and bad values named by their
# dotted path), shared by irpos-service's and irpos-can-bridge's configs.
find_package(yaml-cpp REQUIRED)
add_library(irpos_yaml src/table.cpp)
add_library(irpos::yaml ALIAS irpos_yaml)
target_include_directories(irpos_yaml PUBLIC include)
target_link_libraries(irpos_yaml PUBLIC yaml-cpp PRIVATE irpos_common irpos_warnings)
