/* header_alone.c - tsbrdf.h compiles on its own as strict C99 (built with
 * -std=c99 -pedantic -Werror by tests/CMakeLists.txt). */
#include <tsbrdf.h>

int main(void)
{
    tsb_bake_options opt = { TSB_SAMPLE_CENTRE, 0, 0, 0, 0, TSB_HORIZON_ABOVE };
    return opt.supersample + (tsb_version() == 0);
}
