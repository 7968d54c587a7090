/* The ATmega2560 board of the reference firmware (board.c, board_config.h). */
#ifndef DTG_FW_AVR_BOARD_H
#define DTG_FW_AVR_BOARD_H

#include "fw_device.h"
#include "fw_ring.h"
#include "fw_stand.h"

extern fw_ring g_ring;
extern fw_stand g_stand;

/* pins, UART, ADC, Timer1, the identity from EEPROM; returns the device's configuration */
const fw_config* board_init(void);
/* sleeps until the next interrupt unless a received byte is waiting */
void board_idle(void);

#endif
