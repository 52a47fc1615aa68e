/* ft4cal: optimised variants of stock model combinations that Debian's
   LIGGGHTS 3.8 only runs on its slow generic path:
   hertz / history / sjkr2 (rolling off and cdt) and
   hertz / history / sjkr / cdt; pair and wall. */
#include "ft4_register.h"
#include "ft4_fused_pair.h"

namespace {
struct RegisterFt4Stock {
    RegisterFt4Stock()
    {
        using namespace LIGGGHTS::ContactModels;
        FT4Plugin::registerFusedDeckVariants<COHESION_SJKR2>();
        FT4Plugin::registerVariant<HERTZ, TANGENTIAL_HISTORY, COHESION_SJKR, ROLLING_CDT, SURFACE_DEFAULT>();
    }
} registerFt4Stock;
}
