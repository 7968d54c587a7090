#include "fw_out.h"

#include "fw_crc.h"

static void Raw(fw_out* out, uint8_t byte) { out->put(out->context, byte); }

void fw_out_begin(fw_out* out) { out->crc = FW_CRC16_INIT; }

void fw_out_block_begin(fw_out* out, uint32_t data_bytes) {
  char digits[11];
  uint8_t n = 0;
  do {
    digits[n++] = (char)('0' + data_bytes % 10u);
    data_bytes /= 10u;
  } while (data_bytes);
  /* the header is not covered by the CRC: only DATA is */
  Raw(out, '#');
  Raw(out, (uint8_t)('0' + n));
  while (n) Raw(out, (uint8_t)digits[--n]);
  out->crc = FW_CRC16_INIT;
}

void fw_out_byte(fw_out* out, uint8_t byte) {
  out->crc = fw_crc16_update(out->crc, byte);
  Raw(out, byte);
}

void fw_out_bytes(fw_out* out, const uint8_t* bytes, uint16_t count) {
  uint16_t i;
  for (i = 0; i < count; ++i) fw_out_byte(out, bytes[i]);
}

void fw_out_text(fw_out* out, const char* text) {
  while (*text) fw_out_byte(out, (uint8_t)*text++);
}

void fw_out_flash(fw_out* out, const char* flash_text) {
  uint8_t c;
  while ((c = FW_FLASH_BYTE(flash_text)) != 0) {
    fw_out_byte(out, c);
    ++flash_text;
  }
}

void fw_out_u64(fw_out* out, uint64_t value) {
  char digits[20];
  uint8_t n = 0;
  do {
    digits[n++] = (char)('0' + (uint8_t)(value % 10u));
    value /= 10u;
  } while (value);
  while (n) fw_out_byte(out, (uint8_t)digits[--n]);
}

void fw_out_i32(fw_out* out, int32_t value) {
  if (value < 0) {
    fw_out_byte(out, '-');
    fw_out_u64(out, (uint64_t)0u - (uint64_t)(int64_t)value);
  } else {
    fw_out_u64(out, (uint64_t)value);
  }
}

void fw_out_fixed9(fw_out* out, uint64_t value, uint32_t scale) {
  /* the fraction's nine digits: (remainder * 10^9) / scale, rounded half up as printf would for
   * the exact quotient; remainder < scale <= 2^32, so the product fits 64 bits */
  uint64_t whole = value / scale;
  const uint64_t remainder = value % scale;
  uint64_t nano = (remainder * 1000000000u + scale / 2u) / scale;
  char digits[9];
  uint8_t i;
  if (nano >= 1000000000u) {
    nano -= 1000000000u;
    ++whole;
  }
  fw_out_u64(out, whole);
  fw_out_byte(out, '.');
  for (i = 0; i < 9; ++i) {
    digits[8 - i] = (char)('0' + (uint8_t)(nano % 10u));
    nano /= 10u;
  }
  for (i = 0; i < 9; ++i) fw_out_byte(out, (uint8_t)digits[i]);
}

void fw_out_le64(fw_out* out, uint64_t value) {
  uint8_t i;
  for (i = 0; i < 8; ++i) {
    fw_out_byte(out, (uint8_t)(value & 0xFFu));
    value >>= 8;
  }
}

void fw_out_end(fw_out* out) {
  static const char kHex[] FW_FLASH = "0123456789ABCDEF";
  const uint16_t crc = out->crc;
  int8_t shift;
  Raw(out, '*');
  for (shift = 12; shift >= 0; shift -= 4) Raw(out, FW_FLASH_BYTE(&kHex[(crc >> shift) & 0xFu]));
  Raw(out, '\n');
}
