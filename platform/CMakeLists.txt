# platform/: the interfaces between the firmware core and the hardware. Header-only, depends on
# nothing but the C++ freestanding headers.
add_library(platform INTERFACE)
target_include_directories(platform INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
