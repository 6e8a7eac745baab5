# firmware/: the portable core. Every sub-folder with a CMakeLists.txt is a module; each declares
# itself with ftskill_firmware_module() (cmake/ftskill.cmake), which gives it only the platform
# and firmware include roots: drivers/ and ports/ are not reachable from here.
ftskill_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR})
