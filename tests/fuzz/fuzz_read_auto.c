/* Fuzz target: mdc_mesh_read_memory with MDC_FORMAT_AUTO, the path an
 * application takes for bytes of unknown kind (fz_read_auto, fuzz_read.h). */
#include "fuzz_read.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_read_auto(data, size);
    return 0;
}
