// printf into a std::string, for the one-line messages of the node (responses, parameter errors).
#ifndef MSCR_PLANNER_NODE_FORMAT_H
#define MSCR_PLANNER_NODE_FORMAT_H

#include <cstdarg>
#include <cstdio>
#include <string>

namespace mscr_planner {

inline std::string format(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

// Messages longer than 1023 characters are cut there.
inline std::string format(const char *fmt, ...)
{
  char text[1024];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  return text;
}

} // namespace mscr_planner

#endif // MSCR_PLANNER_NODE_FORMAT_H
