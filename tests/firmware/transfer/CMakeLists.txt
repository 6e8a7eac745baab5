# The transfer engine against a fake sink and source; the CRC-32 oracle is zlib's when the host has
# it (zlib1g-dev), else the bitwise one in the test (both checked against the catalogue value).
ftskill_add_cpputest(test_transfer SOURCES transfer_test.cpp LINK fw_transfer)
find_package(ZLIB QUIET)
if(ZLIB_FOUND)
  target_link_libraries(test_transfer PRIVATE ZLIB::ZLIB)
  target_compile_definitions(test_transfer PRIVATE FTSKILL_HAVE_ZLIB=1)
else()
  target_compile_definitions(test_transfer PRIVATE FTSKILL_HAVE_ZLIB=0)
endif()
