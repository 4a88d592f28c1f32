// The declarations alone compile as C++ and name every public function.
#include "ravac.h"

int main()
{
    ravac_shape_options o = {};
    ravac_shape_options_default(&o);
    return (int)(ravac_status_string(RAVAC_OK) == nullptr) + (int)(o.sampling_scale <= 0);
}
