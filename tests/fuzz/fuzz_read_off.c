/* Fuzz target: the OFF reader (OFF, COFF, NOFF, STOFF, ... and OFF
 * without its keyword) on arbitrary bytes, the mesh build on what it read,
 * and the same with one allocation refused (fuzz_read.h). */
#include "fuzz_read.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_read(data, size, MDC_FORMAT_OFF);
    return 0;
}
