/* The error queue of docs/protocol.md: every error reply is also queued for SYST:ERR?, 16 entries,
 * oldest first; on overflow the oldest goes and the entry that is then the oldest reads
 * -350,"Queue overflow" (what the reference device does, so the newest errors survive). An entry
 * is a message number and its arguments (two numbers, or the quoted header of -113), about 30
 * bytes, worded only when it is read: the texts live in flash. */
#ifndef DTG_FW_ERRQ_H
#define DTG_FW_ERRQ_H

#include <stdint.h>

#include "fw_line.h"
#include "fw_out.h"

#define FW_ERRQ_DEPTH 16
#define FW_ERROR_TEXT (FW_HEADER_KEEP + 3) /* a kept header and "..." */

typedef enum fw_message {
  FW_MSG_UNDEFINED_HEADER = 0, /* text: the header */
  FW_MSG_MOT_MISSING,
  FW_MSG_MOVE_MISSING,
  FW_MSG_MOVE_TYPE,
  FW_MSG_INDEX_RANGE,
  FW_MSG_XI_INTERLOCK,
  FW_MSG_DRIVE_TYPE,
  FW_MSG_LOOP_TYPE,
  FW_MSG_SWITCH_INTERLOCK,
  FW_MSG_FETCH_ARGS,
  FW_MSG_FETCH_AHEAD,
  FW_MSG_FETCH_MIN_CAP, /* number[0]: the buffer's samples */
  FW_MSG_STALE,         /* number[0]: FIRST, number[1]: OLDEST */
  FW_MSG_TOO_LONG,
  FW_MSG_STALLED, /* number[0]: 0 xi, 1 z; number[1]: the stall time, s */
  FW_MSG_SPIN_UP, /* number[0]: the spin-up time limit, s */
  FW_MSG_INTERLOCK_STOP,
  FW_MSG_OVERFLOW,
  FW_MSG_COUNT
} fw_message;

typedef struct fw_error {
  uint8_t message;
  uint8_t text_length; /* of arg.text (a header may hold any byte, NUL too) */
  union {
    uint64_t number[2];
    char text[FW_ERROR_TEXT + 1];
  } arg;
} fw_error;

typedef struct fw_errq {
  fw_error entries[FW_ERRQ_DEPTH];
  uint8_t first, count;
} fw_errq;

int16_t fw_message_code(uint8_t message); /* the SCPI error number */

void fw_errq_clear(fw_errq* q);
void fw_errq_push(fw_errq* q, const fw_error* e);
/* 1 and the oldest entry, removed; 0 when empty */
uint8_t fw_errq_pop(fw_errq* q, fw_error* e);

/* CODE,"Message; detail" */
void fw_error_write(fw_out* out, const fw_error* e);

#endif
