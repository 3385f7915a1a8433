/* Fuzz target: the PLY reader (ASCII, binary little- and big-endian) on
 * arbitrary bytes, the mesh build on what it read, and the same with one
 * allocation refused (fuzz_read.h). */
#include "fuzz_read.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_read(data, size, MDC_FORMAT_PLY);
    return 0;
}
