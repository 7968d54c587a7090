#include "fw_line.h"

#include <string.h>

#include "fw_port.h"

enum { kHeader = 0, kArguments = 1, kDiscarding = 2 };

/* Run flags. In the header: a space (the separator), and after it a space or a '\r' (the first
 * argument's); the '\r' before the first space are counted (run_crs). In the arguments: a space,
 * a '\r'. */
enum { kRunAny = 1, kRunSpace = 4, kRunSpaceAfter = 8, kRunCrAfter = 16, kRunCr = 32 };

/* The integer grammar: [ \t\r\v\f]* [+-]? [0-9]+ [ \t\r]* */
enum { kIntLead = 0, kIntSign, kIntDigits, kIntTrail, kIntBad };

#define FW_LONG_MAX_MAGNITUDE ((((uint64_t)1) << 63) - 1u)

static void ResetArg(fw_arg* a) {
  a->keyword[0] = 0;
  a->keyword_length = 0;
  a->keyword_bad = 0;
  a->int_state = kIntLead;
  a->negative = 0;
  a->overflow = 0;
  a->magnitude = 0;
}

static void ResetLine(fw_line* line) {
  uint8_t i;
  line->command.header[0] = 0;
  line->command.header_length = 0;
  line->command.header_long = 0;
  line->command.arg_count = 0;
  for (i = 0; i < FW_ARGS_KEPT; ++i) ResetArg(&line->command.args[i]);
  line->length = 0;
  line->state = kHeader;
  line->run = 0;
  line->run_crs = 0;
  line->part_started = 0;
  line->complete = 0;
}

void fw_line_init(fw_line* line) { ResetLine(line); }

static uint8_t Upper(uint8_t c) { return (c >= 'a' && c <= 'z') ? (uint8_t)(c - 'a' + 'A') : c; }

static void HeaderChar(fw_command* c, uint8_t byte) {
  if (c->header_length < FW_HEADER_KEEP) {
    c->header[c->header_length++] = (char)Upper(byte);
    c->header[c->header_length] = 0;
  } else {
    c->header_long = 1;
  }
}

static fw_arg* CurrentArg(fw_line* line) {
  return line->command.arg_count < FW_ARGS_KEPT ? &line->command.args[line->command.arg_count] : 0;
}

static void IntChar(fw_arg* a, uint8_t c) {
  const uint8_t digit = (uint8_t)(c >= '0' && c <= '9');
  switch (a->int_state) {
    case kIntLead:
      if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') return;
      if (c == '+' || c == '-') {
        a->negative = (uint8_t)(c == '-');
        a->int_state = kIntSign;
        return;
      }
      a->int_state = digit ? kIntDigits : kIntBad;
      break;
    case kIntSign:
      a->int_state = digit ? kIntDigits : kIntBad;
      break;
    case kIntDigits:
      if (digit) break;
      a->int_state = (c == ' ' || c == '\t' || c == '\r') ? kIntTrail : kIntBad;
      return;
    case kIntTrail:
      if (!(c == ' ' || c == '\t' || c == '\r')) a->int_state = kIntBad;
      return;
    default:
      return;
  }
  if (a->int_state != kIntDigits || a->overflow) return;
  /* leading zeros cost nothing; past 2^63 the value is out of range either way (the magnitude
   * stays <= 2^63, so the product cannot wrap) */
  if (a->magnitude > (FW_LONG_MAX_MAGNITUDE + 1u - (uint8_t)(c - '0')) / 10u)
    a->overflow = 1;
  else
    a->magnitude = a->magnitude * 10u + (uint8_t)(c - '0');
}

/* The held-back run reaches an argument, followed by `next`: ',' or another character. */
static void ArgRun(fw_arg* a, uint8_t run, uint8_t next) {
  if (!a || !run) return;
  if (run & kRunCr) a->keyword_bad = 1; /* a '\r' is never trimmed from a keyword */
  if (next != ',' && (run & kRunSpace) && a->keyword_length > 0) a->keyword_bad = 1;
  /* the integer grammar takes spaces and '\r' in any order alike */
  if (run & kRunSpace) IntChar(a, ' ');
  if (run & kRunCr) IntChar(a, '\r');
}

