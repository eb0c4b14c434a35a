/* Wall time for progress lines, rates and benchmarks: a monotonic clock, which steps of the system clock (NTP, a
 * changed date) do not move. Not used by any computation, so that results never depend on time. */
#ifndef MSCR_CLOCK_H
#define MSCR_CLOCK_H

#ifdef __cplusplus
extern "C" {
#endif

/* [s] The time on the monotonic clock, from an arbitrary start: only differences mean something. */
double mscr_clock_seconds(void);

#ifdef __cplusplus
}
#endif

#endif /* MSCR_CLOCK_H */
