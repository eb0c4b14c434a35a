/* Numbers as text: the strict decimal grammar that every reader of the project accepts (design files, checkpoints,
 * the command line, the node's parameters), and the shortest text that reads back to the same double.
 *
 * The grammar is [+-] digits [. digits] [(e|E) [+-] digits] with at least one digit before the exponent, the whole
 * text and nothing else: no blanks, no "nan" or "inf", no hexadecimal, no empty text. strtod alone takes all of
 * those. A count is digits only. */
#ifndef MSCR_NUMBER_H
#define MSCR_NUMBER_H

#include <stddef.h>

#include "mscr/mscr_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Room for any text that mscr_number_format or mscr_number_format_yaml writes, with its terminating NUL. */
#define MSCR_NUMBER_TEXT_MAX 40

/* The text (NUL-terminated) as a finite decimal number into *out. MSCR_OK, or MSCR_EFORMAT (also for NULL text, and
 * for a number whose magnitude overflows a double) with *out untouched. A magnitude below the smallest double reads
 * as 0 or a subnormal, as strtod reads it. */
mscr_status mscr_number_parse(const char *text, double *out);

/* The same for exactly the n characters at text (which need not be NUL-terminated); MSCR_ENOMEM when a very long
 * span cannot be copied to be read. */
mscr_status mscr_number_parse_span(const char *text, size_t n, double *out);

/* The text (NUL-terminated) as a count: digits only, fitting in size_t. MSCR_OK, or MSCR_EFORMAT with *out
 * untouched. */
mscr_status mscr_number_parse_count(const char *text, size_t *out);

/* The same for exactly the n characters at text. */
mscr_status mscr_number_parse_count_span(const char *text, size_t n, size_t *out);

/* x with the fewest significant digits (at most 17) that read back to exactly x, written as a plain decimal when
 * that is as exact and 1e-5 <= |x| < 1e17 ("80", not "8e+01"; from 1e16 on the plain whole number can show a digit
 * more than the shortest). Non-finite x is written as "nan", "inf" or "-inf".
 * buf of size MSCR_NUMBER_TEXT_MAX always holds the whole text; a smaller one receives it cut short. */
void mscr_number_format(char *buf, size_t size, double x);

/* The same text with a decimal point in the mantissa ("1.0", "1.0e-05", never "1" or "1e-05"), which YAML 1.1 readers
 * such as the ROS parameter server's take as a float. */
void mscr_number_format_yaml(char *buf, size_t size, double x);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_NUMBER_H */
