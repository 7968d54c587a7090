/* The reference firmware of the stand controller (docs/firmware.md): the portable core
 * (hw/firmware/core) on the ATmega2560 board (board.c). The main loop feeds received bytes to the
 * device and sleeps when it has nothing to do; sampling and the stand's control step run in
 * Timer1's interrupt. */
#include <avr/interrupt.h>

#include "board.h"
#include "fw_device.h"

static fw_device g_device;

int main(void) {
  const fw_config* config = board_init();
  fw_device_init(&g_device, config, &g_ring, &g_stand);
  sei();
  for (;;)
    if (!fw_device_poll(&g_device)) board_idle();
}
