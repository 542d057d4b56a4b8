/* Reports the size of every shared struct and the offset of every field as the device's
 * compiler lays them out, in the order of CLS_SHARED_STRUCTS then CLS_SHARED_FIELDS.
 * tests/shared_layout_test.cpp compares them with the host's layout. */
#include "clshade_shared.h"

kernel void layout_probe(global uint* out)
{
    if (get_global_id(0) != 0) return;
    uint n = 0;
#define CLS_PROBE_SIZE(type, fields) out[n++] = (uint)sizeof(type);
    CLS_SHARED_STRUCTS(CLS_PROBE_SIZE)
#define CLS_PROBE_OFFSET(type, field, index) \
    { type probe; out[n++] = (uint)((private char*)&probe.field - (private char*)&probe); }
    CLS_SHARED_FIELDS(CLS_PROBE_OFFSET)
}
