/* Private: the 64-bit FNV-1a hash of a byte string, for the GA's design cache and the certify checkpoint's
 * checksum. Not cryptographic: it detects damage and spreads short keys, nothing more. */
#ifndef MSCR_CORE_HASH_H
#define MSCR_CORE_HASH_H

#include <stddef.h>
#include <stdint.h>

uint64_t mscr_hash_fnv1a(const void *data, size_t n);

#endif /* MSCR_CORE_HASH_H */
