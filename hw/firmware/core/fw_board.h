/* What the portable core asks of the board it runs on: hw/firmware/avr/ on the ATmega2560,
 * hw/firmware/host/ for the host's tests and fuzzing. Plain functions, bound when linking. */
#ifndef DTG_FW_BOARD_H
#define DTG_FW_BOARD_H

#include <stdint.h>

#include "fw_stand.h"

/* GYRO:STAT? inputs from the gyro's service electronics */
enum { FW_IN_SPUN = 1, FW_IN_ROTOR_STOP = 2, FW_IN_SATURATED = 4 };

uint64_t fw_board_ticks(void); /* the device clock, fw_config.tick_hz, from power-up */
void fw_board_set_gyro(uint8_t drive_on, uint8_t loop_closed);
uint8_t fw_board_gyro_inputs(void); /* FW_IN_* bits */
void fw_board_stand_inputs(fw_stand_inputs* in);
int16_t fw_board_getc(void);      /* a received byte, -1 when none */
void fw_board_putc(uint8_t byte); /* waits for room in the transmitter */

#endif
