# mbedTLS for both builds (docs/security.md, "Crypto from mbedTLS"): the target ftskill_mbedcrypto.
#
#   host:  Debian's libmbedcrypto (libmbedtls-dev, 2.28.3), as packaged.
#   board: the same version's sources, from Debian's source package (cmake/fetch-mbedtls-source.sh,
#          run by cmake/install-deps.sh, unpacks it to build/third_party/mbedtls-VERSION), compiled
#          freestanding: only the modules AES-CMAC needs, with firmware/secoc/mbedtls_board_config.h.
set(FTSKILL_MBEDTLS_VERSION 2.28.3)

if(FTSKILL_HOST)
  find_path(MBEDTLS_INCLUDE_DIR mbedtls/cmac.h)
  find_library(MBEDCRYPTO_LIBRARY mbedcrypto)
  if(NOT MBEDTLS_INCLUDE_DIR OR NOT MBEDCRYPTO_LIBRARY)
    message(FATAL_ERROR "libmbedcrypto not found: install libmbedtls-dev (cmake/install-deps.sh does)")
  endif()
  file(STRINGS ${MBEDTLS_INCLUDE_DIR}/mbedtls/version.h version_line REGEX "#define MBEDTLS_VERSION_STRING +\"")
  string(REGEX REPLACE ".*\"([0-9.]+)\".*" "\\1" host_version "${version_line}")
  if(NOT host_version STREQUAL FTSKILL_MBEDTLS_VERSION)
    message(FATAL_ERROR "libmbedtls-dev is ${host_version}; the board build compiles ${FTSKILL_MBEDTLS_VERSION}: both must be the same")
  endif()
  add_library(ftskill_mbedcrypto INTERFACE)
  target_include_directories(ftskill_mbedcrypto SYSTEM INTERFACE ${MBEDTLS_INCLUDE_DIR})
  target_link_libraries(ftskill_mbedcrypto INTERFACE ${MBEDCRYPTO_LIBRARY})
  return()
endif()

set(FTSKILL_MBEDTLS_SOURCE_DIR "${PROJECT_SOURCE_DIR}/build/third_party/mbedtls-${FTSKILL_MBEDTLS_VERSION}"
    CACHE PATH "mbedTLS sources the board build compiles (unpacked by cmake/fetch-mbedtls-source.sh)")
if(NOT EXISTS ${FTSKILL_MBEDTLS_SOURCE_DIR}/library/cmac.c)
  message(FATAL_ERROR "mbedTLS ${FTSKILL_MBEDTLS_VERSION} sources not found in ${FTSKILL_MBEDTLS_SOURCE_DIR}: "
                      "run cmake/install-deps.sh (it fetches Debian's source package)")
endif()
set(modules aes cipher cipher_wrap cmac platform platform_util memory_buffer_alloc)
list(TRANSFORM modules PREPEND ${FTSKILL_MBEDTLS_SOURCE_DIR}/library/)
list(TRANSFORM modules APPEND .c)
add_library(ftskill_mbedcrypto STATIC ${modules})
# The library's own headers are SYSTEM for our code (its warnings are not ours); its sources are
# built without our -Werror set.
target_include_directories(ftskill_mbedcrypto SYSTEM PUBLIC ${FTSKILL_MBEDTLS_SOURCE_DIR}/include)
target_include_directories(ftskill_mbedcrypto PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
target_compile_definitions(ftskill_mbedcrypto PUBLIC "MBEDTLS_CONFIG_FILE=\"secoc/mbedtls_board_config.h\"")
# Every allocator mbedTLS is given goes through firmware/secoc/crypto_memory_board.cpp, which
# counts each allocation and refuses those after boot (docs/security.md, "No heap after boot").
target_link_options(ftskill_mbedcrypto INTERFACE -Wl,--wrap=mbedtls_platform_set_calloc_free)
