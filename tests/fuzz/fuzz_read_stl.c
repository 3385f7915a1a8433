/* Fuzz target: the STL reader on arbitrary bytes, letting the content
 * decide between ASCII and binary and then insisting on each encoding;
 * the mesh build on what it read, and the same with one allocation
 * refused (fuzz_read.h). */
#include "fuzz_read.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_read(data, size, MDC_FORMAT_STL);
    fz_read(data, size, MDC_FORMAT_STL_ASCII);
    fz_read(data, size, MDC_FORMAT_STL_BINARY);
    return 0;
}
