/* The core's port to the ATmega2560 (avr-gcc, avr-libc): text in flash is read with LPM
 * (the PROGMEM data sits in the first 64 KiB, ahead of the code), and a critical section keeps
 * the sampling interrupt out while the main loop reads the ring or the stand's state. */
#ifndef DTG_FW_PORT_H
#define DTG_FW_PORT_H

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <stdint.h>
#include <util/crc16.h>

/* CRC-16/CCITT-FALSE's byte step is XMODEM's (the initial value differs, fw_crc.h) */
#define FW_PORT_CRC16_UPDATE(crc, byte) _crc_xmodem_update((crc), (byte))
#define FW_FLASH PROGMEM
#define FW_FLASH_BYTE(p) pgm_read_byte(p)
#define FW_FLASH_WORD(p) pgm_read_word(p)
#define FW_FLASH_POINTER(p) pgm_read_ptr(p)
#define FW_CRITICAL_BEGIN()        \
  {                                \
    const uint8_t fw_sreg_ = SREG; \
    cli();
#define FW_CRITICAL_END() \
  SREG = fw_sreg_;        \
  }

#endif
