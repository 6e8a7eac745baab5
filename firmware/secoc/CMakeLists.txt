# firmware/secoc: AES-128-CMAC from mbedTLS (cmake/mbedtls.cmake: Debian's libmbedcrypto on the
# host, the same version's sources on the board) and the SecOC authenticator and verifier.
if(FTSKILL_BOARD)
  set(crypto_memory crypto_memory_board.cpp)
else()
  set(crypto_memory crypto_memory_host.cpp)
endif()
ftskill_firmware_module(secoc SOURCES cmac.cpp authenticator.cpp ${crypto_memory} DEPENDS core)
target_link_libraries(fw_secoc PUBLIC ftskill_mbedcrypto)
