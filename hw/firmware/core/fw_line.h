/* Command lines of docs/protocol.md, parsed as their bytes arrive: the chip keeps no line buffer,
 * only what the command table can use (a header of up to FW_HEADER_KEEP characters and, for each
 * of the first FW_ARGS_KEPT arguments, a keyword of up to FW_KEYWORD_KEEP characters and an
 * integer), about 100 bytes however long a line is. A line is at most FW_LINE_MAX bytes before its
 * '\n'; the byte that passes the limit yields FW_LINE_TOO_LONG once (the device answers -223 at
 * once) and the rest up to the '\n' is dropped unread.
 *
 * What a line means is the reference device's (hw/dtg/hw/protocol/device_firmware.cc), to the
 * byte: the line's trailing run of ' ' and '\r' is ignored; the header is everything before the
 * first space, upper-cased; the rest splits at ',' into arguments as std::getline does (an empty
 * text after the last ',' is no argument); an argument is trimmed of spaces, a keyword compares
 * upper-cased, and an integer reads as dtg::ParseLong does (trimmed of " \t\r", then strtol's
 * "[white space][+-]digits" with nothing after, within the range of a 64-bit long). A run of
 * ' ' and '\r' inside a line is held back as a few flags until the next byte shows whether the
 * line's end strips it. */
#ifndef DTG_FW_LINE_H
#define DTG_FW_LINE_H

#include <stdint.h>

#define FW_LINE_MAX 4096u
#define FW_HEADER_KEEP 24
#define FW_KEYWORD_KEEP 8
#define FW_ARGS_KEPT 3

typedef struct fw_arg {
  char keyword[FW_KEYWORD_KEEP + 1]; /* upper-cased, NUL-terminated */
  uint8_t keyword_length;
  uint8_t keyword_bad; /* longer than FW_KEYWORD_KEEP, or a space or '\r' inside */
  uint8_t int_state;   /* the integer grammar's state (fw_line.c) */
  uint8_t negative;
  uint8_t overflow; /* more than a 64-bit long holds */
  uint64_t magnitude;
} fw_arg;

typedef struct fw_command {
  char header[FW_HEADER_KEEP + 1]; /* upper-cased, NUL-terminated */
  uint8_t header_length;
  uint8_t header_long; /* more than FW_HEADER_KEEP characters: no command's */
  uint8_t arg_count;   /* all of them, up to 255 */
  fw_arg args[FW_ARGS_KEPT];
} fw_command;

typedef struct fw_line {
  fw_command command;
  uint16_t length; /* bytes of this line so far */
  uint8_t state;   /* header, arguments, discarding */
  uint8_t run;     /* the held-back run of ' ' and '\r' (flags) */
  uint8_t run_crs; /* in the header: the run's '\r' before its first space (header characters) */
  uint8_t part_started;
  uint8_t complete; /* `command` holds a finished line; the next byte starts a new one */
} fw_line;

enum { FW_LINE_NONE = 0, FW_LINE_COMMAND = 1, FW_LINE_TOO_LONG = 2 };

void fw_line_init(fw_line* line);
/* One received byte; FW_LINE_COMMAND: line->command holds the finished line until the next call. */
uint8_t fw_line_feed(fw_line* line, uint8_t byte);

/* 1 when the argument is `flash_keyword` (upper case, in flash), as an exact keyword */
uint8_t fw_arg_is(const fw_arg* arg, const char* flash_keyword);
/* 1 and *value when the argument is an integer within a 64-bit long */
uint8_t fw_arg_integer(const fw_arg* arg, int64_t* value);

#endif
