/* ft4cal: registers cohesion model 'sjkr_hys' and its hertz/history variants
   (rolling off and cdt; pair and wall) when the plugin is loaded. */
#include "ft4_register.h"
#include "ft4_fused_pair.h"

namespace {
struct RegisterFt4SJKR_HYS {
    RegisterFt4SJKR_HYS()
    {
        LIGGGHTS::ContactModels::Factory::instance().addCohesionModel("sjkr_hys", LIGGGHTS::ContactModels::COHESION_SJKR_HYS);
        FT4Plugin::registerFusedDeckVariants<LIGGGHTS::ContactModels::COHESION_SJKR_HYS>();
    }
} registerFt4SJKR_HYS;
}
