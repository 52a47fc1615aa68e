/* ft4cal: registers cohesion model 'sjkr3' and its hertz/history variants
   (rolling off and cdt; pair and wall) when the plugin is loaded. */
#include "ft4_register.h"
#include "ft4_fused_pair.h"

namespace {
struct RegisterFt4SJKR3 {
    RegisterFt4SJKR3()
    {
        LIGGGHTS::ContactModels::Factory::instance().addCohesionModel("sjkr3", LIGGGHTS::ContactModels::COHESION_SJKR3);
        FT4Plugin::registerFusedDeckVariants<LIGGGHTS::ContactModels::COHESION_SJKR3>();
    }
} registerFt4SJKR3;
}
