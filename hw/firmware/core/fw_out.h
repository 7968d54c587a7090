/* The reply side of docs/protocol.md, streamed: every byte goes to the board's transmitter as soon
 * as it is known and into the running CRC, so that a reply needs no buffer of its own (a block of
 * 1800 sample records is 57 KB; the chip has 8 KiB of SRAM).
 *
 *   line   fw_out_begin, payload bytes, fw_out_end            PAYLOAD*CCCC\n
 *   block  fw_out_block_begin(length), data bytes, fw_out_end  #NLLL<DATA>*CCCC\n, CRC of DATA
 *
 * Text in flash (the command table, the messages) is read through FW_FLASH_BYTE (fw_port.h). */
#ifndef DTG_FW_OUT_H
#define DTG_FW_OUT_H

#include <stdint.h>

#include "fw_port.h"

typedef struct fw_out {
  void (*put)(void* context, uint8_t byte); /* the transmitter; may wait for room */
  void* context;
  uint16_t crc;
} fw_out;

void fw_out_begin(fw_out* out);
void fw_out_block_begin(fw_out* out, uint32_t data_bytes);
void fw_out_byte(fw_out* out, uint8_t byte);
void fw_out_bytes(fw_out* out, const uint8_t* bytes, uint16_t count);
void fw_out_text(fw_out* out, const char* text);        /* RAM text, NUL-terminated */
void fw_out_flash(fw_out* out, const char* flash_text); /* flash text, NUL-terminated */
void fw_out_u64(fw_out* out, uint64_t value);
void fw_out_i32(fw_out* out, int32_t value);
/* value / scale with nine decimals, as "%.9f" prints it ("16.363636000"); scale <= 2^32 */
void fw_out_fixed9(fw_out* out, uint64_t value, uint32_t scale);
/* the little-endian bytes of a 64-bit value (a record's seq, a binary64 bit pattern) */
void fw_out_le64(fw_out* out, uint64_t value);
void fw_out_end(fw_out* out); /* *CCCC\n */

#endif
