ftskill_add_cpputest(test_secoc SOURCES cmac_test.cpp authenticator_test.cpp LINK fw_secoc)
# Its own executable: it interposes the C library's allocator (allocation_test.cpp).
ftskill_add_cpputest(test_secoc_allocation SOURCES allocation_test.cpp LINK fw_secoc)
# The independent cross-check: python3-cryptography's AES-CMAC over the layout of docs/security.md
# against the firmware's authenticator (Debian's python, /usr/bin/python3, has the module).
add_executable(secoc_authenticator_frames authenticator_frames_main.cpp ${PROJECT_SOURCE_DIR}/ports/linux/contract_host.cpp)
target_link_libraries(secoc_authenticator_frames PRIVATE fw_secoc ftskill_warnings)
add_test(NAME secoc.authenticator_matches_python_cryptography
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/authenticator_crosscheck.py $<TARGET_FILE:secoc_authenticator_frames>)
