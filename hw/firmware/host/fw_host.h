/* The core on a simulated board, for the host's tests and fuzzing (the chip's own board is
 * hw/firmware/avr/, and the chip itself runs under simavr in hw/hil/). One board per process:
 *
 *   clock    tick_hz 250 kHz, one sample every 1/rate s; the board's "interrupt" (a sample into
 *            the ring and the stand's control step) runs whenever the main loop has nothing to do
 *   stand    each axis a crank turning one index per index_step s while its motor runs (no
 *            coasting), locked while within +-112.5 deg of crank of a position (the Geneva
 *            drive's 225 deg dwell), the code its index modulo 8; an axis can be jammed
 *   gyro     spun up spin_up s after the drive is switched on; rotor stop and saturation as set
 *   samples  the two ADC codes of sample seq from a function the test gives (default: fixed)
 *
 * fw_host_run feeds the queued input to the device and lets time pass while it waits, until it
 * has taken every byte and answers nothing more, or `limit_s` of device time has passed. */
#ifndef DTG_FW_HOST_H
#define DTG_FW_HOST_H

#include <stddef.h>
#include <stdint.h>

#include "fw_device.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef void (*fw_host_sink)(void* context, uint8_t byte);
typedef void (*fw_host_sampler)(void* context, uint64_t seq, uint16_t* code_a, uint16_t* code_b);

typedef struct fw_host_options {
  uint16_t sample_rate_hz;
  uint16_t ring_slots; /* at most FW_HOST_MAX_SLOTS */
  uint16_t ring_guard;
  double index_step_s;
  double spin_up_s;
  int8_t xi_index, z_index; /* where the stand starts */
} fw_host_options;

#define FW_HOST_MAX_SLOTS 20000

/* the ATmega2560 board's rate, ring, stand timing and conversion (avr/board_config.h) */
void fw_host_default_options(fw_host_options* o);
/* a fresh board and device (power-up) */
void fw_host_start(const fw_host_options* o, fw_host_sink sink, void* sink_context);
void fw_host_set_sampler(fw_host_sampler sampler, void* context);
void fw_host_feed(const uint8_t* bytes, size_t count);
/* device seconds that passed */
double fw_host_run(double limit_s);
/* lets `seconds` of device time pass, the device answering whatever arrives meanwhile */
void fw_host_advance(double seconds);

fw_device* fw_host_device(void);
double fw_host_time_s(void);
void fw_host_jam(uint8_t axis, uint8_t jammed);
void fw_host_set_rotor_stop(uint8_t on);
void fw_host_set_saturated(uint8_t on);
/* the stand as the board's model has it: crank position in indices, motor direction */
double fw_host_crank(uint8_t axis);
int8_t fw_host_motor(uint8_t axis);
/* model steps in which the frame turned with the drive on or the loop closed */
long fw_host_unsafe_steps(void);

#ifdef __cplusplus
}
#endif

#endif
