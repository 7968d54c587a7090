/* The core's port to the host (tests, fuzzing): flash is ordinary memory, and the sampling
 * "interrupt" runs between main-loop steps, so a critical section needs nothing. */
#ifndef DTG_FW_PORT_H
#define DTG_FW_PORT_H

#include <stdint.h>

#define FW_FLASH
#define FW_FLASH_BYTE(p) (*(const uint8_t*)(p))
#define FW_FLASH_WORD(p) (*(p))
#define FW_FLASH_POINTER(p) (*(p))
#define FW_CRITICAL_BEGIN() {
#define FW_CRITICAL_END() }

#endif
