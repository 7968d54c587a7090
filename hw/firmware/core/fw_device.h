/* The device side of dtg-stand-protocol/1 (docs/protocol.md) as a microcontroller runs it: the
 * command table, the error queue, the sample ring, the stand's moves and the safety rule, in C99
 * without heap. The board (fw_board.h) feeds received bytes through fw_device_poll from its main
 * loop and samples into the ring from its timer interrupt; hw/firmware/avr/main.c is one.
 *
 * It answers the commands of the reference device (hw/dtg/hw/protocol/device_firmware.cc) with the
 * same replies where the protocol fixes them, and differs where a real device must:
 *   - commands are answered while a move or a spin-up runs (STAND:MOT? says MOVING); only *OPC?
 *     waits for them, and it reports their failure (-240), also queued;
 *   - STAND:BASE is an undefined header (-113): a real stand's base is turned by hand;
 *   - GYRO:DRIVE ON and GYRO:LOOP CLOSED are refused (-221) while the frame (xi) moves, the safety
 *     rule seen from the other side (the reference device completes the move first);
 *   - DATA:DEPTH? states the ring's capacity (its samples are at most seconds, not 10 minutes). */
#ifndef DTG_FW_DEVICE_H
#define DTG_FW_DEVICE_H

#include <stdint.h>

#include "fw_errq.h"
#include "fw_line.h"
#include "fw_out.h"
#include "fw_ring.h"
#include "fw_stand.h"

#define FW_SERIAL_CHARS 16
#define FW_FETCH_MAX 100000ul

typedef struct fw_config {
  char stand_serial[FW_SERIAL_CHARS + 1]; /* *IDN? */
  char gyro_serial[FW_SERIAL_CHARS + 1];
  uint32_t tick_hz;        /* the device clock (SYST:TIME?) */
  uint16_t sample_rate_hz; /* DATA:RATE?; sample seq is taken at t = (seq + 1) / rate */
  uint32_t index_step_us;  /* SYST:TIMING?: one 45 deg step */
  uint32_t spin_up_us;     /* SYST:TIMING?: drive on to spun up */
  uint16_t spin_up_timeout_s;
  uint16_t stall_s;
  /* ADC code to mA: (code + 1/2 - zero_code) x 2^lsb_exp2 mA (docs/firmware.md) */
  uint16_t zero_code;
  int16_t lsb_exp2;
} fw_config;

enum { FW_WAIT_NONE = 0, FW_WAIT_OPC, FW_WAIT_FETCH };

typedef struct fw_device {
  const fw_config* config;
  fw_ring* ring;
  fw_stand* stand;
  fw_line line;
  fw_errq errors;
  fw_out out;
  uint8_t drive_on, loop_closed;
  uint8_t spin_pending; /* GYRO:DRIVE ON until spun up (for *OPC?) */
  uint8_t spin_failed;
  uint64_t spin_start_ticks;
  uint8_t wait;
  uint64_t fetch_first;
  uint32_t fetch_min, fetch_max;
} fw_device;

void fw_device_init(fw_device* dev, const fw_config* config, fw_ring* ring, fw_stand* stand);
/* power-up and *RST: loop open, drive off, motors off, pending operations dropped */
void fw_device_reset(fw_device* dev);
/* Takes one received byte or continues a waiting command; 0 when there is nothing to do until
 * the next interrupt (the board may sleep). */
uint8_t fw_device_poll(fw_device* dev);

#endif
