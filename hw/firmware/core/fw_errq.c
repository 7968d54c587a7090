#include "fw_errq.h"

/* The wording of hw/dtg/hw/protocol/device_firmware.cc where the reference device has the same
 * error; the firmware's own (the interlock on switching, the stall and spin-up failures) in the
 * same style. */
static const char kUndefinedHeader[] FW_FLASH = "Undefined header; ";
static const char kMotMissing[] FW_FLASH = "Missing parameter; STAND:MOT? XI|Z";
static const char kMoveMissing[] FW_FLASH = "Missing parameter; STAND:MOVE XI|Z,INDEX";
static const char kMoveType[] FW_FLASH = "Data type error; STAND:MOVE XI|Z,INDEX";
static const char kIndexRange[] FW_FLASH = "Data out of range; index";
static const char kXiInterlock[] FW_FLASH =
    "Settings conflict; xi move refused with the drive on or loop closed";
static const char kDriveType[] FW_FLASH = "Data type error; GYRO:DRIVE ON|OFF";
static const char kLoopType[] FW_FLASH = "Data type error; GYRO:LOOP CLOSED|OPEN";
static const char kSwitchInterlock[] FW_FLASH =
    "Settings conflict; drive on or loop closed refused while the frame (xi) moves";
static const char kFetchArgs[] FW_FLASH =
    "Data out of range; DATA:FETCH? FIRST,MIN,MAX (MAX <= 100000)";
static const char kFetchAhead[] FW_FLASH =
    "Data out of range; DATA:FETCH? FIRST beyond NEXT + 100000";
static const char kFetchMinCap[] FW_FLASH =
    "Data out of range; DATA:FETCH? MIN above the buffer of ";
static const char kSamples[] FW_FLASH = " samples";
static const char kStale[] FW_FLASH = "Data corrupt or stale; samples ";
static const char kNoLongerHeld[] FW_FLASH = " no longer held, oldest held ";
static const char kTooLong[] FW_FLASH =
    "Too much data; command line longer than 4096 bytes, discarded";
static const char kStalled[] FW_FLASH = "Hardware error; the ";
static const char kXi[] FW_FLASH = "XI";
static const char kZ[] FW_FLASH = "Z";
static const char kStalledTail[] FW_FLASH = " motor stalled (no microswitch change within ";
static const char kSpinUp[] FW_FLASH = "Hardware error; the rotor did not spin up within ";
static const char kSeconds[] FW_FLASH = " s)";
static const char kSecondsPlain[] FW_FLASH = " s";
static const char kInterlockStop[] FW_FLASH =
    "Hardware error; xi motor stopped by the interlock (drive on or loop closed)";
static const char kOverflow[] FW_FLASH = "Queue overflow";

typedef struct {
  int16_t code;
  const char* text;
} MessageRow;

static const MessageRow kMessages[FW_MSG_COUNT] FW_FLASH = {
    {-113, kUndefinedHeader}, {-109, kMotMissing},  {-109, kMoveMissing}, {-104, kMoveType},
    {-222, kIndexRange},      {-221, kXiInterlock}, {-104, kDriveType},   {-104, kLoopType},
    {-221, kSwitchInterlock}, {-222, kFetchArgs},   {-222, kFetchAhead},  {-222, kFetchMinCap},
    {-230, kStale},           {-223, kTooLong},     {-240, kStalled},     {-240, kSpinUp},
    {-240, kInterlockStop},   {-350, kOverflow},
};

int16_t fw_message_code(uint8_t message) {
  return (int16_t)FW_FLASH_WORD(&kMessages[message].code);
}

static const char* MessageText(uint8_t message) {
  return (const char*)FW_FLASH_POINTER(&kMessages[message].text);
}

void fw_errq_clear(fw_errq* q) {
  q->first = 0;
  q->count = 0;
}

void fw_errq_push(fw_errq* q, const fw_error* e) {
  if (q->count < FW_ERRQ_DEPTH) {
    q->entries[(uint8_t)((q->first + q->count) % FW_ERRQ_DEPTH)] = *e;
    ++q->count;
    return;
  }
  /* full: the oldest makes room, and the next oldest says that entries were lost */
  q->entries[q->first] = *e;
  q->first = (uint8_t)((q->first + 1u) % FW_ERRQ_DEPTH);
  q->entries[q->first].message = FW_MSG_OVERFLOW;
}

uint8_t fw_errq_pop(fw_errq* q, fw_error* e) {
  if (!q->count) return 0;
  *e = q->entries[q->first];
  q->first = (uint8_t)((q->first + 1u) % FW_ERRQ_DEPTH);
  --q->count;
  return 1;
}

void fw_error_write(fw_out* out, const fw_error* e) {
  fw_out_i32(out, fw_message_code(e->message));
  fw_out_text(out, ",\"");
  fw_out_flash(out, MessageText(e->message));
  switch (e->message) {
    case FW_MSG_UNDEFINED_HEADER: {
      /* the header as sent (upper-cased), any byte: what the reference device quotes */
      uint8_t i;
      for (i = 0; i < e->text_length && i < FW_ERROR_TEXT; ++i)
        fw_out_byte(out, (uint8_t)e->arg.text[i]);
      break;
    }
    case FW_MSG_FETCH_MIN_CAP:
      fw_out_u64(out, e->arg.number[0]);
      fw_out_flash(out, kSamples);
      break;
    case FW_MSG_STALE:
      fw_out_u64(out, e->arg.number[0]);
      fw_out_text(out, "..");
      fw_out_u64(out, e->arg.number[1] - 1u);
      fw_out_flash(out, kNoLongerHeld);
      fw_out_u64(out, e->arg.number[1]);
      break;
    case FW_MSG_STALLED:
      fw_out_flash(out, e->arg.number[0] ? kZ : kXi);
      fw_out_flash(out, kStalledTail);
      fw_out_u64(out, e->arg.number[1]);
      fw_out_flash(out, kSeconds);
      break;
    case FW_MSG_SPIN_UP:
      fw_out_u64(out, e->arg.number[0]);
      fw_out_flash(out, kSecondsPlain);
      break;
    default:
      break;
  }
  fw_out_byte(out, '"');
}
