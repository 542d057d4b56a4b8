// The host's view of kernels/clshade_shared.h, with its layout rule checked at compile
// time: field i of every shared struct sits at byte 4 i, and the struct is 4 x fields bytes.
#pragma once

#include <cstddef>

#include "clshade_shared.h"

namespace clshade {

#define CLSHADE_CHECK_OFFSET(type, field, index) \
    static_assert(offsetof(type, field) == 4 * (index), #type "." #field " is not where the layout rule puts it");
CLS_SHARED_FIELDS(CLSHADE_CHECK_OFFSET)
#undef CLSHADE_CHECK_OFFSET

#define CLSHADE_CHECK_SIZE(type, fields) \
    static_assert(sizeof(type) == 4 * (fields), #type " has padding or a field missing from CLS_SHARED_FIELDS");
CLS_SHARED_STRUCTS(CLSHADE_CHECK_SIZE)
#undef CLSHADE_CHECK_SIZE

}  // namespace clshade
