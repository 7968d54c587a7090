#include "fw_crc.h"

#include "fw_port.h"

uint16_t fw_crc16_update(uint16_t crc, uint8_t byte) {
#ifdef FW_PORT_CRC16_UPDATE
  /* the port's own (avr-libc's hand-written _crc_xmodem_update: the same CRC, a quarter of the
   * cycles, which counts at 32 bytes a sample record) */
  return FW_PORT_CRC16_UPDATE(crc, byte);
#else
  uint8_t bit;
  crc ^= (uint16_t)((uint16_t)byte << 8);
  for (bit = 0; bit < 8; ++bit)
    crc = (crc & 0x8000u) ? (uint16_t)((crc << 1) ^ 0x1021u) : (uint16_t)(crc << 1);
  return crc;
#endif
}

uint16_t fw_crc16(const void* data, size_t bytes) {
  const uint8_t* p = (const uint8_t*)data;
  uint16_t crc = FW_CRC16_INIT;
  size_t i;
  for (i = 0; i < bytes; ++i) crc = fw_crc16_update(crc, p[i]);
  return crc;
}
