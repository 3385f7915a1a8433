/* The error text the support functions hand back: printf into the
 * caller's buffer, which may be NULL or empty. Private to the examples. */
#ifndef MDX_ERRMSG_H
#define MDX_ERRMSG_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#if defined(__GNUC__)
#define MDX_PRINTF_(f, a) __attribute__((format(printf, f, a)))
#else
#define MDX_PRINTF_(f, a)
#endif

static inline void mdx_set_err(char *err, size_t n, const char *fmt, ...) MDX_PRINTF_(3, 4);
static inline void mdx_set_err(char *err, size_t n, const char *fmt, ...)
{
    va_list ap;
    if (!err || n == 0) return;
    va_start(ap, fmt);
    vsnprintf(err, n, fmt, ap);
    va_end(ap);
}

#endif /* MDX_ERRMSG_H */
