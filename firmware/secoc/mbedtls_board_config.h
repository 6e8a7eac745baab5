/* firmware/secoc/mbedtls_board_config.h — the mbedTLS configuration of the board build
 * (MBEDTLS_CONFIG_FILE of cmake/mbedtls.cmake; the host links Debian's libmbedcrypto instead).
 *
 * Only what AES-128-CMAC needs: AES (tables in flash), the generic cipher layer, CMAC, and
 * platform memory served by mbedTLS's own allocator over a static buffer
 * (firmware/secoc/crypto_memory.hpp). No standard functions (so no calloc, free, printf or exit
 * reach the image), no file system, no entropy, no time, no threading. */
#ifndef FTSKILL_MBEDTLS_BOARD_CONFIG_H
#define FTSKILL_MBEDTLS_BOARD_CONFIG_H

/* Ciphers and modes */
#define MBEDTLS_AES_C
#define MBEDTLS_AES_ROM_TABLES /* the 8 KiB of tables in flash, not computed into RAM at start */
#define MBEDTLS_CIPHER_C
#define MBEDTLS_CMAC_C

/* Platform: mbedtls_calloc and mbedtls_free go to the static buffer allocator; mbedtls_exit (only
 * reached when the allocator finds its buffer corrupt) to the one safe-state path. */
#define MBEDTLS_PLATFORM_C
#define MBEDTLS_PLATFORM_MEMORY
#define MBEDTLS_PLATFORM_NO_STD_FUNCTIONS
#define MBEDTLS_MEMORY_BUFFER_ALLOC_C
#define MBEDTLS_MEMORY_ALIGN_MULTIPLE 8
#define MBEDTLS_PLATFORM_EXIT_MACRO ftskill_mbedtls_exit
#ifdef __cplusplus
extern "C"
#endif
void ftskill_mbedtls_exit(int status);

#include "mbedtls/check_config.h"

#endif /* FTSKILL_MBEDTLS_BOARD_CONFIG_H */