static void ArgChar(fw_line* line, uint8_t byte) {
  fw_arg* a = CurrentArg(line);
  ArgRun(a, line->run, byte);
  line->run = 0;
  if (byte == ',') {
    if (line->command.arg_count < 255) ++line->command.arg_count;
    line->part_started = 0;
    return;
  }
  line->part_started = 1;
  if (!a) return;
  IntChar(a, byte);
  if (a->keyword_length < FW_KEYWORD_KEEP) {
    a->keyword[a->keyword_length++] = (char)Upper(byte);
    a->keyword[a->keyword_length] = 0;
  } else {
    a->keyword_bad = 1;
  }
}

static void HeaderRunThen(fw_line* line, uint8_t byte) {
  const uint8_t run = line->run;
  /* the run's '\r' before its first space belong to the header (no command's then) */
  for (; line->run_crs; --line->run_crs) HeaderChar(&line->command, '\r');
  line->run = 0;
  if (run & kRunSpace) {
    line->state = kArguments;
    line->run =
        (uint8_t)(((run & kRunSpaceAfter) ? kRunSpace : 0) | ((run & kRunCrAfter) ? kRunCr : 0) |
                  ((run & (kRunSpaceAfter | kRunCrAfter)) ? kRunAny : 0));
    ArgChar(line, byte);
    return;
  }
  HeaderChar(&line->command, byte);
}

static void RunChar(fw_line* line, uint8_t byte) {
  const uint8_t space = (uint8_t)(byte == ' ');
  if (line->state == kHeader) {
    if (!(line->run & kRunSpace)) {
      if (space)
        line->run |= kRunSpace;
      else if (line->run_crs < 255)
        ++line->run_crs;
    } else {
      line->run |= space ? kRunSpaceAfter : kRunCrAfter;
    }
  } else {
    line->run |= space ? kRunSpace : kRunCr;
  }
  line->run |= kRunAny;
}

uint8_t fw_line_feed(fw_line* line, uint8_t byte) {
  if (line->complete) ResetLine(line);
  if (byte == '\n') {
    if (line->state == kDiscarding) {
      ResetLine(line);
      return FW_LINE_NONE;
    }
    /* the line's trailing run of ' ' and '\r' is stripped: dropped here */
    line->run = 0;
    line->run_crs = 0;
    if (line->state == kArguments && line->part_started && line->command.arg_count < 255)
      ++line->command.arg_count;
    line->complete = 1;
    return FW_LINE_COMMAND;
  }
  if (line->state == kDiscarding) return FW_LINE_NONE;
  if (++line->length > FW_LINE_MAX) {
    line->state = kDiscarding;
    return FW_LINE_TOO_LONG;
  }
  if (byte == ' ' || byte == '\r') {
    RunChar(line, byte);
  } else if (line->state == kHeader) {
    HeaderRunThen(line, byte);
  } else {
    ArgChar(line, byte);
  }
  return FW_LINE_NONE;
}

uint8_t fw_arg_is(const fw_arg* arg, const char* flash_keyword) {
  uint8_t i;
  if (arg->keyword_bad) return 0;
  /* an argument may hold any byte, NUL too: the keyword's end never matches one */
  for (i = 0; i < arg->keyword_length; ++i) {
    const uint8_t k = FW_FLASH_BYTE(flash_keyword + i);
    if (!k || (uint8_t)arg->keyword[i] != k) return 0;
  }
  return (uint8_t)(FW_FLASH_BYTE(flash_keyword + i) == 0);
}

uint8_t fw_arg_integer(const fw_arg* arg, int64_t* value) {
  if (!(arg->int_state == kIntDigits || arg->int_state == kIntTrail) || arg->overflow) return 0;
  if (arg->negative) {
    if (arg->magnitude > FW_LONG_MAX_MAGNITUDE + 1u) return 0;
    *value = arg->magnitude == FW_LONG_MAX_MAGNITUDE + 1u ? INT64_MIN : -(int64_t)arg->magnitude;
  } else {
    if (arg->magnitude > FW_LONG_MAX_MAGNITUDE) return 0;
    *value = (int64_t)arg->magnitude;
  }
  return 1;
}
