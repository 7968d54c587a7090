/* CRC-16/CCITT-FALSE of docs/protocol.md: polynomial 0x1021, initial value 0xFFFF, no reflection,
 * no final XOR; the check value of the nine bytes "123456789" is 0x29B1. Bitwise (no 512-byte
 * table in a chip's flash), one byte at a time, so that a reply is checksummed while it streams
 * out. */
#ifndef DTG_FW_CRC_H
#define DTG_FW_CRC_H

#include <stddef.h>
#include <stdint.h>

#define FW_CRC16_INIT 0xFFFFu

uint16_t fw_crc16_update(uint16_t crc, uint8_t byte);
uint16_t fw_crc16(const void* data, size_t bytes);

#endif
