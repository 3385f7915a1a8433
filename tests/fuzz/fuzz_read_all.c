/* Fuzz target: the same bytes through every mesh reader (OBJ, OFF, PLY,
 * STL as the content says, STL forced to ASCII and to binary) and through
 * the sniffing path, with the checks of fuzz_read.h. A reader given
 * another format's bytes refuses them within its first line or header, so
 * an input costs little more than in its own reader's target, and one run
 * reaches every reader: CI fuzzes this target instead of the five
 * separate ones to stay within its time (docs/robustness.md); the
 * separate targets keep their own corpora for longer campaigns. */
#include "fuzz_read.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_read(data, size, MDC_FORMAT_OBJ);
    fz_read(data, size, MDC_FORMAT_OFF);
    fz_read(data, size, MDC_FORMAT_PLY);
    fz_read(data, size, MDC_FORMAT_STL);
    fz_read(data, size, MDC_FORMAT_STL_ASCII);
    fz_read(data, size, MDC_FORMAT_STL_BINARY);
    fz_read_auto(data, size);
    return 0;
}
